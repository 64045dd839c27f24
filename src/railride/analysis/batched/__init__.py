"""Batched sweeps: many damper designs evaluated at once, one engine per module.

The mass matrix does not depend on the longitudinal suspension, and the
stiffness, damping, input and output matrices are *affine* in the four
longitudinal coefficients ``theta = (k_1x, c_1x, k_2x, c_2x)``::

    K(theta) = K0 + sum_i theta_i K_i        (likewise C, K_u, C_u, outputs)

:class:`AffineHalfVehicle` takes ``K0`` from a :class:`~railride.vehicle.model.HalfVehicle`
built with the four coefficients set to zero and each ``K_i`` from one built
with a unit coefficient, so no matrix is typed twice. Many designs are then
evaluated with batched linear algebra (:class:`ResponseEvaluator`, the
entry of the engines):

* sine case (the paper's experiment): one batched n x n complex solve per
  design (n degrees of freedom) at the excitation frequency; the steady-state RMS of a sine of
  amplitude ``A`` is ``|H(j 2 pi f)| A / sqrt(2)``;
* track case, ``method="residue"`` (default for rational spectra such as
  ERRI): the exact variance without a frequency grid. With the shaping
  filter ``G`` of :meth:`railride.track.TrackSpectrum.shaping_filter`,
  wheel ``i``'s branch ``T_i = W H_i G`` is strictly proper (``G`` has
  relative degree 2, ``H_i`` at most ``E s``), so
  ``T_i(s) = sum_k r_ik / (s - lambda_k)`` over the poles of the plant, the
  filter and the weighting, and by residues (closing the contour in the
  left half-plane, ``d = tau_j - tau_i >= 0``)::

      (1/2 pi) int T_i(jw) T_j(-jw) e^(jwd) dw
          = - sum_k sum_l r_ik r_jl e^(lambda_k d) / (lambda_k + lambda_l)

  summed over the wheel pairs (:func:`residue_variance`). Per design: one
  batched eigendecomposition per block of the (reduced) state matrix (the
  model's exact symmetries split it, :meth:`AffineHalfVehicle.modal_blocks`;
  blocks no output sees are left out, a block no design changes is
  decomposed once per evaluator) and
  ``O(L^2)`` arithmetic, ``L ~ 26`` poles. Rigid-body modes (zero
  longitudinal weights: ``K n = C n = 0``, uncontrollable by the track) are
  removed exactly before the eigendecomposition by a mass-orthogonal
  projection. A design whose residues are not accurate (eigenvector
  matrix ill conditioned, a marginal pole seen by the output, nearly
  coincident poles) falls back to the grid engine below;
* track case, ``method="frequency"`` (any spectrum; FRA spectra with their
  sharp band, tables): per design one eigendecomposition of the 2n x 2n
  state matrix (n degrees of freedom), then a shared frequency grid in modal form
  ``q(s) = V_q (s - Lambda)^-1 V^-1 [0; M^-1 F(s)]`` with
  ``F(s) = (K_u + s C_u) p(s)`` and ``p(s)`` the delayed wheel inputs.
  Designs whose eigenvector matrix is ill conditioned fall back to a direct
  solve of ``(K + s C + s^2 M) Q = F(s)`` at every frequency.

A grid is split into chunks; any :class:`concurrent.futures.Executor`
(a ``ProcessPoolExecutor``, or a dask.distributed ``Client.get_executor()``)
runs the chunks.

Modules: :mod:`.evaluator` (the entry :class:`ResponseEvaluator` and its
chunked ``rms``), :mod:`.sine` (:class:`SineEvaluator`), :mod:`.grid`
(:class:`GridEvaluator`), :mod:`.residue` (:class:`ResidueEvaluator`),
:mod:`.network_residue` (:class:`NetworkResidueEvaluator`), :mod:`.affine`
(the affine model), :mod:`.partial_fractions` (:func:`residue_variance` and
its building blocks), ``_networks`` and ``_linalg`` (private: the network
part and the batched linear algebra). The excitation cases live in
:mod:`railride.analysis.cases`.

Layer 5 (part of ``analysis``).
"""

from ..._lazy import attach

_EXPORTS = {
    "affine": ['COEFFICIENTS', 'OUTPUT_PARTS', 'AffineHalfVehicle', 'stage_coefficients', 'coefficient_weights', 'check_weights'],
    "evaluator": ['TRACK_METHODS', 'ResponseEvaluator'],
    "sine": ['SineEvaluator'],
    "grid": ['GridEvaluator'],
    "residue": ['ResidueEvaluator'],
    "network_residue": ['NetworkResidueEvaluator'],
    "partial_fractions": ['residue_variance'],
}

__getattr__, __dir__, __all__ = attach(__name__, _EXPORTS)

"""The numerical defaults of railride, in one table (like python-control's ``config.defaults``).

Every default grid and tolerance that more than one module uses is read from
:data:`DEFAULTS`; a module keeps a name for its value only as a plain alias of
the table entry. Imports nothing at module level (the CLI's ``--help`` reads
the grid defaults without numerical libraries).

Entries
-------
``frequency_grid_hz`` : (float, float, int)
    The default frequency grid of a Bode or PSD plot, the library's
    (:func:`railride.analysis.transmissibility`, :func:`railride.analysis.output_psd`)
    and the CLI's ``--fmin/--fmax/--points``: ``geomspace(lo, hi, n)``
    from 0.05 Hz to 50 Hz, 2000 points. [Hz, Hz, -]
``marginal_rtol`` : float
    The marginal-mode classifier (:func:`railride._lti.marginal_modes`): an
    eigenvalue with ``Re(lambda) >= -marginal_rtol * rho`` is marginal (or
    unstable above ``+marginal_rtol * rho``), ``rho = max(1, max |lambda|)``
    the spectral radius of the system's (one design's) eigenvalues. For the
    half-vehicle ``rho`` is about 1e3 1/s (Table 2), so the threshold is about
    1e-6 1/s: the rigid-body modes of zero longitudinal weights come out of
    ``eig`` at ``|lambda|`` of 0 to ~1e-8, the slowest physical mode (Table 2)
    decays at 0.57 1/s. The residue engine used this rule before; the
    random-response plant's per-eigenvalue 1e-8 ``max(1, |lambda|)`` decides
    the same for every model of the test suite. The spectral radius, not
    ``||A||_1``: a closed loop with large gains has ``||A||_1`` of 5e8 beside
    eigenvalues below 1.2e3, and a scale of ``||A||`` made its slow, damped
    track-model pole (-0.135 1/s) marginal. The Krylov and PBH splits of the
    active plants keep their ``||A||``-scaled rank tolerance (``krylov_rtol``). [-]
``krylov_rtol`` : float
    Rank decisions of the reachability and PBH tests
    (:func:`railride._lti.reachable_basis`, :func:`railride._lti.pbh_deficient`):
    a singular value below it times the matrix's scale is zero. [-]
``modal_cond`` : float
    The modal evaluation (:func:`railride._lti.modal_form`): above this
    estimate ``||V||_F ||V^-1||_F`` of the (balanced) eigenvector matrix's
    condition number a response is evaluated by direct solves instead. The
    modal form's relative roundoff is about ``eps cond(V)``, below 1e-8
    under it. [-]
``ripple_tol`` : float
    The ripple band of the frequency-integration engine
    (:data:`railride.analysis._spectral.RIPPLE_TOL`, why its value is
    documented there), used by the random-response and the batched grid
    engines. [-]

``null_rtol`` : float
    The null-space test (:func:`railride._lti.null_space`): a singular value
    of a dimensionless matrix, scaled to entries of order one, at most
    ``null_rtol * max(sigma_max, 1)`` is zero. Used for the rigid-body
    directions of the modal analysis (the equilibrated mass-normalised
    stiffness, and of its null vectors those the damping annihilates too), of
    the residue engine's block deflation (``K~ n = C~ n = 0``) and for the
    commutant of the affine model's block split (its exact symmetries).
    Those null spaces are structural, zero to roundoff (singular values of
    1e-17 to 1e-15), while the weakest coupling a design keeps is far above
    1e-10 (a longitudinal weight of 0.03, the first step of a 0:3:101 sweep,
    leaves about 1e-3); a value between decides the same way. A grounding
    softer than 1e-10 of the equilibrated stiffness (a spring rate below 1e-5
    of its neighbours') is a rigid-body direction. It replaces three
    tolerances (256 eps times the size, 1e-10 and 1e-9) that decided alike
    on every model of the test suite. [-]
"""

__all__ = ["DEFAULTS", "default_frequency_grid"]

DEFAULTS = {
    "frequency_grid_hz": (0.05, 50.0, 2000),
    "marginal_rtol": 1e-9,
    "krylov_rtol": 1e-9,
    "modal_cond": 1e8,
    "ripple_tol": 1e-6,
    "null_rtol": 1e-10,
}


def default_frequency_grid():
    """The default frequency grid, ``geomspace`` of :data:`DEFAULTS` ``["frequency_grid_hz"]``.

    Returns
    -------
    numpy.ndarray
        Frequencies, shape (2000,). [Hz]

    Examples
    --------
    >>> f = default_frequency_grid()
    >>> float(f[0]), float(f[-1]), f.size
    (0.05, 50.0, 2000)
    """
    import numpy as np

    lo, hi, n = DEFAULTS["frequency_grid_hz"]
    return np.geomspace(lo, hi, n)

"""The half-vehicle as an affine function of the four longitudinal coefficients
``theta = (k_1x, c_1x, k_2x, c_2x)``: ``K(theta) = K0 + sum_i theta_i K_i``.
"""

from __future__ import annotations
import numpy as np
from ..._errors import ModelError, ParameterError
from ..._lti import null_space
from ..._validate import real_array
from ...vehicle.linear_model import LinearModel
from ...vehicle.model import HalfVehicle
from ...vehicle.parameters import VehicleParameters, check_weight

__all__ = ['COEFFICIENTS', 'OUTPUT_PARTS', 'AffineHalfVehicle', 'stage_coefficients', 'coefficient_weights', 'check_weights']


#: The four longitudinal coefficients the designs vary, in this order.
COEFFICIENTS = ("k_1x", "c_1x", "k_2x", "c_2x")

#: The output-row parts of :attr:`AffineHalfVehicle.parts`:
#: ``y = C_q q + C_v q' + C_a q'' + D_u u + D_v u'``.
OUTPUT_PARTS = ("C_q", "C_v", "C_a", "D_u", "D_v")



# ------------------------------------------------------------ affine model
class AffineHalfVehicle:
    """The half-vehicle's matrices as affine functions of the coefficients.

    Parameters
    ----------
    params : VehicleParameters, optional
        Base vehicle (default Table 2). Its longitudinal coefficients are
        the reference values that weights multiply.
    formulation : {"lagrange", "paper"}
        Passed to the model class.
    model_class : callable
        ``model_class(params, formulation)`` builds the linear model
        (:class:`~railride.vehicle.linear_model.LinearModel`); default
        :class:`~railride.vehicle.model.HalfVehicle`. Here a second vehicle
        model plugs into the batched sweeps and the optimizer; the engines
        need its mass matrix diagonal and regular (refused otherwise), unless
        the vehicle has networks (:mod:`railride.analysis.batched._networks`).
    constants : sequence of str
        Named network constants (``inerter(b_2z = 2000.0)``) that the
        designs vary too, after the four coefficients: a design is then
        ``(k_1x, c_1x, k_2x, c_2x, *constants)`` in SI units.

    Attributes
    ----------
    base : numpy.ndarray
        The base vehicle's ``(k_1x, c_1x, k_2x, c_2x)`` and named constants,
        shape (n_coefficients,). [N/m, N s/m, N/m, N s/m, SI]
    coefficients : tuple of str
        :data:`COEFFICIENTS` followed by the named constants.
    has_networks : bool
        True for a vehicle with networks: ``M`` then depends on the design
        (:meth:`mass`) and may be singular.
    outputs : tuple of str
        Every output name of the model.
    dofs, inputs, track_inputs : tuple of str
        The model's coordinates, wheel inputs and track inputs
        (:class:`~railride.vehicle.linear_model.LinearModel`).
    track_columns : list of int
        Positions of :attr:`track_inputs` in :attr:`inputs`.
    model_class : callable
        The model class given.
    parts : dict
        The affine parts ``(x0, dx)`` of ``"K"``, ``"C"``, ``"K_u"``,
        ``"C_u"`` and of the output rows :data:`OUTPUT_PARTS` (every output,
        in :attr:`outputs` order): ``x(theta) = x0 + sum_i theta_i dx_i``,
        ``dx`` of shape (4, ...). Combine them with :meth:`combine`.
    """

    def __init__(self, params: VehicleParameters | None = None, formulation: str = "lagrange",
                 model_class=HalfVehicle, constants=()):
        if params is None:
            params = VehicleParameters()
        if not isinstance(params, VehicleParameters):
            raise ParameterError(f"params: expected a VehicleParameters, got {type(params).__name__}")
        self.params, self.formulation, self.model_class = params, formulation, model_class
        self.coefficients = COEFFICIENTS + _check_constants(params, constants)
        self.has_networks = params.networks is not None
        if self.has_networks:
            from ._networks import network_parts

            network_parts(self)
            return
        zero = params.replace(**{c: 0.0 for c in COEFFICIENTS})
        m0 = model_class(zero, formulation)
        if not isinstance(m0, LinearModel):
            raise ParameterError(f"model_class: expected a LinearModel class such as HalfVehicle, got "
                                 f"{getattr(model_class, '__name__', type(model_class).__name__)}")
        # Unit-coefficient matrices from models built at a reference value of
        # each coefficient (its base value, or 1e6 if that is zero), divided
        # back: differencing at a unit value would lose ~10 digits to K0.
        ref = [getattr(params, c) or 1e6 for c in COEFFICIENTS]
        units = [model_class(zero.replace(**{c: r}), formulation) for c, r in zip(COEFFICIENTS, ref)]
        self.outputs = m0.outputs
        self.dofs, self.inputs, self.track_inputs = m0.dofs, m0.inputs, m0.track_inputs
        self.track_columns = [m0.inputs.index(u) for u in m0.track_inputs]
        self._geometry = m0
        self.M = np.array(m0.M)
        self.m_diag = np.diag(self.M).copy()
        if not np.allclose(self.M, np.diag(self.m_diag)) or not np.all(self.m_diag > 0):
            raise ModelError("M: expected a diagonal mass matrix with every mass > 0 (the batched engines "
                             "invert it; a model with massless coordinates needs the single-design functions)")

        def parts(get):
            x0 = np.array(get(m0), dtype=float)
            dx = np.array([(np.array(get(u), dtype=float) - x0) / r for u, r in zip(units, ref)])
            return x0, dx

        self.parts = {"K": parts(lambda m: m.K), "C": parts(lambda m: m.C),
                      "K_u": parts(lambda m: m.K_u), "C_u": parts(lambda m: m.C_u)}
        # Output rows of every output: y = Cq q + Cv q' + Ca q'' + Du u + Dv u'
        for i, key in enumerate(OUTPUT_PARTS):
            self.parts[key] = parts(lambda m, i=i: m.output_matrices(self.outputs)[i])
        self._out_index = {o: i for i, o in enumerate(self.outputs)}
        self.base = np.array([getattr(params, c) for c in COEFFICIENTS], dtype=float)
        self._check_affine(model_class(params, formulation))

    def wheel_offsets(self) -> np.ndarray:
        """Distances of the track inputs behind the leading wheel (the model's geometry).

        Returns
        -------
        numpy.ndarray
            Shape (n_track,). [m]
        """
        return self._geometry.wheel_offsets()

    def modal_blocks(self):
        """Blocks of degrees of freedom that no design couples (exact symmetries of the model).

        In mass-normalised coordinates ``p = M^(1/2) q`` an orthogonal ``Q``
        such that ``Q' K~(theta) Q`` and ``Q' C~(theta) Q`` are block
        diagonal for *every* design: the invariant subspaces of the
        commutant of ``{K~_0, K~_i, C~_0, C~_i}`` (a random symmetric
        element of it, split by its eigenvalues). The symmetric vehicle
        splits into bounce-like and pitch-like blocks; a model without such
        symmetry (or with non-symmetric matrices) gives one block.

        Returns
        -------
        Q : numpy.ndarray
            Orthogonal, shape (n_dof, n_dof); columns grouped by block.
        blocks : list of slice
            The columns of each block, in order.
        """
        if getattr(self, "_blocks", None) is None:
            self._blocks = _commutant_blocks(self.M, self.parts["K"], self.parts["C"])
        return self._blocks

    def _check_affine(self, ref: HalfVehicle) -> None:
        """Verify that the affine model reproduces the base vehicle."""
        K, C, Ku, Cu = self.matrices(self.base[None, :])
        for name, a, b in (("K", K[0], ref.K), ("C", C[0], ref.C),
                           ("K_u", Ku[0], ref.K_u), ("C_u", Cu[0], ref.C_u)):
            if not np.allclose(a, b, rtol=1e-10, atol=1e-9 * max(1.0, np.abs(b).max())):
                raise ModelError(
                    f"{name}: not affine in {', '.join(COEFFICIENTS)} for formulation "
                    f"{self.formulation!r}; expected K = K0 + sum theta_i K_i")

    @staticmethod
    def combine(parts, theta, select=None):
        """``x0 + sum_i theta_i dx_i`` for designs ``theta``.

        Parameters
        ----------
        parts : tuple of numpy.ndarray
            ``(x0, dx)``, an entry of :attr:`parts`.
        theta : numpy.ndarray
            Designs, shape (N, 4). [SI]
        select : sequence of int, optional
            Rows of ``x0`` to keep (outputs).

        Returns
        -------
        numpy.ndarray
            Shape (N, ...) of ``x0``.
        """
        x0, dx = parts
        if select is not None:
            x0, dx = x0[select], dx[:, select]
        return x0[None] + np.tensordot(theta, dx, axes=(1, 0))

    def check_theta(self, theta) -> np.ndarray:
        """Validate designs: shape (N, 4), finite, >= 0.

        Parameters
        ----------
        theta : array_like
            Designs ``(k_1x, c_1x, k_2x, c_2x)``, shape (N, 4) (one design
            may be given as shape (4,)). [N/m, N s/m, N/m, N s/m]

        Returns
        -------
        numpy.ndarray
            Shape (N, 4). [N/m, N s/m, N/m, N s/m]

        Raises
        ------
        ParameterError
            For another shape, a non-finite or a negative coefficient.
        """
        t = np.asarray(theta, dtype=float)
        if t.ndim == 1:
            t = t[None, :]
        if t.ndim != 2 or t.shape[1] != len(self.coefficients):
            raise ParameterError(f"theta: expected shape (N, {len(self.coefficients)}) of "
                                 f"({', '.join(self.coefficients)}), got shape {t.shape}")
        if not np.all(np.isfinite(t)) or np.any(t < 0):
            bad = t[~(np.isfinite(t) & (t >= 0))][0]
            raise ParameterError(f"theta: expected finite coefficients >= 0, got {bad!r}")
        return t

    def matrices(self, theta):
        """Batched K, C (N, n_dof, n_dof) and K_u, C_u (N, n_dof, 8) of the designs.

        Parameters
        ----------
        theta : array_like
            Designs ``(k_1x, c_1x, k_2x, c_2x)``, shape (N, 4). [N/m, N s/m, N/m, N s/m]

        Returns
        -------
        K, C, K_u, C_u : numpy.ndarray
            [N/m, N s/m, N/m, N s/m] (rotational rows per rad)
        """
        theta = np.asarray(theta, dtype=float)
        return tuple(self.combine(self.parts[k], theta) for k in ("K", "C", "K_u", "C_u"))

    def mass(self, theta):
        """Batched mass matrices (N, n_dof, n_dof) of the designs.

        Parameters
        ----------
        theta : array_like
            Designs, shape (N, n_coefficients). [SI]

        Returns
        -------
        numpy.ndarray
            ``M``; the same for every design unless a named inertance is a
            coefficient. [kg, kg m^2]
        """
        theta = np.asarray(theta, dtype=float)
        if "M" not in self.parts:
            return np.broadcast_to(self.M, (theta.shape[0],) + self.M.shape)
        return self.combine(self.parts["M"], theta)

    def output_matrices(self, outputs, theta):
        """Batched output rows Cq, Cv, Ca (N, n_out, n_dof) and Du, Dv (N, n_out, 8).

        Parameters
        ----------
        outputs : sequence of str
            Output names (:attr:`outputs`).
        theta : array_like
            Designs ``(k_1x, c_1x, k_2x, c_2x)``, shape (N, 4). [N/m, N s/m, N/m, N s/m]

        Returns
        -------
        Cq, Cv, Ca, Du, Dv : numpy.ndarray
            ``y = Cq q + Cv q' + Ca q'' + Du u + Dv u'``. [output unit per state or input unit]
        """
        idx = [self.output_index(o) for o in outputs]
        theta = np.asarray(theta, dtype=float)
        return tuple(self.combine(self.parts[k], theta, idx) for k in OUTPUT_PARTS)

    def output_index(self, output: str) -> int:
        """Position of an output in :attr:`outputs`.

        Parameters
        ----------
        output : str
            Output name.

        Returns
        -------
        int

        Raises
        ------
        ModelError
            For an unknown name (the message lists the valid ones).
        """
        try:
            return self._out_index[output]
        except (KeyError, TypeError):
            raise ModelError(
                f"output {output!r}: unknown; expected one of {', '.join(self.outputs)}") from None

    def parameters(self, theta_row) -> VehicleParameters:
        """The VehicleParameters of one design.

        Parameters
        ----------
        theta_row : array_like
            ``(k_1x, c_1x, k_2x, c_2x)``, shape (4,). [N/m, N s/m, N/m, N s/m]

        Returns
        -------
        VehicleParameters
        """
        theta_row = [float(x) for x in theta_row]
        p = self.params.replace(**dict(zip(COEFFICIENTS, theta_row)))
        extra = dict(zip(self.coefficients[len(COEFFICIENTS):], theta_row[len(COEFFICIENTS):]))
        return p.replace(networks=p.networks.with_constants(extra)) if extra else p

    def model(self, theta_row) -> HalfVehicle:
        """The linear model (of :attr:`model_class`) of one design (for reference checks).

        Parameters
        ----------
        theta_row : sequence of float
            The design, as in :meth:`parameters`. [N/m, N s/m, N/m, N s/m]

        Returns
        -------
        HalfVehicle
            Built with :attr:`formulation`.
        """
        return self.model_class(self.parameters(theta_row), self.formulation)



def _check_constants(params, constants) -> tuple:
    """The named network constants a design varies, checked against the vehicle's networks."""
    if isinstance(constants, str) or not isinstance(constants, (list, tuple)):
        raise ParameterError(f"constants: expected a sequence of named network constants, got {constants!r}")
    known = params.networks.constants if params.networks is not None else {}
    for c in constants:
        if not isinstance(c, str) or c not in known:
            raise ParameterError(
                f"constant {c!r}: not a named constant of the vehicle's networks; expected one of "
                f"{', '.join(known) or '(none: name one, e.g. inerter(b_2z = 2000.0))'}")
    if len(set(constants)) != len(constants):
        raise ParameterError(f"constants: {list(constants)!r} names one twice; expected each once")
    return tuple(constants)


#: Block split: a matrix entry below this fraction of the matrix's largest
#: counts as zero (commutant null space, off-block residue). [-]
_BLOCK_TOL = 1e-12


def _commutant_blocks(M, *parts):
    """:meth:`AffineHalfVehicle.modal_blocks` from the affine parts (x0, dx) of K and C.

    The commutant (the matrices ``Z`` with ``X Z = Z X`` for every mass-normalised
    part ``X``, each scaled to unit largest entry) is the null space of the
    stacked Kronecker equations by the one test :func:`railride._lti.null_space`.
    """
    n = M.shape[0]
    h = 1.0 / np.sqrt(np.diag(M))
    mats = []
    for x0, dx in parts:
        for x in (x0, *dx):
            x = h[:, None] * np.asarray(x, float) * h[None, :]
            scale = np.abs(x).max()
            if scale > 0:
                mats.append(x / scale)
    single = (np.eye(n), [slice(0, n)])
    if n < 2 or not mats or any(np.abs(x - x.T).max() > _BLOCK_TOL for x in mats):
        return single
    eye = np.eye(n)
    # X Z = Z X for every X: (I kron X - X' kron I) vec(Z) = 0 (vec by columns)
    L = np.vstack([np.kron(eye, x) - np.kron(x.T, eye) for x in mats])
    count, vh = null_space(L)                  # every matrix scaled to unit largest entry
    null = vh[n * n - count:]
    if null.shape[0] <= 1:
        return single
    rng = np.random.default_rng(12345)
    Z = (rng.standard_normal(null.shape[0]) @ null).reshape(n, n, order="F")
    Z = Z + Z.T
    w, Q = np.linalg.eigh(Z)
    gap = 1e-6 * max(np.abs(w).max(), 1e-300)
    cuts = [0] + [k for k in range(1, n) if w[k] - w[k - 1] > gap] + [n]
    blocks = [slice(a, b) for a, b in zip(cuts[:-1], cuts[1:])]
    if len(blocks) < 2:
        return single
    for x in mats:                               # every coupling between blocks zero to roundoff
        y = Q.T @ x @ Q
        for b in blocks:
            y[b, b] = 0.0
        if np.abs(y).max() > 1e3 * _BLOCK_TOL:
            return single
    return Q, blocks



def stage_coefficients(base, primary, secondary) -> np.ndarray:
    """Designs from stage weights: ``(wp k_1x, wp c_1x, ws k_2x, ws c_2x)``.

    Parameters
    ----------
    base : array_like
        Reference ``(k_1x, c_1x, k_2x, c_2x)``, shape (4,). [SI]
    primary, secondary : array_like
        Weights (same shape, broadcast), >= 0. [-]

    Returns
    -------
    numpy.ndarray
        Shape (N, 4), N the number of weight pairs.
    """
    wp = np.atleast_1d(real_array("primary", primary, finite=False, nonempty=False)).ravel()
    ws = np.atleast_1d(real_array("secondary", secondary, finite=False, nonempty=False)).ravel()
    check_weights("primary", wp)
    check_weights("secondary", ws)
    if wp.size == 0 or wp.shape != ws.shape:
        raise ParameterError(f"primary, secondary: got {wp.size} and {ws.size} weights; expected the same "
                             f"number, at least one")
    base = _base(base)
    return np.column_stack([wp * base[0], wp * base[1], ws * base[2], ws * base[3]])



def coefficient_weights(base, weights) -> np.ndarray:
    """Designs from per-coefficient weights.

    Parameters
    ----------
    base : array_like
        Reference ``(k_1x, c_1x, k_2x, c_2x)``, shape (4,). [N/m, N s/m, N/m, N s/m]
    weights : array_like
        Weights per coefficient, >= 0, shape (N, 4) or (4,). [-]

    Returns
    -------
    numpy.ndarray
        ``weights * base``, shape (N, 4). [N/m, N s/m, N/m, N s/m]
    """
    w = real_array("weights", weights, ndim=(1, 2), finite=False)
    w = w[None, :] if w.ndim == 1 else w
    if w.shape[1] != len(COEFFICIENTS):
        raise ParameterError(f"weights: got shape {w.shape}; expected (N, {len(COEFFICIENTS)}) or "
                             f"({len(COEFFICIENTS)},), one weight per {', '.join(COEFFICIENTS)}")
    for i, c in enumerate(COEFFICIENTS):
        check_weights(c, w[:, i])
    return w * _base(base)[None, :]


def _base(base) -> np.ndarray:
    b = real_array("base", base)
    if b.shape != (len(COEFFICIENTS),):
        raise ParameterError(f"base: got shape {b.shape}; expected ({len(COEFFICIENTS)},), the reference "
                             f"{', '.join(COEFFICIENTS)}")
    return b



def check_weights(name, w):
    """Check weights: finite and >= 0.

    Parameters
    ----------
    name : str
        The argument's name, for the message.
    w : numpy.ndarray
        Weights. [-]

    Raises
    ------
    ParameterError
        Naming the first bad value.
    """
    label = name if isinstance(name, str) else "weights"
    w = np.atleast_1d(real_array(label, w, finite=False))
    bad = w[~(np.isfinite(w) & (w >= 0))]
    if bad.size:
        check_weight(name, float(bad[0]))   # raises the ParameterError naming the value

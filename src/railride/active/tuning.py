"""Active suspension controllers: LQR, LQR with track model, LQG, H2-LMI, skyhook.

Every controller acts on an :class:`~railride.active.plants.ActuatedPlant` and
gives one closed-loop python-control system whose inputs are the vertical
wheel displacements ``z_w1..z_w4`` [m] and whose outputs include the ride
outputs, every suspension deflection and the actuator forces
``actuator_force_<element>`` [N]; :func:`evaluate_controller` runs it under the coherent
track input and :func:`design_controller` tunes it to a force budget.

The design problem (all controllers except skyhook)
    Performance outputs ``y`` (default: floor accelerations for vertical
    actuators, ``l_c * theta_c_ddot`` for longitudinal ones) pass through a
    frequency weighting ``W`` (default Sperling, vertical) whose states are
    appended to the plant's; the cost is::

        J = integral( sum_i w_i (W y_i)^2 + q_d sum_j (d_j / d_ref)^2
                      + rho sum_k (F_k / F_ref)^2 ) dt

    with ``d_j`` the deflections of the actuated elements, ``d_ref`` =
    :data:`DEFLECTION_SCALE_M` and ``F_ref`` = :data:`FORCE_SCALE_N`. It is
    written as ``z = C_z x + D_zu F`` so that ``Q = C_z^T C_z``,
    ``N = C_z^T D_zu``, ``R = D_zu^T D_zu``. LQR solves it with
    :func:`control.lqr`; :func:`h2_lmi_gain` solves the same problem as a
    linear matrix inequality in cvxpy (the H2-optimal state feedback), which
    must give the same gain.

The weighting filter states belong to the controller: they are driven by
the measured performance outputs, so "full state" LQR means the plant state
plus these filter states.

Track colour
    The LQR gain does not depend on the disturbance: it is optimal for
    white noise into any state (:func:`lqr_cost`), not for the coloured,
    delayed track, under which another static gain (skyhook) can have a
    lower value of the same cost (:func:`track_cost`). ``lqr-track``
    (:func:`lqr_track_design`) adds the track shaping filter to the design
    model and feeds back the track states, assumed measured; LQG estimates
    them.
"""

from __future__ import annotations
import math
from .._errors import ControllerError, OptimizationError
from .._validate import instance_of, real_number
from .plants import ActuatedPlant
from .problem import ControllerDesign, passive_design
from .lqr import _UNSET, lqr_design, lqr_track_design, resolve_cost
from .h2 import h2_lmi_design
from .skyhook import skyhook_design
from .lqg import lqg_design
from .evaluation import evaluate_controller
from .names import CONTROLLERS

__all__ = ['RHO_RANGE', 'C_SKY_RANGE', 'design_controller']




def _solve_budget(fn, lo, hi, target, g_lo, g_hi, rtol=2e-3, iterations=60):
    """Parameter x in [lo, hi] with fn(x) (the largest force RMS) just within ``target``.

    Regula falsi (Illinois) on ``g(log x) = log(fn / target)``, which is
    monotone and nearly linear (force RMS is close to a power of rho or
    c_sky); ``g_lo`` and ``g_hi`` are g at the ends and must differ in sign.
    Returns the end of the final bracket with ``g <= 0`` (within budget),
    at most ``rtol`` below the budget.
    """
    half = rtol / 2       # aim at the middle of [-rtol, 0] so that the answer is feasible
    h = lambda l: math.log(fn(math.exp(l)) / target) + half   # noqa: E731
    a, b, fa, fb = math.log(lo), math.log(hi), g_lo + half, g_hi + half
    for x, fx in ((a, fa), (b, fb)):
        if abs(fx) <= half:
            return math.exp(x)
    for _ in range(iterations):
        c = b - fb * (b - a) / (fb - fa)
        fc = h(c)
        if abs(fc) <= half:
            return math.exp(c)
        if fc * fb < 0:
            a, fa = b, fb
        else:
            fa = fa / 2   # Illinois: keep the stale end from stalling the secant
        b, fb = c, fc
    raise OptimizationError(f"max_force_rms: the force budget {target:g} N was not met to "
                            f"{rtol:g} within {iterations} iterations")



def _within_budget(fn, lo, hi, target, force_grows, lightest):
    """The parameter in [lo, hi] with the most control within the force budget.

    ``fn(x)``: largest force RMS at ``x`` [N], growing with ``x`` if
    ``force_grows`` (c_sky), else falling (rho). The heavy end if it is
    within ``target``; else :func:`_solve_budget` between the ends.
    """
    g_lo, g_hi = math.log(fn(lo) / target), math.log(fn(hi) / target)
    g_light, g_heavy, heavy = (g_lo, g_hi, hi) if force_grows else (g_hi, g_lo, lo)
    if g_light > 0:
        raise ControllerError(f"max_force_rms: {target:g} N is below the force of the {lightest}")
    if g_heavy <= 0:
        return heavy
    return _solve_budget(fn, lo, hi, target, g_lo, g_hi)



#: Search ranges of the tuned parameters.
RHO_RANGE = (1e-8, 1e8)

C_SKY_RANGE = (1e2, 1e7)     # [N s/m]



def design_controller(plant: ActuatedPlant, controller: str, track: str, speed_kmh: float,
                      max_force_rms: float = 3000.0, cost: str | None = None, **options) -> ControllerDesign:
    """Design a controller whose largest actuator force RMS meets a budget.

    LQR, lqr-track, LQG and H2-LMI: the smallest ``rho`` in :data:`RHO_RANGE` with
    ``max_k RMS(F_k) <= max_force_rms``, to 0.2 % of the budget (regula
    falsi on ``log rho``; the
    H2-LMI takes the ``rho`` found for LQR — the same problem — and solves
    the LMI once). Skyhook: the largest ``c_sky`` in :data:`C_SKY_RANGE`
    within the budget.

    Parameters
    ----------
    plant : ActuatedPlant
        The actuated plant.
    controller : {"lqr", "lqr-track", "lqg", "skyhook", "h2-lmi", "passive"}
        The controller to design.
    track : str
        Track spectrum name (also gives the shaping filter of LQG and
        lqr-track).
    speed_kmh : float
        [km/h]
    max_force_rms : float
        Force budget per actuator, > 0. [N]
    cost : str, optional
        LQR and H2-LMI: a named cost of :data:`railride.active.COSTS`
        (default ``"body-acceleration"``, unless ``performance`` or
        ``weighting`` is given). lqr-track and LQG keep their
        Sperling-weighted default and accept only ``"sperling-weighted"``.
        The result's ``info["cost"]`` names the cost used.
    **options
        Passed to the design function (``performance``, ``weighting``,
        ``deflection_weight``; LQR: ``feedback``; LQG: ``measurements``,
        noise densities; lqr-track: ``velocity_bandwidth_hz``).

    Raises
    ------
    ControllerError
        For an unknown controller, a bad budget, or a budget that even the
        lightest control in range exceeds.
    """
    instance_of("plant", plant, ActuatedPlant, "an ActuatedPlant (actuated_plant)")
    if controller == "passive":
        return passive_design(plant)
    if controller not in CONTROLLERS:
        raise ControllerError(f"controller: unknown {controller!r}; expected one of "
                              f"{', '.join(CONTROLLERS + ('passive',))}")
    max_force_rms = real_number("max_force_rms", max_force_rms, "(a force RMS) [N]", ControllerError, minimum=0,
                                strict=True)

    def force(make):
        return lambda x: evaluate_controller(make(x), track, speed_kmh, forces_only=True).max_n

    def remembered(make):
        """``make``, keeping its designs: the budget search's last design is the one returned, not re-solved."""
        designs = {}
        return lambda x: designs[x] if x in designs else designs.setdefault(x, make(x))

    if controller == "skyhook" and cost is not None:
        raise ControllerError(f"cost: the skyhook controller has no cost, got {cost!r}")
    if controller == "skyhook":
        if options:
            raise ControllerError(f"controller 'skyhook': takes no design options, got {', '.join(options)}")
        make = remembered(lambda c: skyhook_design(plant, c))
        lo, hi = C_SKY_RANGE
        return make(_within_budget(force(make), lo, hi, max_force_rms, True,
                                   f"lightest skyhook (c_sky = {lo:g} N s/m)"))

    if controller in ("lqg", "lqr-track"):
        if "feedback" in options:
            raise ControllerError(f"feedback: used by the lqr and h2-lmi controllers only, got controller "
                                  f"{controller!r}")
        if cost not in (None, "sperling-weighted"):
            raise ControllerError(f"cost: controller {controller!r} uses the 'sperling-weighted' cost "
                                  f"(or explicit performance/weighting), got {cost!r}")
        cost_name = "sperling-weighted" if not ({"performance", "weighting"} & set(options)) else "custom"
    else:
        cost_name, perf, wt = resolve_cost(plant, cost, options.pop("performance", None),
                                           options.pop("weighting", _UNSET))
        options = {**options, "performance": perf, "weighting": wt}
    if controller in ("lqg", "lqr-track"):
        from ..track.spectra import track_spectrum

        shaping = track_spectrum(track).shaping_filter(speed_kmh)
        fn = lqg_design if controller == "lqg" else lqr_track_design
        if controller == "lqr-track":
            bad = sorted(set(options) - {"performance", "weighting", "deflection_weight",
                                         "velocity_bandwidth_hz"})
            if bad:
                raise ControllerError(f"controller {controller!r}: unknown option(s) {', '.join(bad)}")
        make = remembered(lambda r: fn(plant, shaping, r, **options))
    else:
        lqr_options = {k: v for k, v in options.items()
                       if k in ("performance", "weighting", "deflection_weight")}
        feedback = options.get("feedback", "physical")
        if controller == "h2-lmi" and feedback != "physical":
            raise ControllerError(f"feedback: the h2-lmi controller acts on the physical state, got {feedback!r}")
        if set(options) - set(lqr_options) - {"feedback"}:
            bad = sorted(set(options) - set(lqr_options) - {"feedback"})
            raise ControllerError(f"controller {controller!r}: unknown option(s) {', '.join(bad)}")
        make = remembered(lambda r: lqr_design(plant, r, feedback=feedback, **lqr_options))
    lo, hi = RHO_RANGE
    rho = _within_budget(force(make), lo, hi, max_force_rms, False, f"lightest design (rho = {hi:g})")
    if controller == "h2-lmi":
        try:
            design = h2_lmi_design(plant, rho, **lqr_options)
        except (ControllerError, OptimizationError):
            if rho > lo * (1 + 1e-9):
                raise
            # the budget is not binding: the design at the range's end is too stiff for the LMI solver
            raise ControllerError(
                f"max_force_rms: {max_force_rms:g} N is more than the strongest design in range uses "
                f"({force(make)(lo):.4g} N at rho = {lo:g}), and the H2-LMI solver does not reach that design to "
                f"its accuracy; expected a budget the design uses, at most that") from None
        design.info.update(cost=cost_name, feedback="physical")
        return design
    design = make(rho)
    design.info["cost"] = cost_name
    return design

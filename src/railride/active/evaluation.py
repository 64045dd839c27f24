"""Evaluation of a controller under the exact coherent track, and the comfort goal.
"""

from __future__ import annotations
import math
from dataclasses import dataclass, field
import control
import numpy as np
from .._errors import ControllerError
from .._validate import instance_of, real_number
from .problem import ControllerDesign, DEFLECTION_SCALE_M, DesignProblem, FORCE_SCALE_N, evaluation_outputs

__all__ = ['track_cost', 'RIDE_OUTPUTS', 'FLOOR_OUTPUTS', 'ActiveEvaluation', 'ActuatorForces', 'evaluate_controller', 'GOAL_REDUCTION_PERCENT', 'comfort_goal', 'ActiveComparison', 'compare_with_passive', 'COMPARED_METRICS']



def track_cost(problem: DesignProblem, design: ControllerDesign, track: str, speed_kmh: float) -> dict:
    """The design problem's cost rate under the coherent track, term by term.

    ``J = sum_i w_i RMS(W y_i)^2 + q_d sum_j (RMS(d_j) / d_ref)^2
    + rho sum_k (RMS(F_k) / F_ref)^2`` with every RMS from
    :func:`railride.analysis.random_response.track_response_rms` on ``design``'s closed loop
    (exact wheel delays): the quantity an LQR would minimize if it knew the
    track. Works for any controller, including skyhook and passive.

    Parameters
    ----------
    problem : DesignProblem
        Gives the outputs, weighting and weights (e.g. an LQR's ``problem``).
    design : ControllerDesign
        The closed loop to evaluate (same plant).
    track : str
        Track spectrum name.
    speed_kmh : float
        [km/h]

    Returns
    -------
    dict
        ``performance`` (output -> weighted term), ``deflection``, ``force``
        (element -> term) and ``total``. [-]
    """
    instance_of("problem", problem, DesignProblem, "a DesignProblem (design_problem)")
    instance_of("design", design, ControllerDesign, "a ControllerDesign (design_controller)")
    from ..analysis.random_response import TrackResponse

    if design.plant is not problem.plant:
        raise ControllerError("design: expected a closed loop on the problem's plant")
    shared = TrackResponse(_io_system(design.closed_loop), track, speed_kmh, problem.plant.model.params)

    def ms(output, weighting=None):
        return shared(output, weighting) ** 2

    wt = problem.weighting if problem.filter is not None else None
    perf = {o: w * ms(o, wt) for o, w in problem.performance.items() if w > 0}
    defl = {}
    if problem.deflection_weight > 0:
        defl = {e: problem.deflection_weight * ms(f"deflection_{e}") / DEFLECTION_SCALE_M ** 2
                for e in problem.plant.actuators}
    force = {e: (0.0 if design.controller == "passive"
                 else problem.rho * ms(f"actuator_force_{e}") / FORCE_SCALE_N ** 2)
             for e in problem.plant.actuators}
    total = sum(perf.values()) + sum(defl.values()) + sum(force.values())
    return {"performance": perf, "deflection": defl, "force": force, "total": total}




# ------------------------------------------------------------ evaluation
#: Ride outputs reported Sperling-weighted (with W_z) and unweighted.
RIDE_OUTPUTS = ("z_front_ddot", "z_centre_ddot", "z_rear_ddot", "theta_c_ddot")


#: The floor points among :data:`RIDE_OUTPUTS` (Sperling-weighted in evaluations).
FLOOR_OUTPUTS = RIDE_OUTPUTS[:3]



def _io_system(cl: control.StateSpace) -> control.StateSpace:
    """The closed loop without marginal modes the track cannot reach (exact)."""
    from .plants import remove_unreachable_marginal_modes

    A, B, C, _, reduced = remove_unreachable_marginal_modes(cl.A, cl.B, cl.C)
    if not reduced:
        return cl
    return control.ss(A, B, C, cl.D, inputs=list(cl.input_labels), outputs=list(cl.output_labels),
                      name=cl.name)



@dataclass(frozen=True)
class ActiveEvaluation:
    """Ride, force and deflection RMS of one closed loop under a track.

    Attributes
    ----------
    controller : str
    layout : str
    track : str
    speed_kmh : float
        [km/h]
    sperling_rms : dict
        Sperling-weighted RMS (vertical weighting) of the floor outputs
        :data:`FLOOR_OUTPUTS`. [m/s^2]
    sperling_wz : dict
        Sperling's W_z (Eq. 1) from these RMS values. [-]
    we_rms : dict
        ISO 2631-1 We-weighted RMS (the weighting for rotational vibration)
        of the body pitch acceleration ``theta_c_ddot``. [rad/s^2]
    rms : dict
        Unweighted RMS of :data:`RIDE_OUTPUTS`. [m/s^2], [rad/s^2]
    actuator_force_rms_n : list of float
        RMS force of each actuator (zero for passive). [N]
    deflection_rms_m : dict
        RMS of every suspension deflection. [m]
    poles : numpy.ndarray
        Closed-loop poles. [rad/s]
    parameter : float or None
        ``rho`` [-] or ``c_sky`` [N s/m] of the design.
    """

    controller: str
    layout: str
    track: str
    speed_kmh: float
    sperling_rms: dict
    sperling_wz: dict
    rms: dict
    actuator_force_rms_n: list
    deflection_rms_m: dict
    poles: np.ndarray
    parameter: float | None = None
    we_rms: dict = field(default_factory=dict)

    @property
    def max_real_pole(self) -> float:
        """Largest real part of the closed-loop poles. [1/s]"""
        return float(self.poles.real.max()) if self.poles.size else -math.inf

    def metrics(self) -> dict:
        """Flat dict for JSON: ``<floor>_sperling_rms``, ``<floor>_sperling_wz``, ``theta_c_ddot_we_rms``,
        ``<output>_rms``, ..."""
        out = {}
        for o in FLOOR_OUTPUTS:
            if o in self.sperling_rms:
                out[f"{o}_sperling_rms"] = self.sperling_rms[o]
                out[f"{o}_sperling_wz"] = self.sperling_wz[o]
        for o, v in self.we_rms.items():
            out[f"{o}_we_rms"] = v
        for o in RIDE_OUTPUTS:
            if o in self.rms:
                out[f"{o}_rms"] = self.rms[o]
        out["actuator_force_rms_n"] = list(self.actuator_force_rms_n)
        out.update({f"{k}_rms_m": v for k, v in self.deflection_rms_m.items()})
        out["closed_loop_max_real_pole"] = self.max_real_pole
        return out

    def to_dict(self) -> dict:
        """JSON-ready: the case, the controller's parameter, :meth:`metrics` and the poles."""
        from .._results import plain

        return plain({"controller": self.controller, "layout": self.layout, "track": self.track,
                      "speed_kmh": self.speed_kmh, "parameter": self.parameter, **self.metrics(),
                      "poles": np.asarray(self.poles)})

    def __str__(self) -> str:
        floors = ", ".join(f"{o} {v:.4g} m/s^2" for o, v in self.sperling_rms.items())
        forces = ", ".join(f"{f:.4g}" for f in self.actuator_force_rms_n) or "none"
        par = "" if self.parameter is None else f", parameter {self.parameter:.4g}"
        return (f"{self.controller} on {self.layout}{par}, {self.track} at {self.speed_kmh:g} km/h: "
                f"Sperling-weighted RMS {floors}; actuator force RMS [N] {forces}; "
                f"max Re(pole) {self.max_real_pole:.4g} 1/s")



@dataclass(frozen=True)
class ActuatorForces:
    """Actuator force RMS of a closed loop under the track (for tuning).

    What :func:`evaluate_controller` returns with ``forces_only=True``.

    Attributes
    ----------
    actuators : tuple of str
        The actuated suspension elements.
    rms_n : tuple of float
        Force RMS per actuator, in the order of ``actuators``. [N]
    """

    actuators: tuple
    rms_n: tuple

    @property
    def max_n(self) -> float:
        """Largest actuator force RMS (0 without actuators). [N]"""
        return max(self.rms_n, default=0.0)

    def to_dict(self) -> dict:
        """JSON-ready ``{"actuators": [...], "actuator_force_rms_n": [...]}``."""
        return {"actuators": list(self.actuators), "actuator_force_rms_n": list(self.rms_n)}

    def __str__(self) -> str:
        body = ", ".join(f"{a} {f:.4g} N" for a, f in zip(self.actuators, self.rms_n)) or "no actuators"
        return f"actuator force RMS: {body}"



def evaluate_controller(design: ControllerDesign, track: str, speed_kmh: float, forces_only: bool = False,
                        outputs=None):
    """Evaluate a closed loop under the coherent four-wheel track input.

    Every RMS comes from :func:`railride.analysis.random_response.track_response_rms` (exact
    wheel delays), on the closed loop of ``design``; the outputs share one
    eigendecomposition of the closed loop and the resolvents of their
    frequency grids.

    Parameters
    ----------
    design : ControllerDesign
        The controller and its closed loop.
    track : str
        Track spectrum name, e.g. ``"erri-low"``.
    speed_kmh : float
        Running speed. [km/h]
    forces_only : bool
        Return only the actuator force RMS (an :class:`ActuatorForces`),
        for tuning.
    outputs : sequence of str, optional
        Evaluate only these outputs: names among :data:`RIDE_OUTPUTS` and
        the plant's ``deflection_<element>`` outputs (default: all of
        them). The dicts of the result then hold only these (a floor output
        gives its Sperling-weighted and unweighted RMS, ``theta_c_ddot``
        its We-weighted and unweighted RMS); the actuator forces are always
        evaluated. Use it to compute only what is shown.

    Returns
    -------
    ActiveEvaluation or ActuatorForces

    Raises
    ------
    ControllerError
        For an output name that is not one of those above.
    """
    instance_of("design", design, ControllerDesign, "a ControllerDesign (design_controller)")
    from ..comfort.indices import sperling_wz
    from ..analysis.random_response import TrackResponse

    plant = design.plant
    rms = TrackResponse(_io_system(design.closed_loop), track, speed_kmh, plant.model.params)
    forces = [0.0 if design.controller == "passive" else rms(o) for o in plant.force_outputs]
    if forces_only:
        return ActuatorForces(tuple(plant.actuators), tuple(forces))
    deflections = [o for o in evaluation_outputs(plant) if o.startswith("deflection_")]
    if outputs is None:
        wanted = set(RIDE_OUTPUTS) | set(deflections)
    else:
        wanted = {outputs} if isinstance(outputs, str) else set(outputs)
        bad = sorted(str(o) for o in wanted - set(RIDE_OUTPUTS) - set(deflections))
        if bad:
            raise ControllerError(f"outputs: unknown {', '.join(bad)}; expected names among "
                                  f"{', '.join(RIDE_OUTPUTS + tuple(deflections))}")
    # Sperling's weighting is for translational acceleration: the floor points; body pitch (rad/s^2)
    # gets ISO 2631-1's rotational weighting We
    srms = {o: rms(o, "sperling-vertical") for o in FLOOR_OUTPUTS if o in wanted}
    we = {"theta_c_ddot": rms("theta_c_ddot", "We")} if "theta_c_ddot" in wanted else {}
    return ActiveEvaluation(
        design.controller, plant.layout, track, float(speed_kmh), srms,
        {o: float(sperling_wz(v)) for o, v in srms.items()},
        {o: rms(o) for o in RIDE_OUTPUTS if o in wanted}, forces,
        {o[len("deflection_"):]: rms(o) for o in deflections if o in wanted},
        design.poles, design.parameter, we)



#: Required reduction of the front floor's Sperling-weighted RMS against
#: passive (the active-suspension comfort goal, with 3 kN RMS per actuator). [%]
GOAL_REDUCTION_PERCENT = 40.0


def comfort_goal(active: ActiveEvaluation, passive: ActiveEvaluation, max_force_rms: float = 3000.0,
                 reduction_percent: float = GOAL_REDUCTION_PERCENT, output: str = "z_front_ddot") -> dict:
    """Whether an active design meets the comfort goal within the force budget.

    The goal: the Sperling-weighted RMS of ``output`` at least
    ``reduction_percent`` lower than passive, and every actuator's force
    RMS at most ``max_force_rms``.

    Parameters
    ----------
    active, passive : ActiveEvaluation
        The same plant, track and speed.
    max_force_rms : float
        Force budget per actuator. [N]
    reduction_percent : float
        Required reduction. [%]
    output : str
        One of :data:`RIDE_OUTPUTS`.

    Returns
    -------
    dict
        ``output``, ``weighting``, ``required_change_percent``,
        ``change_percent`` [%], ``max_force_rms_n`` [N],
        ``force_within_budget`` and ``met`` (bool).
    """
    instance_of("active", active, ActiveEvaluation, "an ActiveEvaluation (evaluate_controller)")
    instance_of("passive", passive, ActiveEvaluation, "an ActiveEvaluation (evaluate_controller)")
    max_force_rms = real_number("max_force_rms", max_force_rms, "N", ControllerError, minimum=0, strict=True)
    reduction_percent = real_number("reduction_percent", reduction_percent, "%", ControllerError)
    if output not in RIDE_OUTPUTS:
        raise ControllerError(f"output: expected one of {', '.join(RIDE_OUTPUTS)}, got {output!r}")
    if (active.layout, active.track, active.speed_kmh) != (passive.layout, passive.track, passive.speed_kmh):
        raise ControllerError("passive: expected an evaluation of the same layout, track and speed as active")
    for ev, name in ((active, "active"), (passive, "passive")):
        if output not in ev.sperling_rms:
            raise ControllerError(f"{name}: evaluated without {output!r} (see evaluate_controller's outputs)")
    change = 100.0 * (active.sperling_rms[output] / passive.sperling_rms[output] - 1.0)
    within = max(active.actuator_force_rms_n, default=0.0) <= max_force_rms
    return {"output": output, "weighting": "sperling-vertical",
            "required_change_percent": -float(reduction_percent), "change_percent": change,
            "max_force_rms_n": float(max_force_rms), "force_within_budget": bool(within),
            "met": bool(within and change <= -reduction_percent)}



# ------------------------------------------------------------ comparison
#: Metrics of :meth:`ActiveEvaluation.metrics` shown in a comparison table, in order.
COMPARED_METRICS = ("z_front_ddot_sperling_rms", "z_centre_ddot_sperling_rms", "z_rear_ddot_sperling_rms",
                    "theta_c_ddot_we_rms", "z_front_ddot_sperling_wz", "theta_c_ddot_rms")


def _is_changed_metric(key: str) -> bool:
    """Metrics whose change enters ``change_percent``: weighted and unweighted acceleration RMS."""
    return key.endswith("_sperling_rms") or key.endswith("_we_rms") or (key.endswith("_rms")
                                                                          and bool(key.count("_ddot")))


@dataclass(frozen=True)
class ActiveComparison:
    """An active closed loop against the passive vehicle: same plant, track and speed.

    Attributes
    ----------
    active, passive : ActiveEvaluation
        The two evaluations (:func:`evaluate_controller`).

    Raises
    ------
    ControllerError
        If the two are not of the same layout, track and speed, or
        ``passive`` is not the passive vehicle.
    """

    active: ActiveEvaluation
    passive: ActiveEvaluation

    def __post_init__(self):
        for name in ("active", "passive"):
            if not isinstance(getattr(self, name), ActiveEvaluation):
                raise ControllerError(f"{name}: expected an ActiveEvaluation, got "
                                      f"{type(getattr(self, name)).__name__}")
        a, p = self.active, self.passive
        if (a.layout, a.track, a.speed_kmh) != (p.layout, p.track, p.speed_kmh):
            raise ControllerError(
                f"passive: expected an evaluation of the same layout, track and speed as active "
                f"({a.layout}, {a.track}, {a.speed_kmh:g} km/h), got ({p.layout}, {p.track}, {p.speed_kmh:g} km/h)")
        if p.controller != "passive":
            raise ControllerError(f"passive: expected the passive vehicle's evaluation, got controller "
                                  f"{p.controller!r}")

    def change_pct(self, metric: str) -> float:
        """Change of one metric against passive, ``100 (active / passive - 1)``. [%]

        Parameters
        ----------
        metric : str
            A key of :meth:`ActiveEvaluation.metrics` with a number, e.g.
            ``"z_front_ddot_sperling_rms"``, ``"theta_c_ddot_rms"``.

        Returns
        -------
        float

        Raises
        ------
        ControllerError
            For a key that is not a number of both evaluations.
        """
        pm, am = self.passive.metrics(), self.active.metrics()
        if metric not in pm or metric not in am or not isinstance(pm[metric], float):
            known = [k for k, v in pm.items() if isinstance(v, float) and k in am]
            raise ControllerError(f"metric: {metric!r} is not a number of both evaluations; expected one of "
                                  f"{', '.join(known)}")
        return 100.0 * (am[metric] / pm[metric] - 1.0)

    @property
    def change_percent(self) -> dict:
        """Change against passive of every acceleration RMS (Sperling, We, unweighted). [%]"""
        pm, am = self.passive.metrics(), self.active.metrics()
        return {o: 100.0 * (am[o] / pm[o] - 1.0) for o in pm if _is_changed_metric(o)}

    @property
    def floor_change_pct(self) -> float:
        """Change of the front floor's Sperling-weighted RMS (the comfort goal's output). [%]"""
        return self.change_pct("z_front_ddot_sperling_rms")

    @property
    def pitch_change_pct(self) -> float:
        """Change of the unweighted body pitch acceleration RMS. [%]"""
        return self.change_pct("theta_c_ddot_rms")

    def goal(self, max_force_rms: float = 3000.0, reduction_percent: float = GOAL_REDUCTION_PERCENT,
             output: str = "z_front_ddot") -> dict:
        """The comfort goal of this comparison; see :func:`comfort_goal`.

        Parameters
        ----------
        max_force_rms : float
            Force budget per actuator. [N]
        reduction_percent : float
            Required reduction. [%]
        output : str
            One of :data:`RIDE_OUTPUTS`.

        Returns
        -------
        dict
            The keys of :func:`comfort_goal`.
        """
        return comfort_goal(self.active, self.passive, max_force_rms, reduction_percent, output)

    def to_dict(self) -> dict:
        """JSON-ready ``controller``, ``actuators``, ``track``, ``speed_kmh``, ``passive``,
        ``active`` (the metrics), ``change_percent`` [%] and ``actuator_force_rms_n`` [N]."""
        a = self.active
        return {"controller": a.controller, "actuators": a.layout, "track": a.track, "speed_kmh": a.speed_kmh,
                "passive": self.passive.metrics(), "active": a.metrics(), "change_percent": self.change_percent,
                "actuator_force_rms_n": list(a.actuator_force_rms_n)}

    def table_lines(self) -> list:
        """The comparison table: a header and one line per metric of :data:`COMPARED_METRICS` present."""
        pm, am = self.passive.metrics(), self.active.metrics()
        lines = [f"{'quantity':<34}{'passive':>12}{'active':>12}{'change %':>10}"]
        for key in COMPARED_METRICS:
            if key in pm and key in am:
                lines.append(f"{key:<34}{pm[key]:>12.4g}{am[key]:>12.4g}{self.change_pct(key):>10.1f}")
        return lines

    def __str__(self):
        a = self.active
        forces = ", ".join(f"{f:.0f}" for f in a.actuator_force_rms_n)
        return "\n".join([f"{a.controller} with {a.layout} actuators against passive, track {a.track}, "
                          f"{a.speed_kmh:g} km/h", *self.table_lines(), f"actuator force RMS [N]: {forces}"])


def compare_with_passive(design: ControllerDesign, track: str, speed_kmh: float,
                         outputs=None) -> ActiveComparison:
    """Evaluate a closed loop and the passive vehicle on its plant, and compare them.

    Parameters
    ----------
    design : ControllerDesign
        The active design.
    track : str
        Track spectrum name.
    speed_kmh : float
        Running speed. [km/h]
    outputs : sequence of str, optional
        As :func:`evaluate_controller` (both evaluations).

    Returns
    -------
    ActiveComparison
    """
    instance_of("design", design, ControllerDesign, "a ControllerDesign (lqr_design, skyhook_design, ...)")
    from .problem import passive_design

    passive = evaluate_controller(passive_design(design.plant), track, speed_kmh, outputs=outputs)
    return ActiveComparison(evaluate_controller(design, track, speed_kmh, outputs=outputs), passive)

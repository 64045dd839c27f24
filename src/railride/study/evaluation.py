"""Evaluate a study: every design on the study's case, compared with the reference.

:func:`evaluate_study` computes every number the study report shows (the
report only presents them): modes per design; the RMS of every (floor
point, weighting) pair and of the body pitch on every track at every speed,
with the comfort index that applies under its honest name
(:func:`railride.comfort.naming.comfort_indices`); each design's change
against the reference design (the study's first), flagged insignificant
below the study's threshold; the ride over speed; the optimization and the
active layouts when the study asks for them; the paper's equation audit and
reproduction of Tables 4 and 5 (:class:`PaperReproduction`) when the study
includes it (the paper's own vehicle, or ``reproduce_paper = true``).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from .._errors import ControllerError, ResultKeyError
from .._validate import instance_of
from .spec import Study

__all__ = ["ComfortValue", "DesignComparison", "ActiveResult", "FlexibilityResult", "OptimizationEffect",
           "PaperReproduction", "StudyResult", "evaluate_study", "paper_reproduction",
           "progress_steps", "SPEED_POINTS", "STUDY_PARTS"]

#: Number of speeds of the ride-over-speed curves.
SPEED_POINTS = 14


@dataclass(frozen=True)
class ComfortValue:
    """The RMS of one response of one design on one track at one speed.

    Attributes
    ----------
    design, track, output : str
    speed_kmh : float
        [km/h]
    weighting : str or None
    rms : float
        RMS of the (weighted) response. [unit]
    unit : str
        Unit of the unweighted response (e.g. ``"m/s^2"``).
    indices : dict
        The comfort indices that apply (``sperling_wz``,
        ``paper_pitch_index``, ``iso2631_comfort``), see
        :func:`railride.comfort.naming.comfort_indices`.
    """

    design: str
    track: str
    speed_kmh: float
    output: str
    weighting: str | None
    rms: float
    unit: str
    indices: dict = field(default_factory=dict)

    @property
    def key(self) -> tuple:
        """(track, speed, output, weighting): what is compared across designs."""
        return (self.track, self.speed_kmh, self.output, self.weighting)

    def to_dict(self) -> dict:
        """JSON-ready dict."""
        return {"design": self.design, "track": self.track, "speed_kmh": self.speed_kmh, "output": self.output,
                "weighting": self.weighting, "rms": self.rms, "unit": self.unit, **self.indices}

    def __str__(self):
        idx = "".join(f", {k} {v:.3f}" if isinstance(v, float) else f", {v}" for k, v in self.indices.items())
        return (f"{self.design}: {self.output} ({self.weighting or 'unweighted'}) on {self.track} at "
                f"{self.speed_kmh:g} km/h: RMS {self.rms:.4g} {self.unit}{idx}")


@dataclass(frozen=True)
class DesignComparison:
    """One design's RMS against the reference design's, for one response.

    Attributes
    ----------
    design, reference : str
    key : tuple
        (track, speed [km/h], output, weighting).
    rms, reference_rms : float
        [unit]
    change_pct : float
        ``100 (rms / reference_rms - 1)``. [%]
    significant : bool
        ``|change_pct| >= significance_pct`` of the study.
    """

    design: str
    reference: str
    key: tuple
    rms: float
    reference_rms: float
    change_pct: float
    significant: bool

    def to_dict(self) -> dict:
        """JSON-ready dict."""
        track, speed, output, weighting = self.key
        return {"design": self.design, "reference": self.reference, "track": track, "speed_kmh": speed,
                "output": output, "weighting": weighting, "rms": self.rms, "reference_rms": self.reference_rms,
                "change_pct": self.change_pct, "significant": self.significant}

    def __str__(self):
        word = "" if self.significant else " (insignificant)"
        return f"{self.design} vs {self.reference}, {self.key[2]} ({self.key[3] or 'unweighted'}): " \
               f"{self.change_pct:+.1f} %{word}"


@dataclass(frozen=True)
class ActiveResult:
    """One active design against the passive reference design.

    Attributes
    ----------
    layout, controller : str
    evaluation : ActiveEvaluation or None
        None if the controller could not be designed (see ``note``).
    passive : ActiveEvaluation
        The passive vehicle under the same track and speed.
    floor_change_pct : float or None
        Change of the Sperling-weighted front-floor RMS against passive. [%]
    pitch_change_pct : float or None
        Change of the body pitch acceleration RMS against passive. [%]
    note : str
        Why a design is missing, or empty.
    """

    layout: str
    controller: str
    evaluation: object
    passive: object
    floor_change_pct: float | None
    pitch_change_pct: float | None
    note: str = ""

    def to_dict(self) -> dict:
        """JSON-ready dict."""
        ev = self.evaluation
        return {"layout": self.layout, "controller": self.controller, "floor_change_pct": self.floor_change_pct,
                "pitch_change_pct": self.pitch_change_pct, "note": self.note,
                "max_force_rms_n": None if ev is None else float(max(ev.actuator_force_rms_n)),
                "evaluation": None if ev is None else ev.to_dict(), "passive": self.passive.to_dict()}

    def __str__(self):
        if self.evaluation is None:
            return f"{self.controller} on {self.layout}: not designed ({self.note})"
        return (f"{self.controller} on {self.layout}: front floor (Sperling-weighted RMS) "
                f"{self.floor_change_pct:+.1f} %, body pitch {self.pitch_change_pct:+.1f} % against passive, "
                f"max actuator force RMS {max(self.evaluation.actuator_force_rms_n):.4g} N")


@dataclass(frozen=True)
class FlexibilityResult:
    """Floor comfort of one design with its flexible car body against the rigid body.

    Attributes
    ----------
    design : str
    weighting : str or None
        Weighting of the floor accelerations.
    track : str
    speed_kmh : float
        Speed of the profile. [km/h]
    xi_m : numpy.ndarray
        Floor positions from the body centre, positive towards bogie 1. [m]
    rms_flexible, rms_rigid : numpy.ndarray
        Weighted floor acceleration RMS along the car. [m/s^2]
    speed_sweep_flexible, speed_sweep_rigid : SpeedSweep
        The centre floor over speed.
    bending_frequencies_hz : tuple of float
        [Hz]
    """

    design: str
    weighting: str | None
    track: str
    speed_kmh: float
    xi_m: np.ndarray
    rms_flexible: np.ndarray
    rms_rigid: np.ndarray
    speed_sweep_flexible: object
    speed_sweep_rigid: object
    bending_frequencies_hz: tuple

    @property
    def centre_change_pct(self) -> float:
        """Change of the centre-floor RMS with the flexible body. [%]"""
        i = int(np.argmin(np.abs(self.xi_m)))
        return 100.0 * (self.rms_flexible[i] / self.rms_rigid[i] - 1.0)

    def to_dict(self) -> dict:
        """JSON-ready dict."""
        return {"design": self.design, "weighting": self.weighting, "track": self.track,
                "speed_kmh": self.speed_kmh, "xi_m": self.xi_m.tolist(), "rms_flexible": self.rms_flexible.tolist(),
                "rms_rigid": self.rms_rigid.tolist(), "centre_change_pct": self.centre_change_pct,
                "bending_frequencies_hz": list(self.bending_frequencies_hz),
                "speed_sweep_flexible": self.speed_sweep_flexible.to_dict(),
                "speed_sweep_rigid": self.speed_sweep_rigid.to_dict()}

    def __str__(self):
        modes = ", ".join(f"{f:g}" for f in self.bending_frequencies_hz)
        w = self.weighting or "unweighted"
        i = int(np.argmin(np.abs(self.xi_m)))
        return (f"{self.design}, bending modes {modes} Hz, {self.track} at {self.speed_kmh:g} km/h, {w}: "
                f"centre floor RMS {self.rms_flexible[i]:.4g} m/s^2 flexible vs {self.rms_rigid[i]:.4g} rigid "
                f"({self.centre_change_pct:+.1f} %)")


#: The designs an :class:`OptimizationEffect` compares, in order.
EFFECT_DESIGNS = ("optimum", "as_given", "no_longitudinal")


@dataclass(frozen=True)
class OptimizationEffect:
    """What the optimized damper weights do to the centre floor and to the body pitch.

    The optimization minimizes one objective; this records, for the same
    reference design, track and speeds, the comfort of the car-body centre floor
    (``z_centre_ddot``: the floor above the body centre, which a bending
    mode moves and the rigid-body pitch does not) and the body pitch
    acceleration at the optimum, the vehicle as given (all weights 1) and
    without longitudinal elements (all weights 0), and the centre floor over
    the optimization's grid of stage weights. Computed with the batch
    engine (:class:`railride.analysis.batched.evaluator.ResponseEvaluator`, the map by
    :func:`railride.design.sweeps.sweep`).

    Attributes
    ----------
    track : str
    speed_kmh : float
        [km/h]
    centre_output : str
        ``"z_centre_ddot"``.
    centre_weighting : str or None
        Weighting of the centre-floor acceleration: the case's Sperling
        weighting where it has one, else its first weighting.
    centre_unit : str
        Unit of the unweighted centre-floor acceleration. [m/s^2]
    designs : dict
        ``"optimum"``, ``"as_given"``, ``"no_longitudinal"`` ->
        ``{"weights", "centre_rms" [m/s^2], "centre_indices",
        "pitch_rms" [rad/s^2], "pitch_indices"}``; the indices are
        :func:`railride.comfort.naming.comfort_indices` (Sperling W_z for a
        Sperling-weighted centre floor, the paper pitch index for the
        unweighted pitch).
    primary, secondary : numpy.ndarray or None
        The grid's stage weights (None for coefficient variables: no map). [-]
    centre_map : numpy.ndarray or None
        Centre-floor RMS over the grid, indexed ``[primary, secondary]``. [m/s^2]
    significance_pct : float
        Changes below this are not findings. [%]
    speeds_kmh : tuple of float
        The optimization's speeds; ``designs`` holds the worst RMS over
        them (as the objective), ``centre_map`` is at the first,
        ``speed_kmh``. [km/h]
    """

    track: str
    speed_kmh: float
    centre_output: str
    centre_weighting: str | None
    centre_unit: str
    designs: dict
    primary: np.ndarray | None
    secondary: np.ndarray | None
    centre_map: np.ndarray | None
    significance_pct: float
    speeds_kmh: tuple = ()

    def _change(self, quantity, design, reference):
        a, b = self.designs[design][quantity], self.designs[reference][quantity]
        return 100.0 * (a / b - 1.0) if b > 0 else float("nan")

    @property
    def centre_change_pct(self) -> float:
        """Centre-floor RMS of the optimum against the vehicle as given. [%]"""
        return self._change("centre_rms", "optimum", "as_given")

    @property
    def pitch_change_pct(self) -> float:
        """Body pitch acceleration RMS of the optimum against the vehicle as given. [%]"""
        return self._change("pitch_rms", "optimum", "as_given")

    @property
    def longitudinal_centre_change_pct(self) -> float:
        """Centre-floor RMS of the vehicle as given against no longitudinal elements. [%]"""
        return self._change("centre_rms", "as_given", "no_longitudinal")

    @property
    def optimum_worsens_centre(self) -> bool:
        """The optimum raises the centre-floor RMS by at least the significance threshold."""
        return bool(self.centre_change_pct >= self.significance_pct)

    @property
    def longitudinal_worsens_centre(self) -> bool:
        """The longitudinal elements as given raise the centre-floor RMS by at least the threshold."""
        return bool(self.longitudinal_centre_change_pct >= self.significance_pct)

    def to_dict(self) -> dict:
        """JSON-ready dict."""
        return {"track": self.track, "speed_kmh": self.speed_kmh, "speeds_kmh": list(self.speeds_kmh),
                "centre_output": self.centre_output,
                "centre_weighting": self.centre_weighting, "centre_unit": self.centre_unit,
                "designs": {k: {**v, "weights": dict(v["weights"])} for k, v in self.designs.items()},
                "centre_change_pct": self.centre_change_pct, "pitch_change_pct": self.pitch_change_pct,
                "longitudinal_centre_change_pct": self.longitudinal_centre_change_pct,
                "optimum_worsens_centre": self.optimum_worsens_centre,
                "longitudinal_worsens_centre": self.longitudinal_worsens_centre,
                "significance_pct": self.significance_pct,
                "primary": None if self.primary is None else self.primary.tolist(),
                "secondary": None if self.secondary is None else self.secondary.tolist(),
                "centre_map": None if self.centre_map is None else self.centre_map.tolist()}

    def __str__(self):
        d = self.designs
        return (f"centre floor ({self.centre_weighting or 'unweighted'}) on {self.track} at {self.speed_kmh:g} km/h: "
                f"RMS {d['optimum']['centre_rms']:.4g} {self.centre_unit} at the optimum, "
                f"{d['as_given']['centre_rms']:.4g} as given ({self.centre_change_pct:+.1f} %), "
                f"{d['no_longitudinal']['centre_rms']:.4g} without longitudinal elements; body pitch "
                f"{self.pitch_change_pct:+.1f} %")


def _centre_weighting(case) -> str | None:
    ws = [w for w in case.weightings if w.startswith("sperling")] or list(case.weightings[:1]) or ["sperling-vertical"]
    return None if ws[0] == "none" else ws[0]


def _optimization_effect(study, opt, executor=None) -> OptimizationEffect:
    """The centre floor and the body pitch at the optimum, the baselines and over the grid."""
    from ..analysis.batched.affine import AffineHalfVehicle, coefficient_weights, stage_coefficients
    from ..analysis.batched.evaluator import ResponseEvaluator
    from ..analysis.cases import TrackCase
    from ..comfort.naming import comfort_indices
    from ..design.sweeps import sweep
    from ..vehicle.model import HalfVehicle

    spec = study.optimization
    w = _centre_weighting(study.case)
    centre, pitch = "z_centre_ddot", "theta_c_ddot"
    from ..design.damper_problem import parse_variables

    weight_set, constants = parse_variables(opt.variables)
    reference = study.design_parameters()[study.designs[0].name]      # the optimization's starting design
    model = AffineHalfVehicle(reference, study.formulation, constants=tuple(constants))
    cases = [TrackCase(spec.track, float(v)) for v in spec.speeds_kmh]    # each spectrum resolved once
    evs = [ResponseEvaluator([(centre, w), (pitch, None)], c, model) for c in cases]
    base = opt.baseline
    weights = {"optimum": dict(opt.optimum), "as_given": dict(base["as_given"]["weights"]),
               "no_longitudinal": dict(base["no_longitudinal"]["weights"])}
    rows = [weights[k] for k in EFFECT_DESIGNS]
    if weight_set != "coefficients":           # stage weights (1 where only network constants vary)
        theta = stage_coefficients(model.base[:4], [r.get("primary", 1.0) for r in rows],
                                   [r.get("secondary", 1.0) for r in rows])
    else:
        from ..analysis.batched.affine import COEFFICIENTS

        theta = coefficient_weights(model.base[:4], [[r[c] for c in COEFFICIENTS] for r in rows])
    if constants:
        theta = np.hstack([theta, [[r[c] for c in constants] for r in rows]])
    rms = np.max([ev.rms(theta) for ev in evs], axis=0)          # the worst over the speeds, as the objective
    vehicle = HalfVehicle(reference, study.formulation)
    cu, pu = vehicle.output_unit(centre), vehicle.output_unit(pitch)
    designs = {k: {"weights": weights[k], "centre_rms": float(rms[0, i]),
                   "centre_indices": comfort_indices(float(rms[0, i]), centre, w, cu),
                   "pitch_rms": float(rms[1, i]), "pitch_indices": comfort_indices(float(rms[1, i]), pitch, None, pu)}
               for i, k in enumerate(EFFECT_DESIGNS)}
    P = S = M = None
    g = opt.grid
    if g is not None and opt.variables == "stage":
        sw = sweep(g.axes[0], g.axes[1], case=cases[0], output=centre, weighting=w,
                   params=reference, formulation=study.formulation, executor=executor)
        P, S, M = sw.primary, sw.secondary, sw.rms
    return OptimizationEffect(spec.track, float(spec.speeds_kmh[0]), centre, w, cu, designs, P, S, M,
                              float(study.significance_pct), tuple(float(v) for v in spec.speeds_kmh))


def _flexibility(study, params, models, speeds) -> dict:
    from ..analysis.random_response import speed_sweep, track_response_rms
    from ..vehicle.model import HalfVehicle

    out = {}
    track, speed = study.case.tracks[0], study.case.speeds_kmh[0]
    spectrum = study.case.spectra[track]                   # resolved once, in the study's case
    w = next((x for x in study.case.weightings if x.startswith("sperling")), "sperling-vertical")
    for name, p in params.items():
        body = p.car_body
        if body is None:
            continue
        rigid = HalfVehicle(p.replace(car_body=None), study.formulation)
        lo, hi = body.extent(p.m_c, p.I_c, p.l_c)
        xi = np.round(np.linspace(lo, hi, 21), 6)
        xi[0], xi[-1] = np.ceil(lo * 1e6) / 1e6, np.floor(hi * 1e6) / 1e6     # on the body after rounding
        pts = [f"floor@{x:.6f}" for x in xi]
        flex = np.array([track_response_rms(models[name], o, spectrum, speed, weighting=w) for o in pts])
        rig = np.array([track_response_rms(rigid, o, spectrum, speed, weighting=w) for o in pts])
        sf = speed_sweep(models[name], "z_centre_ddot", spectrum, speeds, weighting=w, label=f"{name}, flexible")
        sr = speed_sweep(rigid, "z_centre_ddot", spectrum, speeds, weighting=w, label=f"{name}, rigid")
        out[name] = FlexibilityResult(name, w, track, float(speed), xi, flex, rig, sf, sr,
                                      tuple(body.bending_frequencies))
    return out


@dataclass(frozen=True)
class StudyResult:
    """Every number of a study, computed in one run.

    Attributes
    ----------
    study : Study
    modes : dict
        Design name -> ModalAnalysis.
    comfort : list of ComfortValue
    comparisons : list of DesignComparison
    speed_sweeps : dict
        ``(design, output, weighting)`` -> SpeedSweep on the first track, for
        every floor point (and the car centre) with the first floor
        weighting, and the unweighted body pitch.
    psds : dict
        ``(output, weighting, speed_kmh)`` -> {design: OutputPSD} on the
        first track at every speed of the case, for every floor point (and
        the car centre) with the first floor weighting, and the We-weighted
        body pitch.
    transmissibility : dict
        ``output`` -> {design: Transmissibility} from the coherent track
        input at the first speed, for every floor point (and the car centre)
        and the body pitch.
    peaks : dict
        ``output`` -> {design: list of Peak}: the resonances, interior peaks of
        the response to the leading wheel ``z_w1`` alone (the coherent track
        response adds the lobes of the wheelbase filtering, which are not
        resonances).
    flexibility : dict
        For a vehicle with car-body bending modes: design ->
        :class:`FlexibilityResult` (the floor along the car and the centre
        floor over speed, rigid against flexible). Empty for a rigid body.
    optimization : OptimizationResult or None
    active : list of ActiveResult
    optimization_effect : OptimizationEffect or None
        With an optimization: what its weights do to the centre floor and
        the body pitch, beside the objective.
    bands : dict
        ``(design, track, speed [km/h], output, weighting)`` ->
        :class:`railride.analysis.bands.BandShares`: where the mean square
        comes from, for the centre floor (first weighting, first track,
        every speed, every design) and for the findings
        (:func:`railride.study.summary.finding_keys`); empty without the
        part ``"bands"``.
    summary : StudySummary or None
        The verdict (:func:`railride.study.summary.summarize`), computed
        from the other fields.
    paper : PaperReproduction or None
        The paper's equation audit and Tables 4 and 5 reproduction for the
        study's vehicle, when the study includes it
        (:attr:`Study.includes_reproduction`) and the part ``"paper"`` was
        asked for; None otherwise.
    """

    study: Study
    modes: dict
    comfort: list
    comparisons: list
    speed_sweeps: dict
    psds: dict = field(default_factory=dict)
    transmissibility: dict = field(default_factory=dict)
    peaks: dict = field(default_factory=dict)
    flexibility: dict = field(default_factory=dict)
    optimization: object = None
    active: list = field(default_factory=list)
    optimization_effect: object = None
    paper: object = None
    bands: dict = field(default_factory=dict)
    summary: object = None

    def value(self, design: str, output: str, weighting: str | None, track: str | None = None,
              speed_kmh: float | None = None) -> ComfortValue:
        """The :class:`ComfortValue` of one design and response (first track/speed by default).

        Parameters
        ----------
        design, output : str
        weighting : str or None
        track : str, optional
        speed_kmh : float, optional
            [km/h]

        Returns
        -------
        ComfortValue
        """
        track = self.study.case.tracks[0] if track is None else track
        speed = self.study.case.speeds_kmh[0] if speed_kmh is None else speed_kmh
        for v in self.comfort:
            if (v.design, v.track, v.speed_kmh, v.output, v.weighting) == (design, track, speed, output, weighting):
                return v
        known = [d.name for d in self.study.designs]
        if design not in known:
            raise ResultKeyError(f"design {design!r}: not in this result; expected one of {', '.join(known)}")
        raise ResultKeyError(f"design {design!r}: no value of output {output!r} weighted {weighting!r} on track "
                             f"{track!r} at {speed!r} km/h in this result (see .comfort for those it holds)")

    def to_dict(self) -> dict:
        """JSON-ready dict (the study's provenance included)."""
        opt = self.optimization
        return {"study": self.study.to_dict(),
                "modes": {k: [m.to_dict() if hasattr(m, "to_dict") else str(m) for m in v.modes]
                          for k, v in self.modes.items()},
                "comfort": [v.to_dict() for v in self.comfort],
                "comparisons": [c.to_dict() for c in self.comparisons],
                "flexibility": {k: v.to_dict() for k, v in self.flexibility.items()},
                "optimization": None if opt is None else opt.to_dict(),
                "optimization_effect": None if self.optimization_effect is None else self.optimization_effect.to_dict(),
                "active": [a.to_dict() for a in self.active],
                "paper": None if self.paper is None else self.paper.to_dict(),
                "bands": [{"design": k[0], **b.to_dict()} for k, b in self.bands.items()],
                "summary": None if self.summary is None else self.summary.to_dict(),
                "speed_sweeps": [{"design": d, "output": o, "weighting": w, **v.to_dict()}
                                 for (d, o, w), v in self.speed_sweeps.items()],
                "psds": [{"output": o, "weighting": w, "design": d, **p.to_dict()}
                         for (o, w, _), by in self.psds.items() for d, p in by.items()],
                "transmissibility": [{"output": o, "design": d, **t.to_dict()}
                                     for o, by in self.transmissibility.items() for d, t in by.items()],
                "peaks": [{"output": o, "design": d, "peaks": [p.to_dict() for p in ps]}
                          for o, by in self.peaks.items() for d, ps in by.items()]}

    def plot(self, output: str | None = None, weighting: str | None = None, ax=None):
        """An index (or the RMS) over speed, one curve per design (:func:`~railride.plotting.study_plots.plot_design_speed`).

        Parameters
        ----------
        output, weighting : str, optional
            The speed sweep drawn (a key of :attr:`speed_sweeps` without the
            design); default the first one. ``weighting`` None picks the
            first sweep of ``output``.
        ax : matplotlib.axes.Axes, optional
            Axes to draw on; default a new figure.

        Returns
        -------
        list of matplotlib.lines.Line2D
            One line per design.
        """
        from .._errors import ParameterError
        from ..comfort.naming import comfort_indices
        from ..plotting.study_plots import design_styles, plot_design_speed

        groups = {}
        for (name, o, w), sw in self.speed_sweeps.items():
            groups.setdefault((o, w), {})[name] = sw
        keys = [k for k in groups if (output is None or k[0] == output) and (weighting is None or k[1] == weighting)]
        if not keys:
            have = ", ".join(f"{o} ({w or 'unweighted'})" for o, w in groups) or "none"
            raise ParameterError(f"output {output!r}, weighting {weighting!r}: no speed sweep in this result; "
                                 f"expected one of {have}")
        (o, w), by = keys[0], groups[keys[0]]
        sw = next(iter(by.values()))
        ix = list(comfort_indices(float(sw.rms[0]), o, w, sw.unit.split(" ")[0]))
        key = ix[0] if ix and ix[0] in ("sperling_wz", "paper_pitch_index") else None
        return plot_design_speed(by, design_styles([d.name for d in self.study.designs if d.name in by]), key, ax=ax)

    def __str__(self):
        lines = [f"Study: {self.study.title} (vehicle: {self.study.vehicle_source})"]
        lines += [f"  {v}" for v in self.comfort]
        lines += [f"  {c}" for c in self.comparisons]
        return "\n".join(lines)


@dataclass(frozen=True)
class PaperReproduction:
    """The paper's equation audit and reproduction of Tables 4 and 5 for a study's vehicle.

    Attributes
    ----------
    audit : Audit
        The printed Eqs. (2)-(10) against the energy formulation
        (:func:`railride.paper.equation_audit.audit`).
    reproduction : Reproduction
        Tables 4 and 5 and the figure values with the energy formulation
        ('lagrange'), simulated from rest
        (:func:`railride.paper.reproduction.reproduce`).
    printed : Reproduction
        The same with the printed equations (formulation 'paper'), steady
        state only (no simulation from rest).
    """

    audit: object
    reproduction: object
    printed: object

    def to_dict(self) -> dict:
        """JSON-ready dict: ``audit``, ``reproduction`` and ``printed``."""
        return {"audit": self.audit.to_dict(), "reproduction": self.reproduction.to_dict(),
                "printed": self.printed.to_dict()}

    def __str__(self):
        return "\n".join([f"Paper reproduction: {self.audit}", f"  {self.reproduction}", f"  {self.printed}"])


def paper_reproduction(params) -> PaperReproduction:
    """The paper's equation audit and Tables 4 and 5 reproduction for one vehicle.

    Parameters
    ----------
    params : VehicleParameters
        The vehicle (the paper's is Table 2).

    Returns
    -------
    PaperReproduction
    """
    from ..vehicle.parameters import VehicleParameters

    instance_of("params", params, VehicleParameters)
    return PaperReproduction(*[fn(params, **options) for fn, options in _PAPER_PARTS])


def _import_task_modules(optimization: bool, paper: bool) -> None:
    """Import what the pool tasks of :func:`evaluate_study` import (a worker, while this process sets up).

    ``optimization``, ``paper``: whether the study's optimization and the paper's audit are among them.
    """
    import scipy.linalg  # noqa: F401

    from ..analysis import bands, frequency_response, random_response  # noqa: F401

    if optimization:
        import scipy.optimize  # noqa: F401

        from ..design import optimization  # noqa: F401
    if paper:
        from ..paper import equation_audit  # noqa: F401


def _audit(params):
    from ..paper.equation_audit import audit

    return audit(params)


def _reproduce(params, **options):
    from ..paper.reproduction import reproduce

    return reproduce(params, **options)


#: The three parts of :func:`paper_reproduction` (the fields of :class:`PaperReproduction`), as
#: (function, options): one task each on an executor.
_PAPER_PARTS = ((_audit, {}), (_reproduce, {}), (_reproduce, {"formulation": "paper", "time_domain": False}))


def _optimization_part(study: Study, params):
    """The study's optimization and its effect: ``(OptimizationResult, OptimizationEffect)`` (one task)."""
    from ..analysis.cases import TrackCase
    from ..design.optimization import optimize_dampers

    o = study.optimization
    cases = [TrackCase(o.track, float(v)) for v in o.speeds_kmh]
    opt = optimize_dampers(params=params, formulation=study.formulation, case=cases,
                           objective=o.objective, variables=o.variables, bounds=[list(b) for b in o.bounds],
                           constraints=o.constraints or None, grid_points=21,
                           significance_pct=max(float(study.significance_pct), 1e-9))
    return opt, _optimization_effect(study, opt)


def _spectra(m, name, psd_signals, speeds_kmh, outputs, spectrum, speed, f) -> tuple:
    """One design's spectra (one task): ``(psds, track transmissibilities, leading-wheel ones)``.

    ``psds`` (on the resolved track ``spectrum``) by ``(output, weighting,
    speed)``, the transmissibilities by output (the coherent track at
    ``speed``; the leading wheel ``z_w1`` alone), on the frequencies ``f``
    [Hz].
    """
    from ..analysis.frequency_response import transmissibility
    from ..analysis.random_response import output_psd

    psds = {(*sig, float(v)): output_psd(m, sig[0], spectrum, v, frequency_hz=f, weighting=sig[1], label=name)
            for v in speeds_kmh for sig in psd_signals}
    trans = {o: transmissibility(m, o, "track", frequency_hz=f, speed_kmh=speed, label=name) for o in outputs}
    # The vehicle's resonances: peaks of the response to the leading wheel alone. The coherent
    # track response adds the lobes of the wheelbase and bogie-spacing filtering (at 200 km/h
    # well above 10 Hz, and taller than the body modes), which are not resonances.
    wheel = {o: transmissibility(m, o, "z_w1", frequency_hz=f, label=name) for o in outputs}
    return psds, trans, wheel


def _comparisons(study: Study, comfort: list) -> list:
    ref = study.designs[0].name
    by = {(v.design, v.key): v for v in comfort}
    out = []
    for d in study.designs[1:]:
        for v in comfort:
            if v.design != ref:
                continue
            w = by[(d.name, v.key)]
            change = 100.0 * (w.rms / v.rms - 1.0) if v.rms > 0 else 0.0
            out.append(DesignComparison(d.name, ref, v.key, w.rms, v.rms, change,
                                        abs(change) >= study.significance_pct))
    return out


class _Deferred:
    """``fn(*args, **kwargs)``, computed when its result is first asked for (the serial path)."""

    def __init__(self, fn, *args, **kwargs):
        self._call, self._done = (fn, args, kwargs), False

    def result(self):
        if not self._done:
            fn, args, kwargs = self._call
            self._value, self._done, self._call = fn(*args, **kwargs), True, None
        return self._value


def _submit(executor, fn, *args, **kwargs):
    """A future of ``fn(*args, **kwargs)``: on ``executor``, or deferred to ``.result()`` (serial).

    The same function on the same arguments either way, so the numbers are
    the same; the serial path computes in the order the results are asked for.
    """
    if executor is None:
        return _Deferred(fn, *args, **kwargs)
    return executor.submit(fn, *args, **kwargs)


def _submit_here(executor, fn, *args, **kwargs):
    """As :func:`_submit`, kept in this process where the executor allows it (:class:`~railride._executors.CallerRuns`).

    For the tasks that need python-control (the controller designs, the
    paper's reproduction): this process imports it for them, and the
    workers, forked before, need not.
    """
    if hasattr(executor, "submit_here"):
        return executor.submit_here(fn, *args, **kwargs)
    return _submit(executor, fn, *args, **kwargs)


def _active_design(plant, controller, cost, track, speed, budget, outputs):
    """One active design evaluated: ``(ActiveEvaluation or None, note)``; controller None: the passive one."""
    from ..active.evaluation import evaluate_controller
    from ..active.problem import passive_design
    from ..active.tuning import design_controller

    if controller is None:
        return evaluate_controller(passive_design(plant), track, speed, outputs=outputs), ""
    options = {} if cost is None else {"cost": cost}
    try:
        design = design_controller(plant, controller, track, speed, budget, **options)
        return evaluate_controller(design, track, speed, outputs=outputs), ""
    except ControllerError as exc:
        return None, f"not designed: {exc}"


def _active_submit(study: Study, params, executor=None) -> list:
    """Every active design of the study as a future (see :func:`_submit`), layout by layout."""
    from ..active.plants import actuated_plant
    from ..vehicle.model import HalfVehicle

    spec = study.active
    track, speed = study.case.tracks[0], study.case.speeds_kmh[0]
    model = HalfVehicle(params, study.formulation)      # rigid or with its car body's bending modes
    shown = ("z_front_ddot", "theta_c_ddot")              # what the report shows
    out = []
    for layout in spec.layouts:
        runs = _active_runs(spec, layout)
        try:
            plant = actuated_plant(model, layout)
        except ControllerError as exc:
            out.append((layout, str(exc), None, runs))
            continue
        tasks = [(label, c, _submit_here(executor, _active_design, plant, c, cost, track, speed,
                                         spec.force_budget_n, shown)) for label, c, cost in runs]
        out.append((layout, "", _submit_here(executor, _active_design, plant, None, None, track, speed, None, shown),
                    tasks))
    return out


def _active(study: Study, params, progress, executor=None, submitted=None) -> list:
    from ..active.evaluation import ActiveComparison

    spec = study.active
    out = []
    for layout, failure, base, runs in _active_submit(study, params, executor) if submitted is None else submitted:
        if failure:
            out += [ActiveResult(layout, c, None, None, None, None, failure) for c in spec.controllers]
            for _label, c, _cost in runs:
                if progress:
                    progress("active", f"{layout} {c}")
            continue
        base = base.result()[0]
        for label, c, task in runs:
            ev, note = task.result()
            if ev is None:
                out.append(ActiveResult(layout, label, None, base, None, None, note))
            else:
                comparison = ActiveComparison(ev, base)
                out.append(ActiveResult(layout, label, ev, base, comparison.floor_change_pct,
                                        comparison.pitch_change_pct))
            if progress:
                progress("active", f"{layout} {c}")
    return out


def _active_runs(spec, layout) -> list:
    """``(label, controller, cost)`` of each controller design of one actuator layout."""
    runs = [(c, c, None) for c in spec.controllers]
    if "lqr" in spec.controllers and layout == "secondary-vertical":
        # the LQR's default cost (body accelerations) beside the Sperling-weighted one
        runs.insert(spec.controllers.index("lqr") + 1, ("lqr (Sperling-weighted cost)", "lqr",
                                                        "sperling-weighted"))
    return runs


def progress_steps(study: Study, parts=None) -> int:
    """How many times :func:`evaluate_study` calls its ``progress`` for a study.

    Parameters
    ----------
    study : Study
    parts : collection of str, optional
        As for :func:`evaluate_study`.

    Returns
    -------
    int
        One per design (comfort), one for the ride over speed, one for the
        optimization, one per active controller design (failed designs
        included) and one for the paper's reproduction, for the parts that
        apply to the study.
    """
    instance_of("study", study, Study, "a Study (load_study)")
    parts = _parts(parts)
    n = len(study.designs) + 1
    if study.optimization is not None and "optimization" in parts:
        n += 1
    if study.active is not None and "active" in parts:
        n += sum(len(_active_runs(study.active, layout)) for layout in study.active.layouts)
    if study.includes_reproduction and "paper" in parts:
        n += 1
    return n


def _parts(parts) -> set:
    from .._errors import ParameterError

    if parts is not None and (isinstance(parts, (str, bytes)) or not hasattr(parts, "__iter__")):
        raise ParameterError(f"parts: expected a collection of part names among {', '.join(STUDY_PARTS)}, "
                             f"got {parts!r:.60}")
    try:
        parts = set(STUDY_PARTS if parts is None else parts)
    except TypeError:
        raise ParameterError(f"parts: expected a collection of part names among {', '.join(STUDY_PARTS)}, "
                             f"got {parts!r:.60}") from None
    unknown = parts - set(STUDY_PARTS)
    if unknown:
        raise ParameterError(f"parts: unknown part {sorted(unknown, key=str)[0]!r}; expected among "
                             f"{', '.join(STUDY_PARTS)}")
    return parts


#: The parts of a study :func:`evaluate_study` can compute.
STUDY_PARTS = ("comfort", "psd", "resonances", "speed", "flexibility", "optimization", "active", "paper",
               "bands")


def evaluate_study(study: Study, executor=None, progress=None, parts=None) -> StudyResult:
    """Compute every number of a study (or of the parts asked for).

    Parameters
    ----------
    study : Study
        The study (see :func:`railride.load_study`).
    executor : concurrent.futures.Executor, optional
        Runs the active designs, the ride-over-speed curves and the
        optimization's grid check (default: serially in this process; the
        numbers are the same).
    progress : callable, optional
        ``progress(stage, detail)`` after each step.
    parts : collection of str, optional
        Subset of :data:`STUDY_PARTS` to compute (default all; modes and the
        comfort values are always computed). Work for parts a report does
        not show is not done. The part ``"paper"`` (the paper's equation
        audit and reproduction, :class:`PaperReproduction`) is computed only
        for a study that includes it (:attr:`Study.includes_reproduction`).

    Returns
    -------
    StudyResult
    """
    instance_of("study", study, Study, "a Study (load_study)")
    from ..analysis.random_response import ride_metric, speed_sweep
    from ..comfort.naming import comfort_indices
    from ..vehicle.model import HalfVehicle

    parts = _parts(parts)
    with_paper = study.includes_reproduction and "paper" in parts
    with_optimization = study.optimization is not None and "optimization" in parts
    if hasattr(executor, "submit_idle"):            # the workers import while this process sets up
        executor.submit_idle(_import_task_modules, optimization=with_optimization, paper=with_paper)
    params = study.design_parameters()
    models = {name: HalfVehicle(p, study.formulation) for name, p in params.items()}
    modes = {name: m.modes() for name, m in models.items()}
    lo, hi = study.case.speed_range_kmh
    speeds = np.linspace(lo, hi, SPEED_POINTS)
    first = study.case.signals()[0]
    pitch = [("theta_c_ddot", None)] if study.case.pitch else []
    # every floor point (the centre always: the bending modes show there) with the first weighting
    floor = [(p, first[1]) for p in dict.fromkeys([*study.case.points, "z_centre_ddot"])] \
        if first[0] != "theta_c_ddot" else [first]
    # on an executor the longest first (the paper's audit, the optimization), then the ride over
    # speed (needed first here), the spectra, the active designs; this process meanwhile computes
    # the comfort values the curves do not hold. Serially each part is computed where its result
    # is asked for, in the order as before: the numbers and the progress calls are the same.
    paper_tasks = [(_submit if fn is _audit else _submit_here)(executor, fn, study.vehicle, **options)
                   for fn, options in _PAPER_PARTS] if with_paper else None
    opt_task = _submit(executor, _optimization_part, study, params[study.designs[0].name]) \
        if with_optimization else None
    sweep_tasks = {(name, output, weighting): _submit(executor, speed_sweep, m, output, study.case.tracks[0], speeds,
                                                      weighting=weighting, label=name)
                   for name, m in (models.items() if "speed" in parts else ()) for output, weighting in [*floor, *pitch]}
    f = np.geomspace(0.1, 30.0, 1200)
    psd_signals = [*floor, *[("theta_c_ddot", "We")][:len(pitch)]] if "psd" in parts else []
    outputs = list(dict.fromkeys([*[o for o, _ in floor], *[p[0] for p in pitch]])) if "resonances" in parts else []
    spectra_tasks = {name: _submit(executor, _spectra, m, name, psd_signals, study.case.speeds_kmh, outputs,
                                   study.case.spectra[study.case.tracks[0]], study.case.speeds_kmh[0], f)
                     for name, m in (models.items() if psd_signals or outputs else ())}
    active_tasks = _active_submit(study, params[study.designs[0].name], executor) \
        if study.active is not None and "active" in parts else None
    comfort = []
    for name, m in models.items():
        for track in study.case.tracks:
            for speed in study.case.speeds_kmh:
                for output, weighting in study.case.signals():
                    sw = sweep_tasks.get((name, output, weighting)) if track == study.case.tracks[0] else None
                    hit = np.flatnonzero(speeds == speed) if sw is not None else ()
                    if len(hit):        # the ride-over-speed curve has this speed: the same integral, not redone
                        r = sw.result()
                        rms, track_name = float(r.rms[hit[0]]), r.track
                    else:
                        r = ride_metric(m, output, study.case.spectra[track], speed, weighting=weighting)
                        rms, track_name = r.rms, r.track
                    unit = m.output_unit(output)
                    comfort.append(ComfortValue(name, track_name, float(speed), output, weighting, rms, unit,
                                                comfort_indices(rms, output, weighting, unit)))
        if progress:
            progress("comfort", name)
    # the band shares need the comparisons' findings: submitted now, collected last
    comparisons = _comparisons(study, comfort)
    band_tasks = _bands(study, models, comparisons, executor) if "bands" in parts else {}
    sweeps = {key: task.result() for key, task in sweep_tasks.items()}
    if progress:
        progress("speed", "")
    from ..analysis.peaks import resonance_peaks

    spectra = {name: task.result() for name, task in spectra_tasks.items()}     # empty: neither part asked for
    psds = {(*sig, float(v)): {name: spectra[name][0][(*sig, float(v))] for name in models}
            for v in study.case.speeds_kmh for sig in psd_signals} if "psd" in parts else {}
    trans = {o: {name: spectra[name][1][o] for name in models} for o in outputs}
    wheel = {o: {name: spectra[name][2][o] for name in models} for o in outputs}
    peaks = {o: {name: resonance_peaks(r.frequency_hz, r.magnitude) for name, r in by.items()}
             for o, by in wheel.items()}
    flex = _flexibility(study, params, models, speeds) if "flexibility" in parts else {}
    opt = effect = None
    if opt_task is not None:
        opt, effect = opt_task.result()
        if progress:
            progress("optimization", "")
    active = _active(study, params[study.designs[0].name], progress, submitted=active_tasks) \
        if active_tasks is not None else []
    paper = None
    if paper_tasks is not None:
        paper = PaperReproduction(*[task.result() for task in paper_tasks])
        if progress:
            progress("paper", "")
    bands = {key: task.result() for key, task in band_tasks.items()}
    result = StudyResult(study, modes, comfort, comparisons, sweeps, psds, trans, peaks, flex, opt,
                         active, effect, paper, bands)
    from .summary import summarize

    return replace(result, summary=summarize(result))


def _bands(study, models, comparisons, executor=None) -> dict:
    """Band shares of the centre floor (every design and speed) and of the findings' keys, as futures.

    One task of ``executor`` per key (default: each computed serially, in this process, when its
    result is asked for; the same numbers).
    """
    from ..analysis.bands import band_shares
    from .summary import finding_keys

    signals = study.case.signals()
    floor = [s for s in signals if s[0] != "theta_c_ddot"]
    keys = []
    if floor:
        centre = next((s for s in floor if s[0] == "z_centre_ddot"), floor[0])
        keys += [(d.name, study.case.tracks[0], float(v), *centre) for v in study.case.speeds_kmh
                 for d in study.designs]
    keys += finding_keys(study, comparisons)
    return {key: _submit(executor, band_shares, models[key[0]], key[3], key[1], key[2], weighting=key[4])
            for key in dict.fromkeys(keys)}

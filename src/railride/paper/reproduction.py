"""Reproduction of the paper's sine experiment: Tables 4 and 5, Figures 5-14.

The experiment: a sine of amplitude 0.01 m on wheel z_w1 only, the other
wheels at rest. Definitions used throughout (and printed with the results):

* amplitude = peak of the steady-state periodic response, ``A |H(j 2 pi f)|``
  from the exact frequency response; the maximum of the simulation from rest
  (start-up transient included) is reported beside it;
* ride index = Eq. (1), ``4.42 a^0.3``, with ``a`` the RMS of the
  steady-state body pitch acceleration in rad/s^2 (``A |H| / sqrt 2``); the
  variant with ``a`` = the peak amplitude is reported too, since the paper's
  numbers hint that it was used.

Table 4's "without" is weight 0 on both stages, "with" is Table 2. Table 5
varies one stage's weight with the other at 1. No value printed in the paper
is ever used as a model value: :data:`railride.paper.equation_audit.PAPER_VALUES` is only
compared against.
"""

from __future__ import annotations

import math

from dataclasses import dataclass, field

import numpy as np

from .._errors import ParameterError
from .._results import plain
from .._lti import sine_steady_state
from .._validate import describe, instance_of, real_number
from .equation_audit import PAPER_VALUES, RIGID_ONLY
from ..comfort.indices import ride_index
from ..vehicle.model import HalfVehicle
from ..vehicle.parameters import DEFAULT_PARAMETER_SET, PARAMETER_SET_SOURCES, VehicleParameters
from ..analysis.time_simulation import ACCELERATION_OUTPUTS, check_sampling, simulate, sine_input, time_vector

__all__ = ["Reproduction", "reproduce", "sine_design", "SineDesign", "TABLE5_WEIGHTS", "FREQUENCY_READINGS"]

#: The weights of Table 5 (0 added for both stages; the paper prints it for the secondary).
TABLE5_WEIGHTS = (0.0, 0.5, 0.8, 1.0, 1.2, 1.5)

#: The two readings of the paper's "frequency 2 pi Hz". [Hz]
FREQUENCY_READINGS = {"2*pi rad/s (Simulink sine block)": 1.0, "2*pi Hz (literal)": 2 * np.pi}


def _pct(model, paper):
    if paper is None or paper == 0:
        return None
    return 100.0 * (model - paper) / paper


@dataclass(frozen=True)
class SineDesign:
    """Sine-experiment results for one design.

    Attributes
    ----------
    primary, secondary : float
        Stage weights. [-]
    amplitude : dict
        Steady-state peak amplitude of every acceleration output. [m/s^2, rad/s^2]
    max_from_rest : dict or None
        Largest |y| of the simulation from rest (transient included).
    ride_index : float
        Eq. (1) on the steady-state RMS of theta_c_ddot. [-]
    ride_index_peak : float
        Eq. (1) on the steady-state peak of theta_c_ddot. [-]
    simulation : SimulationResult or None
    """

    primary: float
    secondary: float
    amplitude: dict
    max_from_rest: dict | None
    ride_index: float
    ride_index_peak: float
    simulation: object = None

    @property
    def theta_c_ddot_rms(self) -> float:
        """Steady-state RMS of body pitch acceleration. [rad/s^2]"""
        return self.amplitude["theta_c_ddot"] / np.sqrt(2)

    def to_dict(self) -> dict:
        """Plain data (JSON-ready); the simulation's time history is left out (``simulation.to_dict()``)."""
        return plain({"primary": self.primary, "secondary": self.secondary, "amplitude": self.amplitude,
                      "max_from_rest": self.max_from_rest, "theta_c_ddot_rms": self.theta_c_ddot_rms,
                      "ride_index": self.ride_index, "ride_index_peak": self.ride_index_peak})

    def __str__(self) -> str:
        return (f"Sine design primary {self.primary:g}, secondary {self.secondary:g}: theta_c_ddot rms "
                f"{self.theta_c_ddot_rms:.4g} rad/s^2, paper pitch index {self.ride_index:.3f} "
                f"(on the peak: {self.ride_index_peak:.3f})")


def sine_design(params: VehicleParameters, primary: float, secondary: float, formulation="lagrange",
                frequency_hz=1.0, amplitude=0.01, wheel="z_w1", duration_s=20.0, fs_hz=500.0,
                time_domain=True) -> SineDesign:
    """Steady state (and optionally the simulation from rest) of one design.

    Parameters
    ----------
    params : VehicleParameters
        Vehicle before weighting.
    primary, secondary : float
        Longitudinal stage weights. [-]
    formulation : {"lagrange", "paper"}
    frequency_hz : float
        Sine frequency. [Hz]
    amplitude : float
        Sine amplitude. [m]
    wheel : str
        Excited wheel input. [m]
    duration_s, fs_hz : float
        Simulated duration [s] and sampling rate [Hz] (time domain only).
    time_domain : bool
        Also simulate from rest.
    """
    instance_of("params", params, VehicleParameters)
    if not isinstance(wheel, str) or wheel not in HalfVehicle.inputs:
        raise ParameterError(f"wheel: expected one of {', '.join(HalfVehicle.inputs)}, got {describe(wheel)}")
    frequency_hz = real_number("frequency_hz", frequency_hz, "Hz", minimum=0, strict=True)
    amplitude = real_number("amplitude", amplitude, "m", minimum=0, strict=True)   # as sine_input takes it
    model = HalfVehicle(params.scaled(primary=primary, secondary=secondary), formulation)
    fr = model.frequency_response([frequency_hz], [wheel], list(ACCELERATION_OUTPUTS))
    amp = {o: float(sine_steady_state(fr(o, wheel)[0], amplitude)[0]) for o in ACCELERATION_OUTPUTS}
    sim, mfr = None, None
    if time_domain:
        check_sampling(fs_hz, frequency_hz)
        t = time_vector(duration_s, fs_hz)
        z, v = sine_input(t, amplitude, frequency_hz)
        sim = simulate(model, t, {wheel: z}, {wheel: v})
        mfr = {o: sim.max_abs(o) for o in ACCELERATION_OUTPUTS}
    a = amp["theta_c_ddot"]
    return SineDesign(float(primary), float(secondary), amp, mfr, ride_index(a / np.sqrt(2)),
                      ride_index(a), sim)


@dataclass(frozen=True)
class Reproduction:
    """Tables 4 and 5 and the figure values, model beside paper."""

    table4: dict
    table5: dict
    figures: dict
    frequency_readings: dict
    settings: dict
    designs: dict = field(default_factory=dict, repr=False)

    def to_dict(self) -> dict:
        """Plain data (JSON-ready): the tables, figure values, readings, settings and each design."""
        return plain({"table4": self.table4, "table5": self.table5, "figures": self.figures,
                      "frequency_readings": self.frequency_readings, "settings": self.settings,
                      "designs": {k: d.to_dict() for k, d in self.designs.items()}})

    def __str__(self) -> str:
        s, r = self.settings, self.table4["ride_index"]
        return (f"Reproduction of the sine experiment ({s['amplitude']} m at {s['frequency_hz']:.4g} Hz on "
                f"{s['wheel']}, {s['formulation']}): paper pitch index without dampers {r['without']['model']:.3f} "
                f"(paper {r['without']['paper']}), with {r['with']['model']:.3f} (paper {r['with']['paper']})")

    def plot(self, output: str | None = None, ax=None):
        """Time history of one acceleration, or (default) Eq. (1) over time as in Fig. 14.

        Drawn by :func:`railride.plotting.reproduction_plots.plot_time_history` or
        :func:`~railride.plotting.reproduction_plots.plot_ride_index_over_time`.

        Parameters
        ----------
        output : str, optional
            Acceleration output, e.g. ``"theta_c_ddot"``; default the ride
            index over time.
        ax : matplotlib.axes.Axes, optional
            Axes to draw on (default: a new figure).

        Returns
        -------
        list of matplotlib.lines.Line2D
        """
        from ..plotting.reproduction_plots import plot_ride_index_over_time, plot_time_history

        if output is None:
            return plot_ride_index_over_time(self, ax=ax)
        return plot_time_history(self, output, ax=ax)

    def text(self) -> str:
        s = self.settings
        out = [f"Reproduction of the paper's sine experiment: {s['amplitude']} m at {s['frequency_hz']:.4g} Hz "
               f"on {s['wheel']}, formulation {s['formulation']!r}, parameter set "
               f"{s['parameter_set'] or 'custom (vehicle given)'}",
               f"  amplitude = {s['definitions']['amplitude']}",
               f"  ride index = {s['definitions']['ride_index']}", "",
               "Table 4                              paper    model  diff [%]  (max from rest / peak variant)"]
        t4 = self.table4
        for case in ("without", "with"):
            r = t4["theta_c_ddot_amplitude"][case]
            out.append(f"  theta_c_ddot amplitude {case:<8} {r['paper']:8.3f} {r['model']:8.4f} {r['difference_pct']:+8.1f}"
                       f"   ({r['model_max_from_rest']:.4f} rad/s^2 from rest)" if r['model_max_from_rest'] is not None else
                       f"  theta_c_ddot amplitude {case:<8} {r['paper']:8.3f} {r['model']:8.4f} {r['difference_pct']:+8.1f}")
        for case in ("without", "with"):
            r = t4["ride_index"][case]
            out.append(f"  ride index {case:<20} {r['paper']:8.3f} {r['model']:8.3f} {r['difference_pct']:+8.1f}"
                       f"   (peak variant {r['model_peak_variant']:.3f})")
        imp = t4["improvement_pct"]
        def _pct_text(v):
            return "undefined (no body pitch without the dampers)" if v is None else f"{v:.1f} %"

        out.append(f"  improvement: theta_c_ddot paper {imp['theta_c_ddot']['paper']} %, model "
                   f"{_pct_text(imp['theta_c_ddot']['model'])}; ride index paper {imp['ride_index']['paper']} %, "
                   f"model {_pct_text(imp['ride_index']['model'])}")
        out += ["", "Table 5 (ride index)     weight    paper    model  diff [%]  peak variant"]
        for stage in ("secondary", "primary"):
            for r in self.table5[stage]:
                p = "      -" if r["paper"] is None else f"{r['paper']:8.3f}"
                d = "       -" if r["difference_pct"] is None else f"{r['difference_pct']:+8.1f}"
                out.append(f"  {stage:<20} {r['weight']:8.2f} {p} {r['model']:8.3f} {d}  {r['model_peak_variant']:.3f}")
        out += ["", "Figure values (amplitudes the text quotes)   paper without/with    model without/with (steady)"]
        for o, r in self.figures.items():
            out.append(f"  {o:<14} {r['paper']['without']:8.3f} / {r['paper']['with']:<8.3f}   "
                       f"{r['model']['without']:8.4f} / {r['model']['with']:<8.4f}")
        out += ["", "Which reading of 'frequency 2 pi Hz' is closer to the paper (geometric-mean ratio of model to "
                    "paper, 1 = perfect; groups: body = theta_c_ddot, z_c_ddot; bogies = z_b1, theta_b1, z_b2, x_b1 "
                    "accelerations; ride_index = Table 4):"]
        for name, r in self.frequency_readings.items():
            groups = ", ".join(f"{g} {v['geometric_mean_ratio']:.3g}" for g, v in r["by_group"].items())
            out.append(f"  {name:<34} f = {r['frequency_hz']:.4f} Hz: all amplitudes {r['geometric_mean_ratio']:.3g} "
                       f"(mean |log10| {r['mean_abs_log10_ratio']:.3f}); by group: {groups}")
        closer = self.settings.get("closer_frequency_reading") or {}
        short = {"all_amplitudes": "all amplitudes (body and bogies)",
                 "body_and_ride_index": "body and ride index (the paper's subject)"}
        out += [f"  closer by {short[k]}: {v}" for k, v in closer.items() if k in short]
        return "\n".join(out)


_SCORE_GROUPS = {"body": ("theta_c_ddot", "z_c_ddot"),
                 "bogies": ("z_b1_ddot", "theta_b1_ddot", "z_b2_ddot", "x_b1_ddot")}


def _score(logs):
    logs = np.asarray(logs, dtype=float)
    if logs.size == 0:        # nothing comparable (e.g. an input that never reaches the body)
        return {"geometric_mean_ratio": math.nan, "mean_abs_log10_ratio": math.nan, "n_values": 0}
    return {"geometric_mean_ratio": float(10 ** logs.mean()), "mean_abs_log10_ratio": float(np.abs(logs).mean()),
            "n_values": int(logs.size)}


def _improvement(with_value: float, without_value: float):
    """100 (1 - with / without) [%]; None when there is nothing to improve (without = 0)."""
    return None if without_value == 0 else 100 * (1 - with_value / without_value)


def _figure_score(designs_by_case, paper_fig, paper_t4, paper_ri):
    """Compare the quoted amplitudes and Table 4's ride index with the model, by group."""
    paper = {o: v for o, v in paper_fig.items()}
    paper["theta_c_ddot"] = paper_t4
    groups = {}
    all_logs = []
    for g, outs in _SCORE_GROUPS.items():
        logs = [np.log10(designs_by_case[c].amplitude[o] / paper[o][c])
                for o in outs for c in ("without", "with") if paper[o][c] > 0 and designs_by_case[c].amplitude[o] > 0]
        groups[g] = _score(logs)
        all_logs += logs
    ri_logs = [np.log10(designs_by_case[c].ride_index / paper_ri[c]) for c in ("without", "with")
               if designs_by_case[c].ride_index > 0 and paper_ri[c] > 0]
    groups["ride_index"] = _score(ri_logs)
    body_logs = [np.log10(designs_by_case[c].amplitude[o] / paper[o][c]) for o in _SCORE_GROUPS["body"]
                 for c in ("without", "with") if paper[o][c] > 0 and designs_by_case[c].amplitude[o] > 0]
    groups["body_and_ride_index"] = _score(body_logs + ri_logs)
    return {**_score(all_logs), "by_group": groups}


#: What each score of :func:`reproduce`'s ``closer_frequency_reading`` covers.
READING_SCORES = {
    "all_amplitudes": "every amplitude the text quotes: body (theta_c_ddot, z_c_ddot) and bogies (z_b1, theta_b1, "
                      "z_b2, x_b1 accelerations), without and with the dampers",
    "body_and_ride_index": "the body amplitudes (theta_c_ddot, z_c_ddot) and Table 4's ride index, without and "
                           "with the dampers: the paper's subject",
}


def _closer(readings, score):
    """The reading with the smaller mean |log10(model / paper)| of one score (NaN last)."""
    def key(name):
        r = readings[name] if score == "all_amplitudes" else readings[name]["by_group"][score]
        return (math.isnan(r["mean_abs_log10_ratio"]), r["mean_abs_log10_ratio"])
    return min(readings, key=key)


def reproduce(params: VehicleParameters | None = None, formulation: str = "lagrange", frequency_hz: float = 1.0,
              amplitude: float = 0.01, wheel: str = "z_w1", duration_s: float = 20.0, fs_hz: float = 500.0,
              time_domain: bool = True, progress=None, parameter_set: str | None = None) -> Reproduction:
    """Reproduce Tables 4 and 5 and the figure values of the paper.

    Parameters
    ----------
    params : VehicleParameters, optional
        Vehicle (default: the parameter set named by ``parameter_set``).
        Not together with ``parameter_set``.
    formulation : {"lagrange", "paper"}
    frequency_hz : float
        Sine frequency (default 1 Hz: "2 pi" read as rad/s). [Hz]
    amplitude : float
        Sine amplitude. [m]
    wheel : str
        Excited wheel.
    duration_s, fs_hz : float
        Simulation length [s] and sampling rate [Hz] for the from-rest values.
    time_domain : bool
        Simulate from rest for Table 4 (the maxima and the time histories).
    progress : callable, optional
        Called once per design evaluated.
    parameter_set : str, optional
        Name of a vehicle parameter set of
        :data:`railride.vehicle.PARAMETER_SETS`: ``"table2"`` (the paper's
        Table 2 as printed, the default) or ``"cited-source"`` (Table 2's
        source as quoted in public code). Reported as
        ``settings["parameter_set"]`` (``None`` for explicit ``params``).

    Returns
    -------
    Reproduction

    Raises
    ------
    ParameterError
        If both ``params`` and ``parameter_set`` are given, the set is
        unknown, or ``params`` has a ``car_body`` (the paper's experiment is
        of its rigid car body, as :func:`~railride.paper.equation_audit.audit`).
    """
    if params is not None and parameter_set is not None:
        raise ParameterError(f"parameter_set: give either params or a parameter set, not both "
                             f"(got params and {parameter_set!r})")
    if params is None:
        parameter_set = DEFAULT_PARAMETER_SET if parameter_set is None else parameter_set
        params = VehicleParameters.from_parameter_set(parameter_set)
    instance_of("params", params, VehicleParameters)
    if params.car_body is not None:
        raise ParameterError(f"car_body: {RIGID_ONLY}; expected a vehicle without a car body (rigid)")
    tick = progress or (lambda *a, **k: None)
    kw = dict(formulation=formulation, frequency_hz=frequency_hz, amplitude=amplitude, wheel=wheel,
              duration_s=duration_s, fs_hz=fs_hz)
    pv = PAPER_VALUES
    designs = {}
    designs["without"] = sine_design(params, 0.0, 0.0, time_domain=time_domain, **kw); tick()
    designs["with"] = sine_design(params, 1.0, 1.0, time_domain=time_domain, **kw); tick()
    t4p = pv["table4"]
    table4 = {"theta_c_ddot_amplitude": {}, "ride_index": {}}
    for case in ("without", "with"):
        d = designs[case]
        a = d.amplitude["theta_c_ddot"]
        table4["theta_c_ddot_amplitude"][case] = {
            "paper": t4p["theta_c_ddot_amplitude"][case], "model": a,
            "difference_pct": _pct(a, t4p["theta_c_ddot_amplitude"][case]),
            "model_max_from_rest": None if d.max_from_rest is None else d.max_from_rest["theta_c_ddot"],
            "model_rms": d.theta_c_ddot_rms}
        table4["ride_index"][case] = {
            "paper": t4p["ride_index"][case], "model": d.ride_index,
            "difference_pct": _pct(d.ride_index, t4p["ride_index"][case]),
            "model_peak_variant": d.ride_index_peak}
    w0, w1 = designs["without"], designs["with"]
    table4["improvement_pct"] = {
        "theta_c_ddot": {"paper": t4p["improvement_pct"]["theta_c_ddot"],
                         "model": _improvement(w1.amplitude["theta_c_ddot"], w0.amplitude["theta_c_ddot"])},
        "ride_index": {"paper": t4p["improvement_pct"]["ride_index"],
                       "model": _improvement(w1.ride_index, w0.ride_index)}}
    table5 = {"secondary": [], "primary": []}
    for stage in ("secondary", "primary"):
        for w in sorted(TABLE5_WEIGHTS, reverse=True):
            if w == 1.0:
                d = designs["with"]
            else:
                d = sine_design(params, w if stage == "primary" else 1.0, w if stage == "secondary" else 1.0,
                                time_domain=False, **kw)
                tick()
            designs[f"{stage}={w:g}"] = d
            paper = pv["table5"][stage].get(w)
            table5[stage].append({"weight": w, "paper": paper, "model": d.ride_index,
                                  "difference_pct": _pct(d.ride_index, paper),
                                  "model_peak_variant": d.ride_index_peak,
                                  "theta_c_ddot_rms": d.theta_c_ddot_rms})
    table5["note"] = ("each stage's weight varied with the other stage at 1; the paper's secondary row "
                      "'0 (no longitudinal dampers)' is computed here with secondary = 0, primary = 1 "
                      "(Table 4 'without' has both at 0)")
    figures = {}
    for o, v in pv["figures"].items():
        figures[o] = {"paper": v, "model": {c: designs[c].amplitude[o] for c in ("without", "with")},
                      "model_max_from_rest": None if not time_domain else
                      {c: designs[c].max_from_rest[o] for c in ("without", "with")}}
    readings = {}
    for name, f in FREQUENCY_READINGS.items():
        kw_f = {**kw, "frequency_hz": f}
        dd = {"without": sine_design(params, 0.0, 0.0, time_domain=False, **kw_f),
              "with": sine_design(params, 1.0, 1.0, time_domain=False, **kw_f)}
        readings[name] = {"frequency_hz": f, **_figure_score(dd, pv["figures"], t4p["theta_c_ddot_amplitude"],
                                                               t4p["ride_index"])}
    closer = {score: _closer(readings, score) for score in READING_SCORES}
    settings = {
        "frequency_hz": frequency_hz, "amplitude": amplitude, "wheel": wheel, "formulation": formulation,
        "parameter_set": parameter_set,
        "parameter_set_source": None if parameter_set is None else PARAMETER_SET_SOURCES[parameter_set],
        "duration_s": duration_s if time_domain else None, "fs_hz": fs_hz if time_domain else None,
        "closer_frequency_reading": closer,
        "definitions": {
            "closer_frequency_reading": "per score, the reading of 'frequency 2 pi Hz' with the smaller mean "
                                        "|log10(model / paper)|; " + "; ".join(f"{k}: {v}"
                                                                             for k, v in READING_SCORES.items()),
            "amplitude": "peak of the steady-state periodic response A|H(j 2 pi f)| (exact frequency response); "
                         "model_max_from_rest = max |y| of the simulation from rest, start-up transient included",
            "ride_index": "Eq. (1) 4.42 a^0.3 with a = RMS of the steady-state body pitch acceleration "
                          "[rad/s^2] = A|H|/sqrt(2); model_peak_variant uses a = peak amplitude",
            "without": "primary = secondary = 0", "with": "Table 2 (primary = secondary = 1)",
            "simulation": "python-control forced_response: exact discretization for linearly interpolated "
                          "input, wheel-velocity input form",
        },
    }
    return Reproduction(table4, table5, figures, readings, settings, designs)

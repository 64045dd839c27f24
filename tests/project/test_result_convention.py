"""Every public result object follows one convention.

A result is a frozen dataclass with a complete, JSON-ready ``to_dict()``
(``json.dumps(..., allow_nan=False)`` works without a custom encoder, and
every field is there or its omission is stated below), a readable
``__str__`` (not the dataclass repr) and, where the plotting layer draws it,
a ``.plot()`` that imports :mod:`railride.plotting` inside the method and
delegates to it.

The instances come from small real computations (the fixture table
:data:`BUILDERS`), so a ``to_dict`` that leaks a numpy array or a NaN, or a
``__str__`` that breaks on real numbers, fails here. A public dataclass that
is neither in the table nor listed as an input/specification type fails :func:`test_every_public_dataclass_is_classified`,
so a new result cannot skip the convention.
"""

from __future__ import annotations

import dataclasses
import importlib
import inspect
import json

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402


SUBPACKAGES = ["vehicle", "comfort", "track", "analysis", "design", "active", "paper", "study",
               "plotting", "report"]

#: Public dataclasses that are inputs, specifications or parameter tables, not
#: results of a computation (they are read from files or written by the user).
NOT_RESULTS = {
    "AnalogSection": "a weighting's analog section (building block of a filter)",
    "WeightingParameters": "documented parameter set of a weighting",
    "SperlingParameters": "documented parameter set of the Sperling weighting",
    "Measurement": "a measured record as loaded (input of evaluate_record)",
    "VehicleParameters": "vehicle input (Table 2 / TOML)",
    "CarBody": "vehicle input (flexible car body)",
    "ModeShapeTable": "vehicle input (FE mode shapes)",
    "Element": "a suspension element of the model",
    "Leaf": "a node of a network expression (vehicle input)", "Branch": "a node of a network expression (vehicle input)",
    "TrackSpectrum": "track input (spectrum)",
    "SineCase": "excitation specification",
    "TrackCase": "excitation specification",
    "Measure": "a measure's definition in the damper problem",
    "Design": "study specification", "Case": "study specification", "OptimizationSpec": "study specification",
    "ActiveSpec": "study specification", "Study": "study specification",
    "Document": "Typst markup being built (the report's layout state)",
    "DesignProblem": "active-suspension problem definition", "ActuatedPlant": "active-suspension plant",
}

#: Fields that ``to_dict`` deliberately gives in another form or leaves out.
TO_DICT_FORM = {
    "DesignComparison": {"key": "as track, speed_kmh, output and weighting"},
    "ComfortValue": {"indices": "merged in under their own names (sperling_wz, paper_pitch_index, ...)"},
    "ActiveEvaluation": {k: "flattened as <output>_<metric> keys (the CLI's JSON form, ActiveEvaluation.metrics)"
                         for k in ("sperling_rms", "sperling_wz", "rms", "deflection_rms_m", "we_rms")},
    "ActuatorForces": {"rms_n": "as actuator_force_rms_n"},
    "ControllerDesign": {"plant": "as layout and actuators", "closed_loop": "as closed_loop_states and poles",
                         "problem": "a problem definition, not a result"},
    "FrequencyResponse": {"response": "as magnitude and phase_deg"},
    "Transmissibility": {"response": "as magnitude and phase_deg"},
    "Mode": {"eigenvalue": "as eigenvalue_real and eigenvalue_imag"},
    "RideMetric": {"ride_index": "under the index's honest name only where Eq. (1) applies",
                   "tail_fraction": "a numerical diagnostic of the integration engine",
                   "pade_relative_error": "present only for method 'pade'"},
    "SpeedSweep": {"ride_index": "under the index's honest name only where Eq. (1) applies",
                   "label": "a plot legend", "pade_relative_error": "present only for method 'pade'"},
    "SweepResult": {"ride_index": "under the index's honest name only where Eq. (1) applies"},
    "OptimizationResult": {"grid": "the grid check is summarized in grid_check",
                           "ride_index": "under the index's honest name only where Eq. (1) applies"},
    "ParetoFront": {"names": "as variables", "x": "in the rows of front", "ride_index": "in front",
                    "value": "in front"},
    "MeanComfortEvaluation": {"result": "its fields merged in"},
    "SineDesign": {"simulation": "the time history: simulation.to_dict()"},
    "Reproduction": {},
    "SimulationResult": {},
}

#: Result classes with a plotting-layer function: ``.plot()`` must delegate to it.
PLOTTED = {"Transmissibility", "OutputPSD", "SpeedSweep", "SimulationResult", "TrackProfile", "SweepResult",
           "OptimizationResult", "ParetoFront", "Reproduction"}


# ------------------------------------------------------------------ fixtures: small real computations
def _model():
    from railride.vehicle.model import HalfVehicle

    return HalfVehicle()


def _modal():
    return _model().modes()


def _mode():
    return next(m for m in _modal().modes if m.kind == "oscillatory")


def _frequency_response():
    return _model().frequency_response([0.5, 1.0, 2.0], ["z_w1"], ["theta_c_ddot", "z_c_ddot"])


def _transmissibility():
    from railride.analysis.frequency_response import transmissibility

    return transmissibility(_model(), "z_c_ddot", "z_w1", np.geomspace(0.3, 5.0, 120))


def _peak():
    return _transmissibility().peaks[0]


def _sine_response():
    from railride.analysis.frequency_response import sine_response

    return sine_response(_model(), "theta_c_ddot", 1.0, 0.01)


def _ride_metric():
    from railride.analysis.random_response import ride_metric

    return ride_metric(_model(), "theta_c_ddot", "erri-low", 120.0)


def _output_psd():
    from railride.analysis.random_response import output_psd

    return output_psd(_model(), "z_c_ddot", "erri-low", 120.0, np.geomspace(0.5, 20, 40), weighting="Wb")


def _speed_sweep():
    from railride.analysis.random_response import speed_sweep

    return speed_sweep(_model(), "theta_c_ddot", "erri-low", [80.0, 120.0])


def _simulation():
    from railride.analysis.time_simulation import simulate, sine_input, time_vector

    t = time_vector(1.0, 100.0)
    z, v = sine_input(t, 0.01, 1.0)
    return simulate(_model(), t, {"z_w1": z}, {"z_w1": v})


def _signal(seconds=12.0, fs=500.0, seed=0):
    rng = np.random.default_rng(seed)
    return rng.normal(0.0, 0.1, int(seconds * fs)), fs


def _mean_comfort():
    from railride.comfort.indices import mean_comfort

    (a, fs), (b, _), (c, _) = _signal(seed=1), _signal(seed=2), _signal(seed=3)
    return mean_comfort(a, b, c, fs)


def _basic_method_check():
    from railride.comfort.metrics import basic_method_check

    a, fs = _signal()
    return basic_method_check(a, fs)


def _measurement():
    from railride.comfort.measured import Measurement

    (a, fs), (b, _), (c, _) = _signal(seed=1), _signal(seed=2), _signal(seed=3)
    return Measurement({"x": a, "y": b, "z": c}, fs, "synthetic")


def _record_evaluation():
    from railride.comfort.record import evaluate_record

    return evaluate_record(_measurement(), "z", "Wk")


def _mean_comfort_evaluation():
    from railride.comfort.record import evaluate_mean_comfort

    return evaluate_mean_comfort(_measurement())


def _track_profile():
    from railride.track.spectra import random_profile

    return random_profile("erri-low", 200.0, seed=0)


_FAST = dict(popsize=6, maxiter=15, grid_points=5)


def _evaluation():
    from railride.design.damper_problem import DamperProblem

    return DamperProblem().evaluate(np.array([[1.0, 1.0], [0.0, 0.0]]))


def _optimization():
    from railride.design.optimization import optimize_dampers

    return optimize_dampers(**_FAST)


def _pareto():
    from railride.design.pareto import pareto_front

    return pareto_front("bogie-pitch", points=5)


def _sweep():
    from railride.design.sweeps import sweep

    return sweep(np.array([0.0, 1.0, 2.0]), np.array([0.0, 1.0, 2.0]))


def _audit():
    from railride.paper.equation_audit import audit

    return audit()


def _sine_design():
    from railride.paper.reproduction import sine_design
    from railride.vehicle.parameters import VehicleParameters

    return sine_design(VehicleParameters(), 1.0, 1.0, duration_s=2.0, fs_hz=100.0)


def _reproduction():
    from railride.paper.reproduction import reproduce

    return reproduce(duration_s=4.0, fs_hz=100.0)


def _controller_design():
    from railride.active.lqr import lqr_design
    from railride.active.plants import actuated_plant

    return lqr_design(actuated_plant(_model(), "secondary-vertical"), rho=1e-3)


def _active_evaluation():
    from railride.active.evaluation import evaluate_controller

    return evaluate_controller(_instance("ControllerDesign"), "erri-low", 120.0)


def _actuator_forces():
    from railride.active.evaluation import evaluate_controller

    return evaluate_controller(_instance("ControllerDesign"), "erri-low", 120.0, forces_only=True)


def _active_comparison():
    from railride.active.evaluation import compare_with_passive

    return compare_with_passive(_instance("ControllerDesign"), "erri-low", 120.0)


def _study_result():
    # a small flexible study (two designs, one point, skyhook only): comfort, comparisons,
    # flexibility and the active part from one evaluation
    import railride as rr
    from railride.study.spec import ActiveSpec
    from railride.vehicle.car_body import CarBody

    v = rr.VehicleParameters().replace(car_body=CarBody([9.0], 0.02))
    s = rr.Study("convention", v, "inline",
                 (rr.Design("as given"), rr.Design("no longitudinal", {"primary": 0.0, "secondary": 0.0})),
                 rr.Case(points=("z_centre_ddot",), speeds_kmh=(120.0,), speed_range_kmh=(80.0, 160.0)),
                 active=ActiveSpec(layouts=("secondary-vertical",), controllers=("skyhook",)))
    return rr.evaluate_study(s, parts=("comfort", "flexibility", "active"))


def _comfort_value():
    return _instance("StudyResult").comfort[0]


def _design_comparison():
    return _instance("StudyResult").comparisons[0]


def _active_result():
    return _instance("StudyResult").active[0]


def _flexibility_result():
    return next(iter(_instance("StudyResult").flexibility.values()))


def _optimization_effect():
    from railride.study.spec import OptimizationSpec
    import railride as rr

    s = rr.Study("effect", rr.VehicleParameters(), "Table 2", (rr.Design("as given"),),
                 rr.Case(points=("z_front_ddot",), speeds_kmh=(120.0,)),
                 optimization=OptimizationSpec())
    return rr.evaluate_study(s, parts=("optimization",)).optimization_effect


def _paper_reproduction():
    import railride as rr

    s = rr.Study("paper", rr.VehicleParameters(), "Table 2", (rr.Design("as given"),),
                 rr.Case(points=("z_front_ddot",), speeds_kmh=(120.0,)))
    return rr.evaluate_study(s, parts=("paper",)).paper


def _bands():
    from railride.analysis.bands import band_shares
    from railride.vehicle.model import HalfVehicle
    import railride as rr

    return band_shares(HalfVehicle(rr.VehicleParameters()), "theta_c_ddot", "erri-low", 120.0)


def _band_change():
    from railride.analysis.bands import band_shares, compare_bands
    from railride.vehicle.model import HalfVehicle
    import railride as rr

    b = band_shares(HalfVehicle(rr.VehicleParameters().scaled(c_2x=3.0)), "theta_c_ddot", "erri-low", 120.0)
    return compare_bands(_instance("BandShares"), b, "as given", "c_2x x3")


def _summary_study():
    # two designs that differ (a soft primary): rankings, findings with their bands
    import railride as rr

    s = rr.Study("summary", rr.VehicleParameters(), "Table 2",
                 (rr.Design("as given"), rr.Design("soft primary", {}, {"k_1z": 3.0e5})),
                 rr.Case(points=("z_front_ddot",), weightings=("sperling-vertical", "Wb"), speeds_kmh=(120.0,)))
    return rr.evaluate_study(s, parts=("comfort", "bands"))


BUILDERS = {
    "BandShares": _bands, "Band": lambda: _instance("BandShares").bands[0], "BandChange": _band_change,
    "StudySummary": lambda: _summary_study().summary,
    "Ranking": lambda: _instance("StudySummary").rankings[0],
    "Finding": lambda: _instance("StudySummary").findings[0],
    "ComfortClass": lambda: _instance("StudySummary").comfort_classes[0],
    "StudyResult": _study_result, "PaperReproduction": _paper_reproduction, "ComfortValue": _comfort_value, "DesignComparison": _design_comparison,
    "ActiveResult": _active_result, "FlexibilityResult": _flexibility_result,
    "OptimizationEffect": _optimization_effect,
    "ControllerDesign": _controller_design, "ActiveEvaluation": _active_evaluation,
    "ActuatorForces": _actuator_forces, "ActiveComparison": _active_comparison,
    "ModalAnalysis": _modal, "Mode": _mode, "FrequencyResponse": _frequency_response,
    "Transmissibility": _transmissibility, "Peak": _peak, "SineResponse": _sine_response,
    "RideMetric": _ride_metric, "OutputPSD": _output_psd, "SpeedSweep": _speed_sweep,
    "SimulationResult": _simulation, "MeanComfort": _mean_comfort, "BasicMethodCheck": _basic_method_check,
    "RecordEvaluation": _record_evaluation,
    "MeanComfortEvaluation": _mean_comfort_evaluation, "TrackProfile": _track_profile,
    "Evaluation": _evaluation, "OptimizationResult": _optimization, "ParetoFront": _pareto,
    "SweepResult": _sweep, "Audit": _audit, "SineDesign": _sine_design, "Reproduction": _reproduction,
}


def _public_dataclasses():
    out = {}
    for sub in SUBPACKAGES:
        ns = importlib.import_module(f"railride.{sub}")
        for name in ns.__all__:
            obj = getattr(ns, name)
            if inspect.isclass(obj) and dataclasses.is_dataclass(obj):
                out[name] = obj
    return out


PUBLIC = _public_dataclasses()
_CACHE: dict = {}


def _instance(name):
    if name not in _CACHE:
        _CACHE[name] = BUILDERS[name]()
    return _CACHE[name]


# ------------------------------------------------------------------ the checks
def test_every_public_dataclass_is_classified():
    unclassified = sorted(set(PUBLIC) - set(BUILDERS) - set(NOT_RESULTS))
    assert not unclassified, f"public dataclasses without a fixture or a reason: {unclassified}"
    assert set(BUILDERS) <= set(PUBLIC), sorted(set(BUILDERS) - set(PUBLIC))
    assert len(BUILDERS) >= 20                                  # the table itself is not empty


def _check(name, obj):
    cls = type(obj)
    problems = []
    if type(obj).__name__ != name:
        problems.append(f"fixture built a {type(obj).__name__}")
    if not cls.__dataclass_params__.frozen:
        problems.append("not frozen")
    else:
        field = dataclasses.fields(obj)[0].name
        try:
            setattr(obj, field, getattr(obj, field))
            problems.append("frozen flag set but assignment worked")
        except dataclasses.FrozenInstanceError:
            pass
    if not hasattr(obj, "to_dict"):
        problems.append("no to_dict()")
    else:
        d = obj.to_dict()
        try:
            json.loads(json.dumps(d, allow_nan=False))
        except (TypeError, ValueError) as exc:
            problems.append(f"to_dict() is not strict JSON: {exc}")
        if isinstance(d, dict):
            stated = TO_DICT_FORM.get(name, {})
            missing = [f.name for f in dataclasses.fields(obj) if f.name not in d and f.name not in stated]
            if missing:
                problems.append(f"to_dict() lacks field(s) {missing}")
        else:
            problems.append(f"to_dict() returned a {type(d).__name__}")
    text = str(obj)
    if cls.__str__ is object.__str__ or text == repr(obj) or text.startswith(f"{name}("):
        problems.append("__str__ is the dataclass repr")
    elif not text.strip():
        problems.append("__str__ is empty")
    if name in PLOTTED:
        plot = getattr(cls, "plot", None)
        if plot is None:
            problems.append("no plot() though the plotting layer draws it")
        elif "..plotting" not in inspect.getsource(plot):
            problems.append("plot() draws itself instead of delegating to railride.plotting")
    return problems


@pytest.mark.parametrize("name", sorted(BUILDERS))
def test_result_follows_the_convention(name):
    problems = _check(name, _instance(name))
    assert not problems, f"{name}: " + "; ".join(problems)


@pytest.mark.parametrize("name", sorted(PLOTTED))
def test_plot_runs_and_returns_what_it_drew(name):
    obj = _instance(name)
    try:
        drawn = obj.plot()
        assert drawn is not None
    finally:
        plt.close("all")


def test_to_dict_numbers_are_the_attributes():
    """The JSON form carries the same numbers, not a rounded or recomputed copy."""
    r = _ride_metric()
    assert r.to_dict()["rms"] == r.rms
    s = _sweep()
    assert s.to_dict()["rms"] == np.asarray(s.rms).tolist()
    fr = _frequency_response()
    assert fr.to_dict()["magnitude"] == np.abs(fr.response).tolist()


def test_plain_turns_non_finite_numbers_into_null():
    from railride._results import plain

    out = plain({"a": np.array([1.0, np.nan, -np.inf]), "b": (np.int64(2), np.bool_(True)), 3: 1 + 2j})
    assert out == {"a": [1.0, None, None], "b": [2, True], "3": {"real": 1.0, "imag": 2.0}}
    json.dumps(out, allow_nan=False)

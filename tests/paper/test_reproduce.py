"""Reproduction: values come from the model, respond to it, never from the paper."""

import json

import numpy as np
import pytest

import importlib
from railride.cli import main
from railride.vehicle.model import HalfVehicle
from railride.vehicle.parameters import VehicleParameters
from railride.paper.reproduction import reproduce, sine_design


@pytest.fixture(scope="module")
def rep():
    return reproduce(duration_s=12.0, fs_hz=200.0)


def test_table4_definitions(rep):
    m = HalfVehicle()
    H = m.frequency_response([1.0], ["z_w1"], ["theta_c_ddot"]).response[0, 0, 0]
    a = 0.01 * abs(H)
    r = rep.table4["theta_c_ddot_amplitude"]["with"]
    assert r["model"] == pytest.approx(a, rel=1e-12)
    ri = rep.table4["ride_index"]["with"]
    # Eq. (1) of the paper evaluated by hand here
    assert ri["model"] == pytest.approx(4.42 * (a / np.sqrt(2)) ** 0.3, rel=1e-12)
    assert ri["model_peak_variant"] == pytest.approx(4.42 * a**0.3, rel=1e-12)


def test_table5_rows_and_shape(rep):
    d = rep.to_dict()
    assert [r["weight"] for r in d["table5"]["primary"]] == [1.5, 1.2, 1.0, 0.8, 0.5, 0.0]
    assert d["table5"]["secondary"][0]["paper"] == 1.211
    assert d["table4"]["ride_index"]["without"]["paper"] == 1.272
    json.dumps(rep.to_dict(), allow_nan=False)


def test_values_respond_to_the_model(rep):
    other = reproduce(VehicleParameters(I_c=1.5e6), time_domain=False)
    assert other.table4["ride_index"]["with"]["model"] != pytest.approx(rep.table4["ride_index"]["with"]["model"], rel=1e-3)
    d1 = sine_design(VehicleParameters(), 1.0, 1.0, time_domain=False)
    d2 = sine_design(VehicleParameters(), 1.2, 1.0, time_domain=False)
    assert d1.ride_index != d2.ride_index


def test_paper_values_never_used_as_model(monkeypatch, rep):
    import copy

    audit_mod = importlib.import_module("railride.paper.equation_audit")

    fake = copy.deepcopy(audit_mod.PAPER_VALUES)
    fake["table4"]["ride_index"]["with"] = 9.99
    fake["table4"]["theta_c_ddot_amplitude"]["with"] = 123.0
    monkeypatch.setattr(importlib.import_module("railride.paper.reproduction"), "PAPER_VALUES", fake)
    r2 = reproduce(time_domain=False)
    assert r2.table4["ride_index"]["with"]["paper"] == 9.99
    assert r2.table4["ride_index"]["with"]["model"] == pytest.approx(rep.table4["ride_index"]["with"]["model"], rel=1e-12)
    assert r2.table4["theta_c_ddot_amplitude"]["with"]["model"] == pytest.approx(
        rep.table4["theta_c_ddot_amplitude"]["with"]["model"], rel=1e-12)


def test_max_from_rest_at_least_steady(rep):
    # The simulation from rest contains the steady state, so its maximum cannot be lower than the
    # steady-state peak, except that a sampled sine can miss its crest by 1 - cos(pi f / fs):
    # 1.2e-4 at 1 Hz and 200 Hz; 0.99 leaves room for that and for the hold error, nothing more.
    for case in ("without", "with"):
        r = rep.table4["theta_c_ddot_amplitude"][case]
        assert r["model_max_from_rest"] >= 0.99 * r["model"]


def test_frequency_readings_reported(rep):
    fr = rep.frequency_readings
    assert len(fr) == 2
    assert {round(v["frequency_hz"], 4) for v in fr.values()} == {1.0, 6.2832}
    closer = rep.settings["closer_frequency_reading"]
    assert set(closer) == {"all_amplitudes", "body_and_ride_index"} and set(closer.values()) <= set(fr)


def test_closer_reading_scores_say_what_they_cover(rep):
    # Recompute the 1 Hz reading's body-and-ride-index score from the values the report prints beside
    # the paper's (Table 4's pitch amplitude and ride index, the z_c_ddot figure amplitude): the mean
    # |log10(model / paper)| over those six numbers. Tolerance 1e-12: the same numbers, summed differently.
    t4, figs = rep.table4, rep.figures
    logs = [np.log10(t4["theta_c_ddot_amplitude"][c]["model"] / t4["theta_c_ddot_amplitude"][c]["paper"])
            for c in ("without", "with")]
    logs += [np.log10(figs["z_c_ddot"]["model"][c] / figs["z_c_ddot"]["paper"][c]) for c in ("without", "with")]
    logs += [np.log10(t4["ride_index"][c]["model"] / t4["ride_index"][c]["paper"]) for c in ("without", "with")]
    one_hz = next(k for k, v in rep.frequency_readings.items() if v["frequency_hz"] == 1.0)
    got = rep.frequency_readings[one_hz]["by_group"]["body_and_ride_index"]
    assert got["n_values"] == 6 and got["mean_abs_log10_ratio"] == pytest.approx(np.mean(np.abs(logs)), rel=1e-12)
    # the two scores decide differently (docs/reproduction.md item 4): body and ride index fit 1 Hz,
    # all amplitudes (the bogies' included) the literal 6.28 Hz
    closer = rep.settings["closer_frequency_reading"]
    assert closer["body_and_ride_index"] == one_hz and closer["all_amplitudes"] != one_hz
    assert "body_and_ride_index" in rep.settings["definitions"]["closer_frequency_reading"]
    assert "closer by body and ride index" in rep.text()


def test_cli_reproduce_json_paper_formulation(capsys):
    rc = main(["reproduce", "--formulation", "paper", "--duration", "4", "--fs", "100", "--json"])
    d = json.loads(capsys.readouterr().out)
    assert rc == 0 and d["settings"]["formulation"] == "paper"
    assert set(d["table4"]) >= {"theta_c_ddot_amplitude", "ride_index"}
    assert set(d["table4"]["ride_index"]["with"]) >= {"paper", "model"}


@pytest.mark.slow
def test_cli_reproduce_figures(tmp_path, capsys):
    rc = main(["reproduce", "--duration", "3", "--fs", "100", "--out", str(tmp_path), "--json"])
    d = json.loads(capsys.readouterr().out)
    assert rc == 0 and len(d["figures_written"]) == 10
    assert all((tmp_path / p.split("/")[-1]).stat().st_size > 1000 for p in d["figures_written"])


def test_reproduce_refuses_a_flexible_car_body():
    # the paper's experiment is of its rigid car body, as the audit's (which refuses one too)
    from railride._errors import ParameterError
    from railride.vehicle.car_body import CarBody

    with pytest.raises(ParameterError, match=r"car_body: the printed Eqs\. \(2\)-\(10\) have no car-body bending"):
        reproduce(VehicleParameters().replace(car_body=CarBody([9.0])), time_domain=False)

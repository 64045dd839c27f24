"""``railride sweep --axis``: named network constants as sweep axes (JSON, text, bad input, no partial files)."""

import json

import numpy as np
import pytest

from railride.analysis.cases import TrackCase
from railride.cli import main
from railride.design.sweeps import sweep
from railride.vehicle.networks import Networks
from railride.vehicle.parameters import VehicleParameters

INERTER = "parallel(spring(k_2z), damper(c_2z), inerter(b_2z = 2000.0))"
NET = ["--network", f"secondary_vertical={INERTER}"]
CASE = ["--case", "track", "--speed", "120", "--output", "z_front_ddot", "--weighting", "sperling-vertical"]


def test_axis_json_equals_library(capsys):
    assert main(["sweep", "--axis", "b_2z:0:10000:5", *NET, *CASE, "--json"]) == 0
    out, err = capsys.readouterr()
    assert err == ""
    d = json.loads(out)
    p = VehicleParameters().replace(networks=Networks({"secondary_vertical": INERTER}))
    ref = sweep(case=TrackCase("erri-low", 120.0), output="z_front_ddot", weighting="sperling-vertical", params=p,
                constants={"b_2z": np.linspace(0, 10000, 5)})
    # with --axis the weights are not swept: 1, the vehicle as given
    assert d["primary"] == [1.0] and d["secondary"] == [1.0]
    assert d["constants"] == {"b_2z": [0.0, 2500.0, 5000.0, 7500.0, 10000.0]}
    assert d["constant_units"] == {"b_2z": "kg"}
    np.testing.assert_allclose(d["rms"], ref.rms, rtol=1e-15)
    assert d["optimum"]["b_2z"] == ref.optimum["b_2z"] and d["evaluations"] == 5


def test_axis_with_a_weight_is_a_map(capsys):
    assert main(["sweep", "--primary", "0.5,1", "--axis", "b_2z:0,4000", *NET, *CASE, "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert np.shape(d["rms"]) == (2, 1, 2) and d["secondary"] == [1.0]


def test_axis_text_names_the_vehicle_as_given(capsys):
    assert main(["sweep", "--axis", "b_2z:0:4000:3", *NET, *CASE]) == 0
    text = capsys.readouterr().out
    assert "3 b_2z [kg]" in text and "b_2z 2000 kg" in text and "vehicle as given" in text


@pytest.mark.parametrize("axis, word", [("b_9:0:1:3", "b_9"), ("b_2z:5:1:3", "LO < HI"), ("b_2z:0:1:1", "N >= 2"),
                                        ("b_2z:0:inf:3", "finite"), ("b_2z:nan:1:3", "finite"),
                                        ("b_2z:-1,2", ">= 0"), ("b_2z", "NAME:LO:HI:N"),
                                        ("primary:0:3:4", "--primary")])
def test_bad_axis_one_line_exit_2_no_file(tmp_path, capsys, axis, word):
    out = tmp_path / "line.png"
    assert main(["sweep", "--axis", axis, *NET, "--out", str(out)]) == 2
    o, err = capsys.readouterr()
    assert o == "" and err.count("\n") == 1 and word in err and "Traceback" not in err
    assert not out.exists()


def test_constant_of_no_network_and_a_repeated_axis(capsys):
    assert main(["sweep", "--axis", "b_2z:0:1:3"]) == 2                      # the default vehicle names none
    assert "not a named constant" in capsys.readouterr().err
    assert main(["sweep", "--axis", "b_2z:0:1:3", "--axis", "b_2z:0:2:3", *NET]) == 2
    assert "twice" in capsys.readouterr().err


def test_out_draws_one_axis_and_refuses_two(tmp_path, capsys):
    line = tmp_path / "line.png"
    assert main(["sweep", "--axis", "b_2z:0:8000:3", *NET, "--out", str(line)]) == 0
    assert line.stat().st_size > 0
    capsys.readouterr()
    two = tmp_path / "two.png"
    assert main(["sweep", "--primary", "0:3:3", "--axis", "b_2z:0:8000:3", *NET, "--out", str(two)]) == 2
    assert "one axis" in capsys.readouterr().err and not two.exists()

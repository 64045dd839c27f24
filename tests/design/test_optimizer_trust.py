"""Optimizer bounds and warnings an engineer can trust; sweep/optimize names and maps."""

import json
import math

import numpy as np
import pytest

from railride._errors import OptimizationError
from railride.cli import main
from railride.design.damper_problem import DamperProblem
from railride.design.optimization import optimize_dampers
from railride.design.sweeps import SweepResult
from railride.vehicle.parameters import VehicleParameters

FAST = dict(popsize=6, maxiter=15, grid_points=5)
CLI_FAST = ["--popsize", "6", "--maxiter", "15", "--grid", "5"]
K1X = VehicleParameters().k_1x          # 340 000 N/m, Table 2
K2X = VehicleParameters().k_2x          # 1 000 000 N/m


def test_min_stiffness_raises_the_lower_bound_and_is_respected():
    p = DamperProblem(min_stiffness={"k_1x": 1.0e6, "k_2x": 5.0e5})
    # lower bound of each stage weight = limit / Table 2 stiffness (hand division)
    assert p.bounds[0, 0] == pytest.approx(1.0e6 / 340000.0, rel=1e-15)
    assert p.bounds[1, 0] == pytest.approx(0.5, rel=1e-15)
    r = optimize_dampers(p, **FAST)
    assert r.optimum["primary"] * K1X >= 1.0e6 * (1 - 1e-12)
    assert r.optimum["secondary"] * K2X >= 5.0e5 * (1 - 1e-12)
    assert r.min_stiffness == {"k_1x": 1.0e6, "k_2x": 5.0e5}


def test_min_stiffness_coefficient_variables():
    p = DamperProblem(variables="coefficients", min_stiffness={"k_1x": 170000.0})
    assert p.bounds[0, 0] == pytest.approx(0.5) and p.bounds[1, 0] == 0.0      # only k_1x's weight moves


@pytest.mark.parametrize("bad, field", [({"c_1x": 1.0}, "c_1x"), ({"k_1x": -1.0}, "k_1x"),
                                        ({"k_1x": 3 * 340000.0}, "k_1x"), ({"k_1x": "x"}, "k_1x")])
def test_min_stiffness_bad_input(bad, field):
    with pytest.raises(OptimizationError, match=field):
        DamperProblem(min_stiffness=bad)                    # default bounds 0:3; 3 x k_1x is the top


def test_min_stiffness_does_not_change_the_callers_bounds():
    b = np.array([[0.0, 3.0], [0.0, 3.0]])
    DamperProblem(bounds=b, min_stiffness={"k_1x": 340000.0})
    assert b[0, 0] == 0.0


def test_warning_for_an_optimum_on_a_bound():
    r = optimize_dampers(bounds="0:3,0:0.5", **FAST)
    assert "secondary" in r.at_bound and r.optimum["secondary"] == pytest.approx(0.5)
    assert any("upper bound of secondary (0.5)" in w for w in r.warnings)


def test_warning_for_an_active_minimum_stiffness():
    r = optimize_dampers(min_stiffness={"k_1x": 2.0 * 340000.0 * 1.4}, **FAST)   # above the free optimum ~1.46
    assert "primary" in r.at_bound
    assert any("set by the minimum k_1x" in w for w in r.warnings)


def test_warning_for_an_insignificant_gain():
    # a box of +-1 % around the vehicle as given cannot gain more than ~1 % of the RMS
    r = optimize_dampers(bounds="0.995:1.005", **FAST)
    assert r.gain_pct is not None and 0 <= r.gain_pct < 1.0
    assert any("below the 1 % significance threshold" in w for w in r.warnings)
    # the gain is 100 (1 - optimum / as given) on the objective RMS (hand formula on reported numbers)
    assert r.gain_pct == pytest.approx(100 * (1 - r.objective["value"] / r.baseline["as_given"]["objective"]))
    r2 = optimize_dampers(bounds="0.995:1.005", significance_pct=r.gain_pct / 2, **FAST)
    assert not any("significance" in w for w in r2.warnings)


def test_no_significance_warning_for_a_real_gain():
    r = optimize_dampers(**FAST)                      # ~7 % gain on the paper's sine case
    assert r.gain_pct > 5 and not any("significance" in w for w in r.warnings)


def test_warning_for_zero_primary_longitudinal_stiffness():
    r = optimize_dampers(params=VehicleParameters().replace(k_1x=0.0), **FAST)   # a vehicle without k_1x
    assert any("no longitudinal guidance" in w for w in r.warnings)
    r = optimize_dampers(**FAST)
    assert r.optimum["primary"] > 0 and not any("guidance" in w for w in r.warnings)


def test_significance_bad_input():
    with pytest.raises(OptimizationError, match="significance_pct"):
        optimize_dampers(significance_pct=0.0, **FAST)


def test_baseline_as_given_is_the_one_key():
    d = optimize_dampers(**FAST).to_dict()
    assert set(d["baseline"]) == {"as_given", "no_longitudinal"}
    assert d["baseline"]["as_given"]["weights"] == {"primary": 1.0, "secondary": 1.0}


def test_index_keys_follow_the_objective():
    d = optimize_dampers(**FAST).to_dict()                                  # pitch: paper pitch index
    assert d["paper_pitch_index"] == pytest.approx(4.42 * d["objective"]["value"] ** 0.3)
    assert "sperling_wz" not in d and "ride_index" not in json.dumps(d)
    d = optimize_dampers(objective="pitch-We", **FAST).to_dict()            # We-weighted: RMS only
    text = json.dumps(d)
    assert "ride_index" not in text and "sperling_wz" not in text and "paper_pitch_index" not in text
    d = optimize_dampers(objective="floor-sperling", **FAST).to_dict()      # Sperling-weighted floor
    assert d["sperling_wz"] == pytest.approx(4.42 * d["objective"]["value"] ** 0.3)
    assert d["baseline"]["as_given"]["sperling_wz"] == pytest.approx(
        4.42 * d["baseline"]["as_given"]["objective"] ** 0.3, rel=1e-12)
    assert "ride_index" not in json.dumps(d) and "paper_pitch_index" not in d


def test_cli_min_stiffness_damper_force_and_warnings(capsys):
    assert main(["optimize", *CLI_FAST, "--min-k1x", "1e6", "--max-damper-force", "2000"]) == 0
    out = capsys.readouterr().out
    assert "k_1x >= 1e+06 N/m" in out and "damper-force <= 2000 N" in out
    assert "WARNING: The optimum lies on the lower bound of primary" in out
    assert "vehicle as given" in out and "Table 2" not in out
    assert main(["optimize", *CLI_FAST, "--min-k1x", "1e6", "--max-damper-force", "2000", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["optimum"]["primary"] * K1X >= 1e6 * (1 - 1e-12)
    assert [c["name"] for c in d["constraints"]] == ["damper-force"] and d["constraints"][0]["limit"] == 2000
    assert d["constraints"][0]["value"] <= 2000 * (1 + 1e-9)
    assert d["warnings"] and all(isinstance(w, str) for w in d["warnings"])


def test_cli_min_stiffness_out_of_range_is_one_line(capsys):
    assert main(["optimize", *CLI_FAST, "--min-k1x", "1e9"]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and "k_1x" in err


def test_cli_pitch_we_text_has_no_index(capsys):
    assert main(["optimize", *CLI_FAST, "--objective", "pitch-We"]) == 0
    out = capsys.readouterr().out
    assert "ride index" not in out and "W_z" not in out and "pitch index" not in out


def test_sweep_json_keys_by_output(capsys):
    assert main(["sweep", "--primary", "0,1", "--secondary", "0,1", "--output", "z_front_ddot",
                 "--weighting", "Wb", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert not {"ride_index", "sperling_wz", "paper_pitch_index"} & (set(d) | set(d["optimum"]))
    assert main(["sweep", "--primary", "0,1", "--secondary", "0,1", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    np.testing.assert_allclose(d["paper_pitch_index"], 4.42 * np.asarray(d["rms"]) ** 0.3, rtol=1e-12)


def _flat_sweep(span):
    p = s = np.linspace(0.0, 3.0, 4)
    rms = 0.01 * (1 + span * np.add.outer(p, s) / 6.0)        # max / min - 1 = span
    return SweepResult(p, s, rms, 4.42 * rms ** 0.3, "theta_c_ddot", None, {"case": "sine"}, "rad/s^2")


def test_sweep_plot_flat_map_is_one_colour_and_says_so():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ax = _flat_sweep(0.002).plot(significance_pct=1.0)      # 0.2 % over the map, below a 1 % step
    assert "whole map within 0.20 %" in ax.get_title()
    plt.close(ax.figure)
    ax = _flat_sweep(0.05).plot(significance_pct=1.0)       # 5 %: contours
    assert "contours every 1 %" in ax.get_title()
    # the optimum (lowest rms at weights 0, 0: a grid corner) lies strictly inside the axes
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    assert x0 < 0.0 < x1 and y0 < 0.0 < y1
    assert ax.get_legend() is not None
    plt.close(ax.figure)


def test_optimization_plot_uses_the_significance_map():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    r = optimize_dampers(**FAST)
    ax = r.plot()
    import re

    # the contour step is a whole multiple of the 1 % threshold (at most 12 bands), or the map is flat
    m = re.search(r"contours every (\d+(?:\.\d+)?) %", ax.get_title())
    assert (m and float(m.group(1)) == round(float(m.group(1))) >= 1) or "whole map within" in ax.get_title()
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    assert x0 < r.optimum["secondary"] < x1 and y0 < r.optimum["primary"] < y1
    assert "paper pitch index" in " ".join(t.get_text() for t in ax.get_legend().get_texts())
    plt.close(ax.figure)
    assert not math.isnan(r.gain_pct)


@pytest.mark.parametrize("argv", [["optimize", "--significance", "0", "--maxiter", "2", "--grid", "0"],
                                  ["sweep", "--significance", "-1", "--primary", "0,1", "--secondary", "0,1"]])
def test_cli_bad_significance_is_one_line(capsys, argv):
    assert main(argv) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and "significance" in err

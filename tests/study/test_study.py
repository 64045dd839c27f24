"""Study files: loading, validation, and the evaluation of named designs."""

import math
from pathlib import Path

import pytest

import railride as rr
from railride._errors import ParameterError
from railride.analysis.random_response import track_response_rms
from railride.comfort.naming import comfort_indices

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def test_example_study_loads_with_its_vehicle_and_designs():
    s = rr.load_study(EXAMPLES / "study.toml")
    assert [d.name for d in s.designs] == ["baseline", "soft-primary"]
    assert s.vehicle.m_c == 45000.0 and s.vehicle.l_c == 9.5          # from coach45.toml
    assert s.vehicle.k_1x == rr.VehicleParameters().k_1x               # absent -> Table 2
    p = s.design_parameters()["soft-primary"]
    assert p.k_1z == 4.0e5 and p.m_c == 45000.0
    assert s.case.tracks == ("erri-high",) and s.case.speeds_kmh == (200.0,)
    assert not s.is_paper_vehicle and not s.includes_reproduction
    assert s.vehicle_source.endswith("coach45.toml")


def _write(tmp_path, text, name="s.toml"):
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


@pytest.mark.parametrize("text, match", [
    ('[[design]]\nname = "a"\n[[design]]\nname = "a"\n', "used twice"),
    ('[[design]]\nname = "a"\nweights = { tertiary = 1 }\n', "unknown weight 'tertiary'"),
    ('[[design]]\nname = "a"\noverrides = { m_x = 1 }\n', "unknown parameter 'm_x'"),
    ('[case]\nspeeds_kmh = [-5]\n', "speeds_kmh"),
    ('[case]\nweightings = ["Wz"]\n', "unknown weighting 'Wz'"),
    ('[case]\ncolour = 1\n', "unknown key 'colour'"),
    ('[vehicle]\nfile = "nope.toml"\n', "nope.toml"),
    ('[optimization]\nobjective = "speed"\n', "objective"),
    ('[active]\nlayouts = ["roof"]\n', "unknown layout 'roof'"),
    ('title = 3\n', "title"),
    ('titel = "x"\n', "unknown key 'titel'"),
])
def test_bad_study_files_name_the_key(tmp_path, text, match):
    with pytest.raises(ParameterError, match=match):
        rr.load_study(_write(tmp_path, text))


def test_study_file_not_toml_or_not_utf8(tmp_path):
    with pytest.raises(ParameterError, match="not valid TOML"):
        rr.load_study(_write(tmp_path, "title = \n"))
    p = tmp_path / "latin.toml"
    p.write_bytes('title = "Wagen für 45 t"\n'.encode("latin-1"))
    with pytest.raises(ParameterError, match="not UTF-8"):
        rr.load_study(p)


def test_comfort_indices_use_honest_names():
    # Eq. (1) is Sperling's W_z only after a Sperling weighting on m/s^2; on the
    # unweighted pitch it is the paper's own index; ISO weightings give a band.
    a = 0.05
    assert comfort_indices(a, "z_front_ddot", "sperling-vertical", "m/s^2") == \
        {"sperling_wz": pytest.approx(4.42 * a ** 0.3, rel=1e-14)}
    assert comfort_indices(a, "theta_c_ddot", None, "rad/s^2") == \
        {"paper_pitch_index": pytest.approx(4.42 * a ** 0.3, rel=1e-14)}
    assert comfort_indices(0.1, "z_front_ddot", "Wb", "m/s^2") == {"iso2631_comfort": "not uncomfortable"}
    assert comfort_indices(a, "theta_c_ddot", "We", "rad/s^2") == {}
    assert comfort_indices(a, "z_front_ddot", None, "m/s^2") == {}
    assert comfort_indices(a, "theta_c_ddot", "sperling-vertical", "rad/s^2") == {}   # not translational


def test_evaluate_study_numbers_agree_with_the_covariance_engine(tmp_path):
    # Each design's RMS (frequency integration) against the independent Lyapunov
    # covariance method on a vehicle rebuilt by hand from the overrides; the two
    # engines agree to 2e-4 (the frequency engine's ripple/tail tolerance).
    s = rr.load_study(_write(tmp_path, """
title = "two designs"
[vehicle]
m_c = 42000.0
[[design]]
name = "ref"
[[design]]
name = "stiff-secondary"
overrides = { k_2z = 1.5e6 }
weights = { secondary = 0.5 }
[case]
tracks = ["erri-low"]
speeds_kmh = [160.0]
points = ["z_front_ddot"]
weightings = ["sperling-vertical"]
pitch = true
"""))
    r = rr.evaluate_study(s)
    by_hand = rr.VehicleParameters(m_c=42000.0, k_2z=1.5e6).scaled(secondary=0.5)
    want = track_response_rms(rr.HalfVehicle(by_hand), "z_front_ddot", "erri-low", 160.0,
                              weighting="sperling-vertical", method="covariance")
    v = r.value("stiff-secondary", "z_front_ddot", "sperling-vertical")
    assert v.rms == pytest.approx(want, rel=2e-4)
    assert v.indices["sperling_wz"] == pytest.approx(4.42 * v.rms ** 0.3, rel=1e-14)
    pitch = r.value("ref", "theta_c_ddot", None)
    assert set(pitch.indices) == {"paper_pitch_index"}
    assert r.value("ref", "theta_c_ddot", "We").indices == {}
    comp = [c for c in r.comparisons if c.key[2] == "z_front_ddot"][0]
    ref = r.value("ref", "z_front_ddot", "sperling-vertical").rms
    assert comp.change_pct == pytest.approx(100 * (v.rms / ref - 1), rel=1e-12)
    assert comp.significant == (abs(comp.change_pct) >= 1.0)
    d = r.to_dict()
    assert d["study"]["vehicle_source"].startswith("inline")
    assert {c["design"] for c in d["comfort"]} == {"ref", "stiff-secondary"}
    assert not any("ride_index" in c for c in d["comfort"])


def test_insignificant_difference_is_flagged():
    # Table 2 with and without longitudinal elements: the floor Sperling RMS
    # differs by less than 1 % on erri-low at 120 km/h (0.2 %, see docs).
    s = rr.Study.quick()
    s = rr.Study(s.title, s.vehicle, s.vehicle_source, s.designs, s.case)
    r = rr.evaluate_study(s, parts=("comfort",))          # the comparisons come from the comfort values
    front = [c for c in r.comparisons if c.key[2:] == ("z_front_ddot", "sperling-vertical")][0]
    assert abs(front.change_pct) < 1.0 and not front.significant
    assert math.isfinite(front.rms)


def test_flexible_body_study_against_the_covariance_engine():
    # the centre floor with a 9 Hz, 2 % bending mode, rigid and flexible, against
    # the Lyapunov covariance method on the same models (frequency engine tolerance 2e-4)
    from railride.vehicle.car_body import CarBody

    v = rr.VehicleParameters().replace(car_body=CarBody([9.0], 0.02))
    s = rr.Study("flex", v, "test", (rr.Design("as given"),),
                 rr.Case(points=("z_centre_ddot",), speeds_kmh=(120.0,)))
    r = rr.evaluate_study(s, parts=("comfort", "flexibility"))
    f = r.flexibility["as given"]
    i = int(abs(f.xi_m).argmin())
    assert f.xi_m[i] == 0.0
    flex = track_response_rms(rr.HalfVehicle(v), "z_centre_ddot", "erri-low", 120.0,
                              weighting="sperling-vertical", method="covariance")
    rigid = track_response_rms(rr.HalfVehicle(rr.VehicleParameters()), "z_centre_ddot", "erri-low", 120.0,
                               weighting="sperling-vertical", method="covariance")
    assert f.rms_flexible[i] == pytest.approx(flex, rel=2e-4)
    assert f.rms_rigid[i] == pytest.approx(rigid, rel=2e-4)
    assert f.rms_flexible[i] > 1.1 * f.rms_rigid[i]          # the 9 Hz mode sits where Sperling peaks
    assert r.flexibility and not r.active


def _one_point(vehicle, source, **kw):
    return rr.Study("paper part", vehicle, source, (rr.Design("as given"),),
                    rr.Case(points=("z_front_ddot",), speeds_kmh=(120.0,)), **kw)


@pytest.fixture(scope="module")
def table2_paper():
    """The paper part of the Table 2 study, evaluated once (two tests read it; ~1.5 s)."""
    return rr.evaluate_study(_one_point(rr.VehicleParameters(), "Table 2"), parts=("paper",))


def test_paper_part_is_the_library_reproduction_of_the_study_vehicle(table2_paper):
    # the "paper" part holds what the paper layer computes for the study's vehicle
    # (plumbing: the same calls as `railride reproduce` and `railride audit`)
    from railride.paper.equation_audit import audit
    from railride.paper.reproduction import reproduce

    r = table2_paper
    p = r.paper
    assert isinstance(p, rr.study.PaperReproduction)
    assert p.reproduction.settings["formulation"] == "lagrange"
    assert p.printed.settings["formulation"] == "paper"
    v = rr.VehicleParameters()
    assert p.reproduction.to_dict() == reproduce(v).to_dict()
    assert p.printed.to_dict() == reproduce(v, formulation="paper", time_domain=False).to_dict()
    assert p.audit.to_dict() == audit(v).to_dict()
    # the printed equations are steady state only: no maxima from rest
    assert p.printed.table4["theta_c_ddot_amplitude"]["with"]["model_max_from_rest"] is None
    assert p.reproduction.table4["theta_c_ddot_amplitude"]["with"]["model_max_from_rest"] is not None
    assert r.to_dict()["paper"]["reproduction"] == p.reproduction.to_dict()
    assert "Paper reproduction" in str(p)


def test_paper_part_only_when_the_study_includes_the_reproduction(table2_paper):
    other = rr.VehicleParameters().replace(m_c=41750.0)
    assert rr.evaluate_study(_one_point(other, "inline"), parts=("paper",)).paper is None
    assert rr.evaluate_study(_one_point(rr.VehicleParameters(), "Table 2", reproduce_paper=False),
                             parts=("paper",)).paper is None
    assert rr.evaluate_study(_one_point(rr.VehicleParameters(), "Table 2"), parts=("comfort",)).paper is None
    asked = rr.evaluate_study(_one_point(other, "inline", reproduce_paper=True), parts=("paper",)).paper
    table2 = table2_paper.paper
    # computed for the study's own (heavier) vehicle: its body modes are lower than Table 2's
    f = lambda p: [r["lagrange_hz"] for r in p.audit.effects["mode_comparison"]]  # noqa: E731
    assert min(f(asked)) < min(f(table2))

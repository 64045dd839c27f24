"""CLI: model, modes, audit; --json and error handling."""

import json

import pytest

from railride.cli import main


def run(capsys, *argv):
    rc = main(list(argv))
    out, err = capsys.readouterr()
    return rc, out, err


def test_modes_json_single_object(capsys):
    rc, out, err = run(capsys, "modes", "--json")
    assert rc == 0 and err == ""
    data = json.loads(out)
    assert set(data) >= {"modes"}
    assert all({"frequency_hz", "damping_ratio", "dominant_dof"} <= set(m) for m in data["modes"])
    f = [m["frequency_hz"] for m in data["modes"] if m["kind"] == "oscillatory"]
    assert f == sorted(f) and len(f) == 5
    real = [m for m in data["modes"] if m["kind"] == "real"]
    # overdamped roots carry a time constant, not a frequency and "zeta 1"
    assert real and all(m["frequency_hz"] is None and m["damping_ratio"] is None
                        and m["time_constant_s"] > 0 for m in real)
    assert all(m["label"] == " = ".join(m["dominant_dofs"]) for m in data["modes"])


def test_modes_zero_weights_json(capsys):
    rc, out, _ = run(capsys, "modes", "--primary", "0", "--secondary", "0", "--json")
    data = json.loads(out)
    rigid = [m for m in data["modes"] if m["kind"] == "rigid-body"]
    assert len(rigid) == 3 and all(m["frequency_hz"] == 0 for m in rigid)


def test_modes_table_text(capsys):
    rc, out, _ = run(capsys, "modes", "--formulation", "paper")
    assert rc == 0 and "theta_c" in out and "Hz" in out


def test_model_json_matrices(capsys, tmp_path):
    v = tmp_path / "v.toml"
    v.write_text("k_2z = 1000000.0\n")
    rc, out, _ = run(capsys, "model", "--vehicle", str(v), "--secondary", "2", "--json")
    d = json.loads(out)
    assert d["dofs"][:3] == ["z_c", "x_c", "theta_c"]
    assert len(d["K"]) == 9 and len(d["K_u"][0]) == 8
    assert d["K"][0][0] == pytest.approx(2e6)              # 2 k_2z from the file
    assert d["K"][1][1] == pytest.approx(2 * 2 * 1e6)      # 2 k_2x weighted by 2
    assert d["formulation"] == "lagrange"


def test_audit_json(capsys):
    rc, out, _ = run(capsys, "audit", "--json")
    d = json.loads(out)
    eqs = sorted({t["equation"] for t in d["term_differences"]})
    assert eqs == ["10", "7"]
    assert d["effects"]["lagrange_K_symmetric"] and not d["effects"]["paper_K_symmetric"]
    text = json.dumps(d["inconsistencies"])
    for needle in ("1.281", "1.21", "10 MN/m", "2 pi Hz"):
        assert needle in text


@pytest.mark.parametrize("argv,needle", [
    (["modes", "--primary", "-1"], "weight primary"),
    (["modes", "--secondary", "nan"], "--secondary: expected a finite number"),
    (["modes", "--vehicle", "/no/such.toml"], "cannot be read"),
    (["model", "--formulation", "newton", "--json"], "invalid choice"),
    (["modes", "--k2x", "x"], "--k2x"),
])
def test_cli_errors_one_line_exit_2(capsys, argv, needle):
    with pytest.raises(SystemExit) if "invalid choice" in needle or "--k2x" == needle or "finite" in needle else _nullctx() as exc:
        rc = main(argv)
    out, err = capsys.readouterr()
    code = exc.value.code if exc is not None and hasattr(exc, "value") else rc
    assert code == 2
    assert needle in err and err.count("\n") == 1 and "Traceback" not in err
    assert out == ""


def test_bad_vehicle_file_exit_2(capsys, tmp_path):
    v = tmp_path / "v.toml"
    v.write_text("m_c = -1\n")
    rc, out, err = run(capsys, "modes", "--vehicle", str(v), "--json")
    assert rc == 2 and out == "" and "m_c" in err and err.count("\n") == 1


class _nullctx:
    def __enter__(self):
        return None

    def __exit__(self, *a):
        return False


def test_model_save_vehicle_roundtrip(capsys, tmp_path):
    out = tmp_path / "scaled.toml"
    rc = main(["model", "--primary", "1.2", "--out", str(out), "--json"])
    capsys.readouterr()
    from railride.vehicle.parameters import VehicleParameters

    assert rc == 0 and VehicleParameters.from_toml(out).c_1x == pytest.approx(12000.0)
    rc, o, _ = run(capsys, "modes", "--vehicle", str(out), "--json")
    assert rc == 0 and json.loads(o)["modes"]


@pytest.mark.parametrize("argv, header", [
    ([], "Modes of the 9-DOF half-vehicle"),
    (["--bending", "9,20"], "Modes of the 11-DOF half-vehicle (9 DOFs of car body and bogies + 2 bending modes)"),
    # a network's internal nodes were counted as bending modes
    (["--network", "secondary_vertical=series(spring(k_2z), damper(c_2z))"],
     "Modes of the 11-DOF half-vehicle (9 DOFs of car body and bogies + 2 internal network coordinates)"),
    (["--bending", "9", "--network", "secondary_vertical=series(spring(k_2z), damper(c_2z))"],
     "Modes of the 12-DOF half-vehicle (9 DOFs of car body and bogies + 1 bending mode + 2 internal network "
     "coordinates)"),
])
def test_modes_header_counts_bending_modes_and_network_nodes_apart(capsys, argv, header):
    rc, out, _ = run(capsys, "modes", *argv)
    assert rc == 0 and out.splitlines()[0].startswith(header + " (formulation"), out.splitlines()[0]

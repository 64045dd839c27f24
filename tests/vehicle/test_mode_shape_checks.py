"""Mode-shape tables: the normalisation they must have, what can be checked of it, modal_mass_kg.

Reference shapes: the closed-form free-free beam (Blevins 1979) of the body's
default length, sampled and scaled here by hand to unit modal mass
(divided by sqrt(m_c): the integral of phi^2 over s/L is 1, so the modal mass
of phi/sqrt(m_c) on a uniform body of m_c is 1 kg * (1/sqrt(kg))^2 = 1).
"""

from __future__ import annotations

import json
import math
import warnings

import numpy as np
import pytest

from railride.analysis.random_response import track_response_rms
from railride.cli import main
from railride.vehicle.car_body import CarBody, beam_shape, read_mode_shapes
from railride.vehicle.model import HalfVehicle
from railride.vehicle.parameters import VehicleParameters

P0 = VehicleParameters()
L0 = math.sqrt(12 * P0.I_c / P0.m_c)


def _csv(path, scale=(1.0,), modal_row=None, extra=None):
    xi = np.linspace(-L0 / 2, L0 / 2, 101)
    s = (xi + L0 / 2) / L0
    cols = [scale[k] * beam_shape(k + 1, s) / math.sqrt(P0.m_c) for k in range(len(scale))]
    if extra is not None:
        cols = [c + extra(xi) for c in cols]
    lines = ["xi [m]," + ",".join(f"mode_{k + 1}" for k in range(len(scale)))]
    if modal_row is not None:
        lines.append("modal_mass_kg," + ",".join(repr(float(m)) for m in modal_row))
    lines += [",".join(repr(float(v)) for v in row) for row in np.column_stack([xi, *cols])]
    path.write_text("\n".join(lines) + "\n")
    return path


def _vehicle(table):
    return P0.replace(car_body=CarBody([9.0] * table.n_modes if table.n_modes == 1 else [9.0, 24.8],
                                       mode_shapes=table))


def test_unit_modal_mass_beam_table_passes_silently(tmp_path):
    t = read_mode_shapes(_csv(tmp_path / "b.csv", (1.0, 1.0)))
    assert t.normalisation_notes(P0.m_c) == []
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        _vehicle(t)


def test_unnormalised_table_is_warned(tmp_path):
    # shapes normalised to a unit maximum instead (end value 2/sqrt(m_c) -> 1): modal mass m_c/4 = 1e4
    t = read_mode_shapes(_csv(tmp_path / "u.csv", (math.sqrt(P0.m_c) / 2,)))
    notes = t.normalisation_notes(P0.m_c)
    assert len(notes) == 1 and "looks unnormalised" in notes[0] and "modal mass of 1e+04" in notes[0]
    with pytest.warns(UserWarning, match="mode column 1 looks unnormalised"):
        _vehicle(t)


def test_rigid_content_is_warned(tmp_path):
    # a heave offset of half the shape's RMS (1/sqrt(m_c)): correlation with 1 about 0.45
    t = read_mode_shapes(_csv(tmp_path / "h.csv", (1.0,), extra=lambda xi: 0.5 / math.sqrt(P0.m_c)))
    assert any("not orthogonal to the rigid heave" in n for n in t.normalisation_notes(P0.m_c))
    t = read_mode_shapes(_csv(tmp_path / "p.csv", (1.0,), extra=lambda xi: xi / L0 / math.sqrt(P0.m_c)))
    assert any("not orthogonal to the rigid pitch" in n for n in t.normalisation_notes(P0.m_c))


def test_modal_mass_row_scales_to_unit_modal_mass(tmp_path):
    unit = read_mode_shapes(_csv(tmp_path / "unit.csv", (1.0,)))
    # the same shapes with a unit maximum and the FE modal mass that goes with it, m_c / 4 (by hand:
    # (m_c / L) * integral of (phi/2)^2 over L = m_c / 4)
    fe = read_mode_shapes(_csv(tmp_path / "fe.csv", (math.sqrt(P0.m_c) / 2,), modal_row=[P0.m_c / 4]))
    np.testing.assert_allclose(np.array(fe.values), np.array(unit.values), rtol=1e-12, atol=0)
    assert fe.normalisation_notes(P0.m_c) == []
    a = track_response_rms(HalfVehicle(_vehicle(unit)), "z_centre_ddot", "erri-low", 120.0)
    b = track_response_rms(HalfVehicle(_vehicle(fe)), "z_centre_ddot", "erri-low", 120.0)
    assert b == pytest.approx(a, rel=1e-9)


def test_modal_mass_row_refused_when_wrong(tmp_path):
    with pytest.raises(ValueError, match="modal_mass_kg: expected one modal mass per mode column \\(2\\), got 1"):
        read_mode_shapes(_csv(tmp_path / "a.csv", (1.0, 1.0), modal_row=[1.0]))
    with pytest.raises(ValueError, match="modal_mass_kg: expected finite masses > 0 kg"):
        read_mode_shapes(_csv(tmp_path / "b.csv", (1.0,), modal_row=[-3.0]))


@pytest.mark.slow                                  # the ride of the unnormalised table's body: ~3 s
def test_cli_prints_the_warning_once(tmp_path, capsys):
    path = _csv(tmp_path / "u.csv", (math.sqrt(P0.m_c) / 2,))
    rc = main(["ride", "--track", "erri-low", "--speed", "120", "--output", "z_centre_ddot", "--bending", "9",
               "--mode-shapes", str(path), "--json"])
    out, err = capsys.readouterr()
    assert rc == 0 and json.loads(out)["rms"] > 0
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("railride ride: warning:") and "looks unnormalised" in lines[0]


def test_modal_mass_row_before_or_after_the_header(tmp_path):
    # 1/sqrt(1e4 kg) = 0.01: the scaling by hand
    for text in ("modal_mass_kg,10000\nxi [m],mode\n", "xi [m],mode\nmodal_mass_kg,10000\n"):
        p = tmp_path / "t.csv"
        p.write_text(text + "-12,1\n-4,0\n4,0\n12,1\n")
        assert [row[0] for row in read_mode_shapes(p).values] == [0.01, 0.0, 0.0, 0.01]
    p.write_text("xi [m],mode\nmodal_mass_kg,1\nmodal_mass_kg,2\n-12,1\n-4,0\n4,0\n12,1\n")
    with pytest.raises(ValueError, match="a second modal_mass_kg row"):
        read_mode_shapes(p)

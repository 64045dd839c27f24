"""The PDF report: opens, has its sections, the numbers of the same run, figures."""

import json
import re

import pytest
from pypdf import PdfReader

from railride.cli import main
from railride.paper.reproduction import reproduce
from railride.report.document import REPORT_SECTIONS, build_report
from railride._errors import ParameterError

# build_report is the deprecated paper report: its warning is asserted once below
pytestmark = pytest.mark.filterwarnings("ignore:build_report is deprecated:DeprecationWarning")


@pytest.fixture(scope="module")
def quick_report(tmp_path_factory):
    out = tmp_path_factory.mktemp("rep") / "r.pdf"
    summary = build_report(out, sections=["model", "reproduction", "bode", "conclusions"])
    return out, summary


def _text(path):
    return "\n".join(p.extract_text() for p in PdfReader(str(path)).pages)


@pytest.mark.slow
def test_pdf_opens_with_sections_and_page_numbers(quick_report):
    path, summary = quick_report
    reader = PdfReader(str(path))
    assert len(reader.pages) == summary["pages"] >= 4
    text = _text(path)
    for heading in ("Contents", "The paper's equations: model and audit", "Reproduction of the paper's Tables 4 and 5",
                    "4. Pitch transmissibility", "Conclusions"):
        assert heading in text
    for k in range(1, len(reader.pages) + 1):
        assert f"Page {k}" in reader.pages[k - 1].extract_text()


@pytest.mark.slow
def test_report_numbers_are_those_of_the_run(quick_report):
    path, _ = quick_report
    text = _text(path)
    r = reproduce()  # the same computation, done here independently of the report's copy
    for case in ("without", "with"):
        assert f"{r.table4['ride_index'][case]['model']:.3f}" in text
        assert f"{r.table4['theta_c_ddot_amplitude'][case]['model']:.4f}" in text
    for row in r.table5["primary"]:
        assert f"{row['model']:.3f}" in text
    # the paper's values are printed beside them
    for v in ("1.272", "1.224", "1.098", "1.106"):
        assert v in text


@pytest.mark.slow
def test_report_embeds_vector_figures(quick_report):
    path, summary = quick_report
    reader = PdfReader(str(path))
    fig_pages = [p for p in reader.pages if re.search(r"^Figure \d+\. ", p.extract_text(), re.M)]
    assert summary["figures"] >= 3 and len(fig_pages) >= 2
    for p in fig_pages:
        data = p.get_contents().get_data()
        assert len(data) > 50_000 and b" l\n" in data   # drawn paths, not a raster image


def test_sections_option_and_errors(tmp_path, capsys):
    out = tmp_path / "m.pdf"
    rc = main(["report", "--sections", "modes", "--out", str(out), "--json"])
    d = json.loads(capsys.readouterr().out)
    assert rc == 0 and d["sections"] == ["modes"] and out.exists()
    assert "Modes" in _text(out) and "Reproduction" not in _text(out)
    assert "Design 'as given'" in _text(out) and "Table 2 (1, 1)" not in _text(out)
    bad = tmp_path / "b.pdf"
    rc = main(["report", "--sections", "modes,nonsense", "--out", str(bad)])
    err = capsys.readouterr().err
    assert rc == 2 and "nonsense" in err and err.count("\n") == 1 and not bad.exists()
    assert list(tmp_path.glob(".*tmp")) == []
    with pytest.raises(ParameterError, match="directory"):
        build_report(tmp_path / "no" / "x.pdf", sections=["modes"])


def test_failure_leaves_no_partial_file(tmp_path, monkeypatch):
    import railride.report.document as rep

    def boom(ctx):
        raise RuntimeError("simulated failure")

    monkeypatch.setitem(rep._SECTION_BUILDERS, "modes", boom)
    out = tmp_path / "x.pdf"
    with pytest.raises(RuntimeError):
        build_report(out, sections=["model", "modes"])
    assert not out.exists() and list(tmp_path.iterdir()) == []


def test_all_sections_are_known():
    assert REPORT_SECTIONS[-1] == "conclusions"


@pytest.mark.slow
def test_full_report_all_sections(tmp_path):
    # The main job (README's `make report`): every section, numbers of the same run.
    from railride.vehicle.model import HalfVehicle
    from railride.analysis.random_response import ride_metric

    out = tmp_path / "full.pdf"
    summary = build_report(out)
    assert summary["sections"] == list(REPORT_SECTIONS)
    text = _text(out)
    for heading in ("5. Response to a random track", "6. Damper optimization", "7. Ride over speed",
                    "8. Active suspension", "Conclusions"):
        assert heading in text
    r = ride_metric(HalfVehicle(), "z_front_ddot", "erri-low", 120.0, weighting="sperling-vertical")
    assert f"{r.rms:.5g}" in text and f"{r.ride_index:.3f}" in text
    assert summary["figures"] >= 6


@pytest.mark.slow
def test_report_at_zero_longitudinal_weights(tmp_path):
    # The paper's "weight 0" vehicle: longitudinal actuators cannot be designed (their rigid-body
    # modes are invisible to the cost); the report says so instead of failing.
    from railride.vehicle.parameters import VehicleParameters

    out = tmp_path / "zero.pdf"
    p = VehicleParameters().scaled(primary=0, secondary=0)
    summary = build_report(out, params=p, sections=["modes", "active", "conclusions"])
    text = _text(out)
    assert summary["sections"] == ["modes", "active", "conclusions"]
    assert "rigid-body" in text and "not designed" in text and "skyhook" in text


@pytest.mark.slow
def test_analyses_script_writes_report(tmp_path):
    import subprocess
    import sys
    from pathlib import Path

    script = Path(__file__).resolve().parent.parent / "analyses" / "make_report.py"
    out = tmp_path / "a.pdf"
    r = subprocess.run([sys.executable, str(script), "--sections", "modes", "--out", str(out), "--json"],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["sections"] == ["modes"] and out.exists()


@pytest.mark.filterwarnings("default")
def test_build_report_is_deprecated_and_names_its_replacement(tmp_path):
    out = tmp_path / "d.pdf"
    with pytest.warns(DeprecationWarning, match=r"build_study_report\(Study\.quick\(params\)") as record:
        summary = build_report(out, sections=["modes"])
    assert record[0].filename == __file__            # attributed to the caller (stacklevel 2)
    assert set(summary) == {"path", "sections", "pages", "figures"} and summary["sections"] == ["modes"]
    assert out.exists()

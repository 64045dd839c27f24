"""The paper report's title page carries the study report's provenance block."""

from __future__ import annotations

import pytest

import railride as rr
from railride import __version__
from railride.report.document import build_report
from railride.report.study_report import build_study_report

pypdf = pytest.importorskip("pypdf")
pytestmark = pytest.mark.filterwarnings("ignore:build_report is deprecated:DeprecationWarning")


def _first_page(path):
    return " ".join(pypdf.PdfReader(str(path)).pages[0].extract_text().split())


def _block(text):
    """The provenance lines of a title page, each checked by its label."""
    return {k: k in text for k in ("Vehicle:", "Designs:", "Case:", f"by railride {__version__} (formulation",
                                   f"Versions: railride {__version__}", "sections:")}


def test_paper_report_title_page_has_the_provenance_block(tmp_path):
    out = tmp_path / "paper.pdf"
    build_report(out, params=rr.VehicleParameters().replace(m_c=41750.0), vehicle_name="my-coach.toml",
                 sections=["modes"])
    text = _first_page(out)
    assert all(_block(text).values()), _block(text)
    assert "Vehicle: my-coach.toml" in text
    assert "no longitudinal (0, 0)" in text and "Table 2 (1, 1)" in text            # the designs and weights
    assert "(formulation lagrange" in text
    assert "sperling-vertical" in text and "erri-low at 120 km/h" in text
    assert "sections: modes" in text


def test_study_report_title_page_has_the_same_block(tmp_path):
    s = rr.Study("provenance check", rr.VehicleParameters(), "v.toml",
                 (rr.Design("as given"), rr.Design("soft", {"primary": 0.5})),
                 rr.Case(tracks=("erri-low",), speeds_kmh=(120.0,)))
    out = tmp_path / "study.pdf"
    build_study_report(s, out, sections=["assumptions"])
    text = _first_page(out)
    assert all(_block(text).values()), _block(text)
    assert "Vehicle: v.toml" in text and "(formulation lagrange)" in text
    assert "soft (primary x0.5)" in text                                            # the design's weights

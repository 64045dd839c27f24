"""Shared report fixtures: a report compiled once and inspected by several test files."""

from pathlib import Path

import pytest

import railride as rr
from railride.report.study_report import build_study_report

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


@pytest.fixture(scope="session")
def example_report(tmp_path_factory):
    """The example study's report (examples/study.toml, default sections), built once.

    Returns (study, the build's summary dict, the PDF's path). The tests only read it.
    """
    s = rr.load_study(EXAMPLES / "study.toml")
    out = tmp_path_factory.mktemp("example-report") / "coach.pdf"
    return s, build_study_report(s, out), out

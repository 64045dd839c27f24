"""The report of a user's study: names its designs, states assumptions, no paper unless asked."""

from pathlib import Path

import pytest

import railride as rr
from railride.report.study_report import build_study_report

pypdf = pytest.importorskip("pypdf")
EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def _text(path):
    return "\n".join(page.extract_text() for page in pypdf.PdfReader(str(path)).pages)


@pytest.mark.slow
def test_example_study_report(example_report):
    s, r, out = example_report
    text = _text(out)
    assert "baseline" in text and "soft-primary" in text
    assert "Assumptions and method" in text
    assert "Table 2 (1, 1)" not in text and "Tables 4 and 5" not in text      # no paper reproduction
    assert "reproduction" not in r["sections"]
    # each design's front-floor Sperling W_z, as computed by the study evaluation (its comfort
    # part: the values are the same bits as the full evaluation's, in 2/3 of the time)
    res = rr.evaluate_study(s, parts=("comfort",))
    for name in ("baseline", "soft-primary"):
        wz = res.value(name, "z_front_ddot", "sperling-vertical").indices["sperling_wz"]
        assert f"{wz:.3f}" in text
    assert r["study"]["study"]["vehicle_source"].endswith("coach45.toml")
    assert r["pages"] >= 4 and r["figures"] >= 3


def test_report_sections_refused_by_name(tmp_path):
    s = rr.Study.quick()
    with pytest.raises(rr.ParameterError, match="unknown section 'bode2'"):
        build_study_report(s, tmp_path / "x.pdf", sections=["bode2"])
    assert not (tmp_path / "x.pdf").exists()


def _flexible_active_study():
    from railride.study.spec import ActiveSpec
    from railride.vehicle.car_body import CarBody

    v = rr.VehicleParameters().replace(car_body=CarBody([9.0], 0.02))
    return rr.Study("flexible active", v, "inline", (rr.Design("as given"),),
                    rr.Case(points=("z_centre_ddot",), speeds_kmh=(120.0,)),
                    active=ActiveSpec(layouts=("secondary-vertical",), controllers=("skyhook",)))


def _pdf_words(path):
    from pypdf import PdfReader

    # typeset quotes and minus signs read back as their ASCII forms
    text = " ".join(p.extract_text() for p in PdfReader(str(path)).pages)
    return " ".join(text.replace("\u2019", "'").replace("\u2212", "-").split())


def test_study_active_section_says_the_plants_carry_the_bending_modes(tmp_path):
    from railride.active.plants import actuated_plant

    s = _flexible_active_study()
    # the claim itself: the actuated plant of the flexible body has two more states (one mode)
    # than the rigid body's
    flex = actuated_plant(rr.HalfVehicle(s.vehicle), "secondary-vertical")
    rigid = actuated_plant(rr.HalfVehicle(rr.VehicleParameters()), "secondary-vertical")
    assert flex.nstates == rigid.nstates + 2
    out = build_study_report(s, tmp_path / "flex.pdf", sections=["active"])
    text = _pdf_words(out["path"])
    assert "The actuated plants include the car body's 1 vertical bending mode(s) (9 Hz)" in text
    assert "Active suspension" in text


def _count_progress(study, sections, tmp_path):
    from railride.report.study_report import report_steps

    calls = []
    build_study_report(study, tmp_path / "c.pdf", sections=sections, progress=calls.append)
    return report_steps(study, sections), calls


@pytest.mark.slow
def test_report_steps_is_the_number_of_progress_calls(tmp_path):
    # the flexible study: 1 design + the speed step + 1 skyhook design + 2 sections = 5
    total, calls = _count_progress(_flexible_active_study(), ["flexibility", "active"], tmp_path)
    assert total == len(calls) == 5, calls
    # the paper's vehicle: 2 designs + speed + the paper's reproduction + 2 sections = 6
    total, calls = _count_progress(rr.Study.quick(), ["modes", "reproduction"], tmp_path)
    assert total == len(calls) == 6, calls
    assert "paper" in calls


@pytest.mark.parametrize("sections, message", [
    (["reproduction"], "section 'reproduction' has no content (the study does not reproduce the paper: "
                       "reproduce_paper = false, or a vehicle other than Table 2 without reproduce_paper = true)"),
    (["comfort", "flexibility"], "section 'flexibility' has no content (no design has a flexible car body)"),
])
def test_a_section_without_content_is_refused_before_any_work(tmp_path, sections, message):
    # such a section used to be left out silently: a title page only, "sections []"
    from railride._errors import ParameterError
    from railride.study.spec import Study
    from railride.vehicle.parameters import VehicleParameters

    study = Study.quick(VehicleParameters(m_c=30000.0), vehicle_source="a lighter body")   # not Table 2
    out = tmp_path / "r.pdf"
    with pytest.raises(ParameterError) as exc:
        build_study_report(study, out, sections=sections)
    assert message in str(exc.value) and list(tmp_path.iterdir()) == []
    from railride.report.study_report import report_steps

    with pytest.raises(ParameterError, match="section 'reproduction' has no content"):
        report_steps(study, ["reproduction"])


def test_a_section_a_computed_result_holds_nothing_for_is_refused(tmp_path):
    # a StudyResult is judged by what it holds: a flexible study evaluated for its comfort values only
    # has no flexibility figures (it used to give a title page only)
    from railride._errors import ParameterError
    from railride.report.study_report import report_steps, study_document
    from railride.study.evaluation import evaluate_study
    from railride.study.spec import Study
    from railride.vehicle.car_body import CarBody
    from railride.vehicle.parameters import VehicleParameters

    study = Study.quick(VehicleParameters().replace(car_body=CarBody([9.0])), vehicle_source="flexible")
    res = evaluate_study(study, parts={"comfort"})
    for call in (lambda: build_study_report(res, tmp_path / "r.pdf", sections=["flexibility"]),
                 lambda: report_steps(res, ["flexibility"]), lambda: study_document(res, ["flexibility"])):
        with pytest.raises(ParameterError, match=r"section 'flexibility' has no content \(the result has no "
                                                 r"flexible design's figures\)"):
            call()
    assert list(tmp_path.iterdir()) == []
    assert report_steps(res, ["comfort"]) == 1                  # a section it has is counted, as before

"""The report's pages, looked at: text inside the frame, pages filled, no code or error text, a source
that recompiles.

Word positions come from the PDF itself (pdfplumber). The text frame is the
page less the margins of report/document.py's page setup (2.2 cm left and
right, 2 cm top, 2.2 cm bottom; the footer sits in the bottom margin), with
a tolerance of 1 pt for glyph side bearings (4 pt at the top: pdfplumber
measures a word from its font's ascender, which lies above the line box
Typst sets at the frame's top for a large title).
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

import railride as rr
from railride.report.study_report import build_study_report

pdfplumber = pytest.importorskip("pdfplumber")
EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
CM = 72 / 2.54
#: Left, right, top margins of the page setup, and the footer's band. [pt]
LEFT, RIGHT, TOP, BOTTOM = 2.2 * CM, 2.2 * CM, 2.0 * CM, 2.2 * CM
TOL, TOL_TOP = 1.0, 4.0
#: A page that is not a section's last must carry text or figures over at least this share of its frame height.
MIN_FILL = 0.6

FIVE = """
title = "Five designs at three speeds"

[[design]]
name = "as given"

[[design]]
name = "no longitudinal"
weights = { primary = 0.0, secondary = 0.0 }

[[design]]
name = "c_2x x3"
weights = { c_2x = 3.0 }

[[design]]
name = "soft primary"
overrides = { k_1z = 4.0e5 }

[[design]]
name = "stiff secondary"
overrides = { k_2z = 1.6e6 }

[case]
tracks = ["erri-low"]
speeds_kmh = [80.0, 120.0, 160.0]
points = ["z_front_ddot", "z_centre_ddot", "z_rear_ddot"]
weightings = ["sperling-vertical"]
"""


def _pages(path):
    """Per page: (width, height, words, the lowest y of anything drawn in the frame, footer words)."""
    out = []
    with pdfplumber.open(str(path)) as pdf:
        for page in pdf.pages:
            words = page.extract_words()
            body = [w for w in words if w["top"] < page.height - BOTTOM]
            bottoms = [w["bottom"] for w in body] + [i["bottom"] for i in page.images]
            bottoms += [c["bottom"] for c in page.curves + page.rects + page.lines
                        if c["bottom"] < page.height - BOTTOM]
            out.append((page.width, page.height, body, max(bottoms, default=TOP), page.extract_text() or ""))
    return out


def _check_frame(pages):
    for i, (w, _h, words, _, _) in enumerate(pages, 1):
        for wd in words:
            assert wd["x0"] >= LEFT - TOL and wd["x1"] <= w - RIGHT + TOL, (i, wd["text"], wd["x0"], wd["x1"])
            assert wd["top"] >= TOP - TOL_TOP, (i, wd["text"], wd["top"])


def _check_text(pages):
    text = "\n".join(p[4] for p in pages)
    for bad in ("True", "False", "Traceback", "error:", "None"):
        assert not re.search(rf"\b{re.escape(bad)}\b", text), bad
    assert "\\" not in text                             # no LaTeX (\ddot{...}) or markup escapes
    assert "^2" not in text and "_ddot" not in text     # units and symbols typeset, not code
    return text


def _check_fill(pages):
    """Every page but the last is filled to MIN_FILL of its frame, unless the next page starts a section."""
    for i, (_w, h, _words, low, _) in enumerate(pages[:-1], 1):
        nxt = pages[i][2]
        starts_section = bool(nxt) and re.match(r"^([0-9]+|[A-Z])$", nxt[0]["text"]) is not None
        fill = (low - TOP) / (h - TOP - BOTTOM)
        assert fill >= MIN_FILL or starts_section, (i, round(fill, 2))


def _check(path):
    """The frame, fill and text checks; returns (text, pages): parsing a PDF is most of these tests' time."""
    pages = _pages(path)
    _check_frame(pages)
    _check_fill(pages)
    return _check_text(pages), pages


@pytest.mark.slow
def test_default_report_layout(tmp_path):
    out = tmp_path / "default.pdf"
    r = build_study_report(rr.Study.quick(), out)
    text, pages = _check(out)
    assert r["pages"] == len(pages)
    assert text.index("Executive summary") < text.index("Assumptions and method")
    assert "Table 2" in text.splitlines()[1] or "Table 2" in text[:400]       # the vehicle on the title page


@pytest.mark.slow
def test_example_report_layout_names_the_vehicle_by_file_name(example_report):
    text, _ = _check(example_report[2])
    assert "coach45.toml" in text and str(EXAMPLES) not in text         # never an absolute path


@pytest.mark.slow
def test_five_designs_three_speeds_report_layout_and_source(tmp_path):
    import typst

    f = tmp_path / "five.toml"
    f.write_text(FIVE)
    out, src = tmp_path / "five.pdf", tmp_path / "src"
    res = rr.evaluate_study(rr.load_study(f))
    r = build_study_report(res, out, source_dir=src)
    text, pages = _check(out)
    names = ("as given", "no longitudinal", "c_2x x3", "soft primary", "stiff secondary")
    # the ranking table: at every floor point and speed, the designs by their RMS in the results, lowest first
    flat = " ".join(text.split())
    for speed in (80.0, 120.0, 160.0):
        for point in ("z_front_ddot", "z_centre_ddot", "z_rear_ddot"):
            rms = {n: res.value(n, point, "sperling-vertical", "erri-low", speed).rms for n in names}
            # a wrapped cell reads back with the row's last cells (lead, counts) inside it
            words = " < ".join(sorted(names, key=rms.get)).split()
            gap = r"\s+(?:[0-9.]+ % (?:yes|no)\s+)?"
            assert re.search(gap.join(re.escape(w) for w in words), flat), (speed, point)
    # the editable source recompiles to the same document
    assert (src / "report.typ").is_file() and len(list(src.glob("figure-*.svg"))) == r["figures"]
    again = tmp_path / "again.pdf"
    again.write_bytes(typst.compile(str(src / "report.typ"), root=str(src), ignore_system_fonts=True))
    assert again.read_bytes() == out.read_bytes()
    assert [p[4] for p in _pages(again)] == [p[4] for p in pages]
    assert not list(tmp_path.glob("*.tmp")) and sorted(p.name for p in tmp_path.iterdir()) == \
        ["again.pdf", "five.pdf", "five.toml", "src"]
    assert r["figures"] >= 3 and r["pages"] == len(pages)


def test_prose_typesets_code_notation():
    from railride.report.document import esc, prose

    assert prose("I_c and l_c") == '$I_"c"$ and $l_"c"$'
    assert prose("m/s^2") == "m\\/s²"
    assert prose("W_z = 4.42 a^0.3") == '$W_"z"$ \\= 4.42 $a^(0.3)$'
    assert "\\\\" not in prose("n I_by \\ddot{theta}_b1")
    assert prose("n I_by \\ddot{theta}_b1").endswith('$dot.double(theta)_"b1"$')
    assert esc("a_b") == "a\\_b"


def test_a_failed_compile_leaves_no_file(tmp_path):
    from railride.report.document import Document, write_pdf

    doc = Document("broken")
    doc.add("#unknown-function()")
    out = tmp_path / "x.pdf"
    with pytest.raises(RuntimeError) as info:
        write_pdf(doc, out, "footer")
    from railride import RailrideError

    assert isinstance(info.value, RailrideError)          # the CLI's one line and exit 2, no traceback
    msg = str(info.value)
    assert "\n" not in msg and "x.pdf" in msg and "Typst" in msg
    assert list(tmp_path.iterdir()) == []


def test_cli_source_that_is_a_file_is_refused_before_any_work(tmp_path, capsys):
    from railride.cli import main

    f = tmp_path / "taken"
    f.write_text("x")
    out = tmp_path / "r.pdf"
    assert main(["report", "--out", str(out), "--source", str(f)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--source" in err[0] and "Traceback" not in err[0]
    assert not out.exists() and f.read_text() == "x"


def test_prose_keeps_design_names_as_written():
    from railride.report.document import esc, prose

    t = prose("'c_2x x3' raises the centre floor W_z by 5 %", keep=["c_2x x3"])
    assert t.startswith("'" + esc("c_2x x3") + "'") and '$W_"z"$' in t


def test_meanwhile_runs_while_typst_compiles_and_a_failure_still_leaves_no_file(tmp_path):
    import threading

    from railride.report.document import Document, write_pdf

    seen = []
    doc = Document("fine")
    doc.para("One paragraph.")
    pages = write_pdf(doc, tmp_path / "ok.pdf", "footer",
                      meanwhile=lambda: seen.append({t.name for t in threading.enumerate()}))
    assert pages == 1 and (tmp_path / "ok.pdf").read_bytes().startswith(b"%PDF")
    assert seen and "railride-typst" in seen[0]           # the compiler's thread was running meanwhile
    broken = Document("broken")
    broken.add("#unknown-function()")
    with pytest.raises(RuntimeError, match="Typst"):
        write_pdf(broken, tmp_path / "x.pdf", "footer", meanwhile=lambda: None)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ok.pdf"]
    with pytest.raises(KeyError):                         # an error of meanwhile itself, after the join
        write_pdf(doc, tmp_path / "y.pdf", "footer", meanwhile=lambda: {}["x"])
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ok.pdf"]


def _bars(n, width_in):
    """A figure of ``n`` bars, ``width_in`` wide (module level: a worker process draws it by name)."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(width_in, 2.0))
    ax.bar(range(n), [k * k for k in range(n)])
    ax.set_title(f"{n} bars")
    return fig


def test_figures_drawn_by_the_workers_are_the_serial_bytes_in_the_serial_order():
    """Document.figure builds and renders each figure where the executor runs it: the same SVG bytes and the
    same markup as drawn here, the figures in the order they were added, whichever process drew which."""
    import os

    from railride._executors import executor
    from railride.report.document import TEXT_WIDTH_IN, Document

    if (os.cpu_count() or 1) < 2:
        pytest.skip("needs two CPUs for --workers 2")
    figures = [(3, 3.0), (40, 6.5), (7, 2.5), (12, 4.0)]

    def document(ex):
        doc = Document("figures", executor=ex)
        for k, (n, w) in enumerate(figures):
            doc.para(f"Paragraph {k}.")
            doc.figure(_bars, (n, w), caption=f"Caption {k}.")
        return doc

    here = document(None)
    with executor(workers=2) as ex:
        pooled = document(ex)
        assert any(not isinstance(d, tuple) for _name, d in pooled.figures)     # submitted, not drawn here
        drawn = pooled.rendered_figures()
    assert drawn == here.rendered_figures()
    assert [name for name, _svg in drawn] == [f"figure-0{k}.svg" for k in range(1, 5)]
    assert [svg.count(b"<rect") > 0 for _n, svg in drawn] == [True] * 4
    assert pooled.markup("f") == here.markup("f")
    widths = re.findall(r'image\("(figure-0\d\.svg)", width: ([\d.]+)%\)', here.markup("f"))
    assert widths == [(f"figure-0{k}.svg", f"{min(100.0, 100 * w / TEXT_WIDTH_IN):.1f}")
                      for k, (_n, w) in enumerate(figures, 1)]
    assert here.markup("f").index("Paragraph 1.") < here.markup("f").index("figure-02.svg") \
        < here.markup("f").index("Paragraph 2.")

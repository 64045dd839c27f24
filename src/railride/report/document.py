"""The report's document: Typst markup, its figures, and the one PDF writer.

The report is written as `Typst <https://typst.app>`_ markup and compiled by
the Typst compiler that the ``typst`` package bundles (no system install).
This module knows markup, not railway vehicles: the sections
(:mod:`railride.report.study_report`) build a :class:`Document` from already
computed results, and :func:`write_pdf` compiles it, atomically (a failure
leaves no partial file, and no temporary behind), optionally also writing
the editable source (``report.typ`` and its figures) for an engineer to
recompile (``typst compile report.typ``).

Text that the library wrote in code notation (``theta_c_ddot``, ``K_2x``,
``a^0.3``, ``m/s^2``) goes through :func:`prose`, which typesets symbols,
subscripts and exponents; names chosen by the user (designs, files) go
through :func:`esc`, which only escapes.
"""

from __future__ import annotations

import datetime as _dt
import io
import re
import shutil
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

__all__ = ["Document", "TEXT_WIDTH_IN", "esc", "prose", "write_pdf"]

#: Width of the text frame (A4 less two 2.2 cm margins). [in]
TEXT_WIDTH_IN = (21.0 - 4.4) / 2.54

#: Characters with a meaning in Typst markup (escaped with a backslash).
_SPECIAL = re.compile(r"([\\#*_`$@<>\[\]~/=+\-])")


def esc(text) -> str:
    """Escape plain text for Typst markup (nothing is typeset as maths).

    Parameters
    ----------
    text : object
        Converted with ``str``.

    Returns
    -------
    str

    Examples
    --------
    >>> esc("a_b #1")
    'a\\\\_b \\\\#1'
    """
    return _SPECIAL.sub(r"\\\1", str(text))


def _math_string(s: str) -> str:
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'


_GREEK = {"theta": "theta", "xi": "xi", "omega": "omega", "zeta": "zeta", "lambda": "lambda", "pi": "pi",
          "tau": "tau"}
_SUPER = str.maketrans("0123456789-", "⁰¹²³⁴⁵⁶⁷⁸⁹⁻")


def symbol(name: str, exponent: str | None = None) -> str:
    """Typst maths of a code symbol: ``"k_1x"`` -> ``$k_"1x"$``, ``"theta_c_ddot"`` -> body pitch acceleration.

    Parameters
    ----------
    name : str
        A base of one or two letters or a Greek letter's name, then
        ``_`` and subscripts, optionally ending in ``_dot`` or ``_ddot``.
    exponent : str, optional
        Written as a superscript.

    Returns
    -------
    str
        Inline maths (``$...$``).
    """
    parts = name.split("_")
    base, subs = parts[0], parts[1:]
    deriv = None
    if subs and subs[-1] in ("dot", "ddot"):
        deriv = subs.pop()
    b = _GREEK.get(base, base if len(base) == 1 else _math_string(base))
    if deriv:
        b = f"{'dot' if deriv == 'dot' else 'dot.double'}({b})"
    out = b + (f"_{_math_string(','.join(subs))}" if subs else "")
    if exponent:
        out += f"^({exponent})"
    return f"${out}$"


_LATEX = re.compile(r"\\(ddot|dot|hat|bar|tilde|mathrm|text|operatorname)\{([^{}]*)\}(_[A-Za-z0-9]+)?")
_TOKEN = re.compile(r"(?<![\w])((?:theta|omega|zeta|xi|lambda|[A-Za-z]{1,2})(?:_[A-Za-z0-9]{1,4})+)"
                    r"(?:\^(\(?-?[0-9.]+\)?))?(?![\w])")
_POWER = re.compile(r"(?<![\w.])([0-9]*\.?[0-9]+|[a-z])\^(-?[0-9]*\.?[0-9]+)(?![\w.])")
_UNIT_POWER = re.compile(r"(?<=[a-zA-Z)])\^(-?[0-9]+)(?![\w.])")
_GREEK_WORD = re.compile(r"(?<![\w])(theta|xi|omega|zeta|lambda)(?![\w])")


def prose(text, keep=()) -> str:
    """Typst markup of a sentence the library wrote in code notation.

    Symbols with subscripts become maths (``I_c`` and ``l_c`` are then
    distinct), ``a^0.3`` an exponent, ``m/s^2`` ``m/s²``, Greek names
    Greek letters, LaTeX commands (``\\ddot{theta}``) their symbols, ``->``
    an arrow; the rest is escaped.

    Parameters
    ----------
    text : object
        Converted with ``str``.
    keep : sequence of str
        Names (designs, files) set exactly as written wherever they occur,
        only escaped: a design ``c_2x x3`` keeps its one name everywhere.

    Returns
    -------
    str
    """
    s = str(text)
    kept = sorted({k for k in keep if k}, key=len, reverse=True)
    for i, k in enumerate(kept):
        s = s.replace(k, f"\x00{i}\x00")
    out = _prose(s)
    for i, k in enumerate(kept):
        out = out.replace(f"\x00{i}\x00", esc(k))
    return out


def _prose(s: str) -> str:
    s = _LATEX.sub(lambda m: (m.group(2) + (m.group(3) or "") + ("_" + m.group(1) if m.group(1) in ("dot", "ddot")
                                                                 else "")), s)
    s = re.sub(r"\\([A-Za-z]+)", r"\1", s)            # any other LaTeX command: its name, no backslash
    s = s.replace("->", "→").replace("<=", "≤").replace(">=", "≥").replace("+-", "±")
    s = re.sub(r"(?<=\d)\s?\*\s?(?=\d)", " × ", s)
    s = re.sub(r"\bsqrt\((\w+)\)", r"√\1", s)
    s = re.sub(r"(?<=\d) pi\b", "π", s)
    s = re.sub(r"(?<![\w.])-(?=\d)", "−", s)         # a minus sign, not a hyphen
    out, pos = [], 0
    spans = []
    for m in _TOKEN.finditer(s):
        spans.append((m.start(), m.end(), symbol(m.group(1), (m.group(2) or "").strip("()") or None)))
    for m in _POWER.finditer(s):
        unit = m.group(1).isalpha() and re.fullmatch(r"-?[0-9]+", m.group(2))     # s^2: a unit's power
        if not unit and not any(a <= m.start() < b for a, b, _ in spans):
            spans.append((m.start(), m.end(), f"${m.group(1)}^({m.group(2)})$"))
    spans.sort()
    for a, b, rep in spans:
        if a < pos:
            continue
        out.append(_plain(s[pos:a]))
        out.append(rep)
        pos = b
    out.append(_plain(s[pos:]))
    return "".join(out)


def _plain(s: str) -> str:
    s = _UNIT_POWER.sub(lambda m: m.group(1).translate(_SUPER), s)
    s = _GREEK_WORD.sub(lambda m: {"theta": "θ", "xi": "ξ", "omega": "ω", "zeta": "ζ", "lambda": "λ"}[m.group(1)],
                        s)
    return esc(s)


def num(x, fmt: str = ".4g") -> str:
    """A number for the text: formatted, with a true minus sign; ``None`` -> an en dash.

    Parameters
    ----------
    x : float or None
    fmt : str
        Format specification.

    Returns
    -------
    str
    """
    if x is None:
        return "–"
    t = format(x, fmt)
    if "e" in t:
        m, e = t.split("e")
        t = f"{m} × 10{str(int(e)).translate(_SUPER)}"
    return t.replace("-", "−")


def pct(x, digits: int = 1) -> str:
    """A signed percentage, ``+1.2 %`` (true minus sign, a thin space before %).

    Parameters
    ----------
    x : float or None
    digits : int

    Returns
    -------
    str
    """
    return "–" if x is None else num(x, f"+.{digits}f") + " %"


@dataclass
class Document:
    """Typst markup being built, and its figures.

    Attributes
    ----------
    title : str
        Document title (PDF metadata and running footer).
    parts : list
        Markup, in order: strings, and the places of the figures (whose
        markup is written once the figure's width is known).
    figures : list of tuple
        ``(file name, (SVG bytes, width [in]))``; with an ``executor``,
        ``(file name, future of them)`` until :meth:`rendered_figures`.
    executor : concurrent.futures.Executor, optional
        Draws the figures (:meth:`figure`: the figure built and rendered
        there) while the document is built further (default: each when it
        is added, in this process). The bytes are the same. Its tasks must
        run in processes of their own (matplotlib is not thread-safe).
    """

    title: str
    parts: list = field(default_factory=list)
    figures: list = field(default_factory=list)
    _tables: int = 0
    executor: object = field(default=None, repr=False, compare=False)

    def add(self, markup: str) -> None:
        """Append markup (a paragraph break follows).

        Parameters
        ----------
        markup : str
        """
        self.parts.append(markup + "\n")

    def heading(self, text: str, level: int = 1, outlined: bool = True) -> None:
        """A heading (level 1: a section, in the contents).

        Parameters
        ----------
        text : str
            Markup.
        level : int
        outlined : bool
            Listed in the contents.
        """
        self.add(f"#heading(level: {level}, outlined: {'true' if outlined else 'false'})[{text}]")

    def para(self, markup: str, small: bool = False) -> None:
        """A paragraph of markup.

        Parameters
        ----------
        markup : str
        small : bool
            Set in the note size.
        """
        self.add(f"#note[{markup}]" if small else markup)

    def table(self, header, rows, align=None, caption: str | None = None, notes=(), widths=None) -> None:
        """A table that fits the text frame, breaking across pages with its header repeated.

        Parameters
        ----------
        header : sequence of str
            Column headings (markup; units in brackets).
        rows : sequence of sequence of str
            Cells (markup), one quantity each.
        align : str, optional
            One letter per column: ``l`` left, ``r`` right (numbers),
            ``c`` centre. Default: the first column left, the others right.
        caption : str, optional
            Markup above the table.
        notes : sequence of str
            Table notes (markup), set small under the table.
        widths : sequence of str, optional
            Typst column widths (default ``auto``; text columns wrap).
        """
        n = len(header)
        align = align or "l" + "r" * (n - 1)
        al = ", ".join({"l": "left", "r": "right", "c": "center"}[a] for a in align)
        cols = ", ".join(widths) if widths else ", ".join("auto" for _ in range(n))
        cells = ", ".join(f"[{h}]" for h in header)
        body = ",\n  ".join(", ".join(f"[{c}]" for c in r) for r in rows)
        if caption:
            # the caption sticks to its table (never alone at the foot of a page)
            self._tables += 1
            self.add(f"#block(sticky: true, above: 1.1em, below: 0.5em, width: 100%, align(center, text(9pt)"
                     f"[Table {self._tables}. {caption}]))")
        # a short table is kept on one page; a long one breaks, its header repeated
        breakable = "true" if len(rows) > 12 else "false"
        self.add(f"#block(breakable: {breakable}, width: 100%, table(columns: ({cols},), align: ({al},),\n"
                 f"  table.header(repeat: true, {cells}),\n  {body}))")
        if notes:
            self.add("#note[" + " \\\n".join(notes) + "]")

    def figure(self, draw, args=(), *, caption: str) -> None:
        """A matplotlib figure, as vector graphics, placed where it fits (text flows before it).

        The figure is built by ``draw(*args)`` and rendered to SVG in one
        step: here, or with an :attr:`executor` in one of its processes
        (only the arguments travel, and this process writes the text
        meanwhile). It is set at its own size (its width is at most the
        text frame's, :data:`TEXT_WIDTH_IN`), so that its labels print at
        the size they were drawn at.

        Parameters
        ----------
        draw : callable
            Returns a matplotlib Figure (closed once rendered). With an
            executor it must be a module-level function and ``args``
            picklable.
        args : tuple
            The arguments of ``draw``.
        caption : str
            Markup.
        """
        name = f"figure-{len(self.figures) + 1:02d}.svg"
        drawn = _drawn(draw, tuple(args)) if self.executor is None else \
            self.executor.submit(_drawn, draw, tuple(args))
        self.figures.append((name, drawn))
        self.parts.append(_FigurePlace(name, caption))

    def rendered_figures(self) -> list:
        """Every figure drawn (waiting for the executor's): ``[(file name, SVG bytes), ...]``.

        Returns
        -------
        list of tuple
        """
        # collected newest first: a CallerRuns executor runs a task not yet started here when its result is
        # asked for, and its pool takes the oldest, so that the two meet in the middle (the largest
        # figures, often the first and the last, do not end up in one process)
        drawn = {name: d if isinstance(d, tuple) else d.result() for name, d in reversed(self.figures)}
        self.figures = [(name, drawn[name]) for name, _d in self.figures]
        return [(name, svg) for name, (svg, _width) in self.figures]

    def markup(self, footer: str) -> str:
        """The whole Typst source: the page setup, then the parts (once every figure is drawn).

        Parameters
        ----------
        footer : str
            Plain text at the foot of every page, beside the page number.

        Returns
        -------
        str
        """
        self.rendered_figures()
        widths = {name: width for name, (_svg, width) in self.figures}
        return _PREAMBLE.format(title=_math_string(self.title), footer=esc(footer)) + "\n".join(
            p if isinstance(p, str) else p.markup(widths[p.name]) for p in self.parts)


@dataclass(frozen=True)
class _FigurePlace:
    """Where a figure of :meth:`Document.figure` goes in the markup; its width is known once it is drawn."""

    name: str
    caption: str

    def markup(self, width_in: float) -> str:
        width = f"{min(100.0, 100.0 * width_in / TEXT_WIDTH_IN):.1f}%"
        return f'#figure(image("{self.name}", width: {width}), placement: auto, caption: [{self.caption}])\n'


#: The page setup: A4, 2 cm margins, one text font, numbered sections, tables
#: that break across pages, figures placed where they fit.
_PREAMBLE = """// railride report: Typst source (compile with `typst compile report.typ`)
#set document(title: {title}, author: "railride", date: none)
#set page(paper: "a4", margin: (left: 2.2cm, right: 2.2cm, top: 2cm, bottom: 2.2cm),
  footer: context [#set text(8pt, fill: luma(90)); {footer} #h(1fr) #counter(page).display()])
#set text(font: "Libertinus Serif", size: 10pt, lang: "en", overhang: false)
#set par(justify: true, leading: 0.58em, spacing: 0.9em)
#set text(hyphenate: false)
#set heading(numbering: (..n) => if n.pos().len() <= 2 {{ numbering("1.1", ..n) }})
#show heading.where(level: 1): set text(size: 14pt)
#show heading.where(level: 2): set text(size: 11.5pt)
#show heading: set block(above: 1.3em, below: 0.7em)
#show figure: set block(spacing: 1.1em)
#set figure.caption(separator: [. ])
#show figure.caption: set text(9pt)
#set table(stroke: (x, y) => (top: if y <= 1 {{ 0.6pt }} else {{ 0.2pt + luma(180) }}, bottom: 0.6pt),
  inset: (x: 4pt, y: 3pt), fill: (x, y) => if y == 0 {{ luma(235) }})
#show table: set text(8.5pt, number-width: "tabular")
#show table.cell.where(y: 0): strong
#let note(body) = block(above: 0.5em, below: 0.9em, text(8.5pt, fill: luma(40), body))
"""


def _svg(fig) -> bytes:
    """The SVG of a matplotlib figure, as a report embeds it (fixed ids, text as paths, no date)."""
    import matplotlib.pyplot as plt

    buf = io.BytesIO()
    with plt.rc_context({"svg.hashsalt": "railride", "svg.fonttype": "path"}):
        fig.savefig(buf, format="svg", metadata={"Date": None})
    return buf.getvalue()


def _drawn(draw, args: tuple) -> tuple:
    """Top-level (picklable) task of :meth:`Document.figure`: ``(SVG bytes, width [in])`` of ``draw(*args)``."""
    import matplotlib.pyplot as plt

    fig = draw(*args)
    try:
        return _svg(fig), fig.get_figwidth()
    finally:
        plt.close(fig)


def _pages(pdf: bytes) -> int:
    counts = [int(c) for c in re.findall(rb"/Type\s*/Pages\b[^>]*?/Count\s+(\d+)", pdf)]
    counts += [int(c) for c in re.findall(rb"/Count\s+(\d+)[^>]*?/Type\s*/Pages\b", pdf)]
    return max(counts) if counts else len(re.findall(rb"/Type\s*/Page\b", pdf))


def write_pdf(doc: Document, out_path, footer: str, source_dir=None, meanwhile=None) -> int:
    """Compile a :class:`Document` to PDF, atomically; optionally keep its editable source.

    Parameters
    ----------
    doc : Document
    out_path : str or Path
        The PDF file (written through a temporary and renamed: a failure
        leaves no partial file).
    footer : str
        Text at the foot of every page (shortened to 90 characters).
    source_dir : str or Path, optional
        Folder (created if needed) that receives ``report.typ`` and the
        figure files; ``typst compile report.typ`` there gives the same PDF.
    meanwhile : callable, optional
        Called (without arguments) in this thread while Typst compiles the
        PDF in another: the compiler releases the GIL, so that other work,
        e.g. encoding a result's JSON, takes no extra time.

    Returns
    -------
    int
        Number of pages.

    Raises
    ------
    ReportError
        The Typst compiler refused the source (``out_path`` is left as it was).
    """
    import typst

    from .._atomic import atomic_path
    from .._errors import ReportError
    from .._validate import instance_of, path_like, text

    instance_of("doc", doc, Document, "a Document")
    path_like("out_path", out_path)
    text("footer", footer, what="a footer text")
    if source_dir is not None:
        path_like("source_dir", source_dir)
    footer = footer if len(footer) < 90 else footer[:87] + "..."
    source = doc.markup(footer)
    with tempfile.TemporaryDirectory(prefix="railride-report-") as tmp:
        tmp = Path(tmp)
        (tmp / "report.typ").write_text(source, encoding="utf-8")
        for name, data in doc.rendered_figures():
            (tmp / name).write_bytes(data)
        try:
            pdf = _compile(typst, tmp / "report.typ", meanwhile)
        except typst.TypstError as exc:     # a bug of the writer, never the user's text (escaped)
            first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
            raise ReportError(f"out {str(out_path)!r}: the Typst compiler refused the report's source "
                              f"({first}); expected a valid document (please report this)") from None
        with atomic_path(out_path, "out", suffix=".pdf.tmp") as t:
            Path(t).write_bytes(pdf)
        if source_dir is not None:
            dest = Path(source_dir)
            dest.mkdir(parents=True, exist_ok=True)
            for f in tmp.iterdir():
                shutil.copyfile(f, dest / f.name)
    return _pages(pdf)


def _compile(typst, source: Path, meanwhile=None) -> bytes:
    """The PDF of a Typst source; ``meanwhile()`` runs here while a thread compiles it."""
    def run():
        return typst.compile(str(source), root=str(source.parent), ignore_system_fonts=True)

    if meanwhile is None:
        return run()
    import threading

    done: dict = {}

    def compile_it():
        try:
            done["pdf"] = run()
        except BaseException as exc:        # noqa: BLE001 - raised again in the calling thread
            done["error"] = exc

    worker = threading.Thread(target=compile_it, name="railride-typst", daemon=True)
    worker.start()
    try:
        meanwhile()
    finally:
        worker.join()
    if "error" in done:
        raise done["error"]
    return done["pdf"]


def generated_utc() -> str:
    """The generation time for a title page (UTC, to the minute).

    Returns
    -------
    str
    """
    return _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")

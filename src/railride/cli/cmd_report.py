"""``railride report``: the PDF report of a study (or of a vehicle, or of the paper's Table 2)."""

from pathlib import Path

from .._errors import ParameterError
from ._common import add_executor_options, add_json_option, emit_json, executor_from_args, json_text

#: The report's sections, in order (railride.report.study_report.STUDY_SECTIONS; kept here so that
#: ``railride report --help`` imports nothing heavy).
_SECTIONS = ("summary", "assumptions", "comfort", "resonances", "speed", "flexibility", "optimization", "active",
             "vehicle", "modes", "reproduction")


def register(sub):
    p = sub.add_parser("report", help="generate the PDF report of a study (the main job)",
                       description="Write a PDF report about a study: the user's vehicle, named designs and case "
                                   "(STUDY.toml, see docs/study.md). Without a study: a quick study of the vehicle "
                                   "of --vehicle (default the paper's Table 2) with and without its longitudinal "
                                   "elements on ERRI low level at 120 km/h. The paper's reproduction is included "
                                   "for the paper's own vehicle only (or when the study asks for it).")
    p.add_argument("study", nargs="?", metavar="STUDY.toml", help="study file (see docs/study.md)")
    p.add_argument("--vehicle", metavar="FILE.toml", help="quick report of this vehicle (no study file)")
    p.add_argument("--out", default="reports/railride-report.pdf", metavar="FILE.pdf",
                   help="output PDF (default reports/railride-report.pdf)")
    p.add_argument("--sections", metavar="LIST",
                   help=f"comma list among {','.join(_SECTIONS)} (default all that apply)")
    p.add_argument("--source", metavar="DIR",
                   help="also write the report's editable Typst source (report.typ) and its figures to DIR, "
                        "created if needed; `typst compile report.typ` there gives the same PDF")
    add_executor_options(p, "the study's designs, active designs and optimization grid check")
    add_json_option(p)
    p.set_defaults(func=run)


def _sections(text):
    if text is None:
        return None
    names = [s.strip() for s in text.split(",") if s.strip()]
    if not names:
        raise ParameterError(f"--sections: expected a comma list among {', '.join(_SECTIONS)}, got {text!r}")
    out = []
    for n in names:
        if n not in _SECTIONS:
            raise ParameterError(f"--sections: unknown section {n!r}; expected a comma list among "
                                 f"{', '.join(_SECTIONS)}")
        out.append(n)
    return list(dict.fromkeys(out))


def run(args):
    import time

    from ..report.study_report import build_study_report, report_steps
    from ..study.spec import Study, load_study
    from ..vehicle.parameters import VehicleParameters

    if args.study and args.vehicle:
        raise ParameterError("--vehicle: a study file names its own vehicle; expected STUDY.toml or --vehicle, "
                             "not both")
    sections = _sections(args.sections)
    out = Path(args.out)
    if out.suffix.lower() != ".pdf":
        raise ParameterError(f"--out: expected a .pdf file name, got {args.out!r}")
    if args.source is not None and Path(args.source).exists() and not Path(args.source).is_dir():
        raise ParameterError(f"--source: {args.source!r} exists and is not a directory; expected a folder")
    if args.study:
        study = load_study(args.study)
    elif args.vehicle:
        study = Study.quick(VehicleParameters.from_toml(args.vehicle), args.vehicle)
    else:
        study = Study.quick()
    t0 = time.perf_counter()
    from ._common import Progress, atomic_outputs

    # a tqdm bar over the report's stages (evaluation steps and sections); silent with --json or off a terminal
    bar = Progress(report_steps(study, sections), "report", enabled=not args.json)

    def progress(stage):
        bar(1, stage)

    encoded = {}

    def encode(study_dict):                 # the study's JSON (most of it) while Typst compiles the PDF
        encoded["study"] = (study_dict, json_text(study_dict))

    # staged before the work: an unwritable directory is refused now, not after the report is built
    try:
        with atomic_outputs([(out, "--out", ".pdf")]) as (tmp,), executor_from_args(args) as ex:
            summary = build_study_report(study, tmp, sections=sections, progress=progress, executor=ex,
                                         source_dir=args.source, meanwhile=encode if args.json else None)
    finally:
        bar.done()
    summary["path"] = str(out)
    if args.study:                          # the study names its own vehicle, not --vehicle
        from ._common import study_provenance

        summary["provenance"] = study_provenance(study)
    summary["seconds"] = time.perf_counter() - t0
    if args.json:
        emit_json(summary, encoded)
    else:
        print(f"wrote {summary['path']}: {summary['pages']} pages, {summary['figures']} figures, "
              f"sections {', '.join(summary['sections'])} ({summary['seconds']:.0f} s)")
        if args.source is not None:
            print(f"wrote the Typst source to {args.source}/report.typ")
    return 0

"""The paper's pages of a report: the equation audit and the reproduction of Tables 4 and 5.

Lays out a :class:`railride.study.PaperReproduction` (every number is
computed by :func:`railride.study.evaluation.paper_reproduction`) into a
:class:`~railride.report.document.Document`.
"""

from __future__ import annotations

from .document import esc, num, prose

__all__ = ["lay_out_paper"]


def _f(x, digits=3):
    return num(x, f".{digits}f")


def _audit(doc, a):
    e = a.effects
    sym = "symmetric" if e["paper_K_symmetric"] else "not symmetric"
    doc.heading("The paper's equations: model and audit")
    doc.para(prose("The 9-DOF half-vehicle has the car body and two bogies, each with bounce z, longitudinal x and "
                   "pitch theta. The default formulation (lagrange) assembles M, C and K from the twelve suspension "
                   "elements with Lagrange's equations and Rayleigh dissipation, so they are symmetric by "
                   "construction; the formulation paper uses Eqs. (2)-(10) as printed."))
    doc.para(prose(f"The stiffness matrix of the printed equations is {sym} (relative asymmetry "
                   f"{e['paper_K_asymmetry']:.4f} for K, {e['paper_C_asymmetry']:.4f} for C); that of the energy "
                   f"formulation is symmetric. Largest real part of the eigenvalues: "
                   f"{e['lagrange_max_real_part']:.4f} 1/s (lagrange), {e['paper_max_real_part']:.4f} 1/s (paper)."))
    rows = [[esc(d["equation"]), prose(d["dof"]), prose(d["element"]), _f(d["paper"]), _f(d["lagrange"])]
            for d in a.term_differences]
    if rows:
        doc.table(["Eq.", "DOF row", "element", "printed", "Lagrange"], rows, align="llrrr",
                  caption="Terms of the printed equations that differ from the energy formulation.",
                  notes=[prose(a.term_differences[0]["note"])])
    doc.heading("Typos and their resolution", 2)
    doc.table(["Eq.", "printed", "resolution"],
              [[esc(t["equation"]), prose(t["printed"]), prose(t["resolution"])] for t in a.typos],
              align="lll", widths=["auto", "1fr", "2fr"])
    rows = [[prose(r["dominant_dof"]), _f(r["lagrange_hz"], 4), _f(r["lagrange_zeta"]), _f(r["paper_hz"], 4),
             _f(r["paper_zeta"])] for r in e["mode_comparison"]]
    doc.table(["dominant DOF", "lagrange: $f$ [Hz]", "lagrange: $zeta$ [–]", "paper: $f$ [Hz]",
               "paper: $zeta$ [–]"], rows, caption="Oscillatory modes of both formulations.")
    doc.heading("Sign convention", 2)
    for g in a.geometry:
        doc.para(prose(g["remark"]), small=True)
    doc.heading("Inconsistencies of the paper that matter for reproduction", 2)
    doc.add("#set enum(numbering: \"1.\")\n" + "\n".join(
        f"+ #note[*{prose(c['where'])}*: {prose(c['finding'])}]" for c in a.inconsistencies))


def _reproduction(doc, r, rp):
    s = r.settings
    t4 = r.table4
    doc.heading("Reproduction of the paper's Tables 4 and 5")
    d = s["definitions"]
    doc.para(prose(f"The paper's experiment: a sine of {s['amplitude']} m at {s['frequency_hz']:g} Hz on "
                   f"{s['wheel']} only. Amplitude: {d['amplitude']}. Ride index: {d['ride_index']}. "
                   f"Without: {d['without']}; with: {d['with']}."))
    rows = []
    for case in ("without", "with"):
        a, ap = t4["theta_c_ddot_amplitude"][case], rp.table4["theta_c_ddot_amplitude"][case]
        rows.append([prose("theta_c_ddot amplitude [rad/s^2]"), case, _f(a["paper"]), _f(a["model"], 4),
                     num(a["difference_pct"], "+.1f"), _f(ap["model"], 4), _f(a["model_max_from_rest"], 4), "–"])
    for case in ("without", "with"):
        a, ap = t4["ride_index"][case], rp.table4["ride_index"][case]
        rows.append(["ride index, Eq. (1) [–]", case, _f(a["paper"]), _f(a["model"]), num(a["difference_pct"], "+.1f"),
                     _f(ap["model"]), "–", _f(a["model_peak_variant"])])
    doc.table(["quantity", "case", "paper", "model (lagrange)", "difference [%]", "model (printed eqs.)",
               "largest from rest", "on the peak"], rows, align="llrrrrrr", widths=["1.6fr"] + ["auto"] * 7,
              caption="Table 4 of the paper and the model.",
              notes=["Largest from rest: the simulation from rest, start-up transient included. On the peak: "
                     "Eq. (1) on the peak amplitude instead of the RMS."])
    imp = t4["improvement_pct"]
    doc.para(prose(f"Improvement with the dampers: body pitch acceleration {imp['theta_c_ddot']['model']:.1f} % "
                   f"(paper {imp['theta_c_ddot']['paper']} %), ride index {imp['ride_index']['model']:.1f} % "
                   f"(paper {imp['ride_index']['paper']} %)."))
    rows = [[stage, _f(row["weight"], 1), _f(row["paper"]), _f(row["model"]), num(row["difference_pct"], "+.1f"),
             _f(rowp["model"]), _f(row["model_peak_variant"])]
            for stage in ("secondary", "primary") for row, rowp in zip(r.table5[stage], rp.table5[stage])]
    doc.table(["stage", "weight [–]", "paper", "model (lagrange)", "difference [%]", "model (printed eqs.)",
               "on the peak"], rows, align="lrrrrrr", caption="Table 5 of the paper (ride index, Eq. (1)) and the "
              "model.", notes=[prose(r.table5["note"])])
    rows = [[prose(o), _f(v["paper"]["without"]), _f(v["paper"]["with"]), _f(v["model"]["without"], 4),
             _f(v["model"]["with"], 4)] for o, v in r.figures.items()]
    doc.table(["output", "paper: without", "paper: with", "model: without", "model: with"], rows,
              caption="Amplitudes quoted for the paper's Figures 5–12 (in the output's unit: m/s² or rad/s²).")
    rows = []
    for name, v in r.frequency_readings.items():
        g = v["by_group"]
        rows.append([esc(name), _f(v["frequency_hz"], 4), _f(g["body"]["geometric_mean_ratio"], 2),
                     _f(g["bogies"]["geometric_mean_ratio"], 2), _f(g["ride_index"]["geometric_mean_ratio"], 3),
                     _f(v["geometric_mean_ratio"], 2)])
    doc.table(["reading of “2 π Hz”", "$f$ [Hz]", "body", "bogies", "ride index", "all"], rows,
              caption="The input frequency: geometric-mean ratio of the model to the paper over the values the "
                      "paper quotes (1 = perfect).")
    doc.figure(_sine_figure, (r,),
               caption="The sine experiment from rest without (grey, dashed) and with (blue) longitudinal dampers: "
                       "the body pitch acceleration (the paper's Fig. 7), the ride index over time (Fig. 14; the "
                       "running Eq. (1) on the RMS from 0 to t, grey without and blue with the dampers) and the "
                       "other eight accelerations (Figs. 5, 6, 8–12). \\*: the start-up transient is clipped to "
                       "show the steady state.")


def _sine_figure(r):
    """The reproduction's page of small multiples (``r``: :class:`~railride.paper.reproduction.Reproduction`):
    the body pitch and the ride index over time (the paper's Figs. 7 and 14), then the eight other
    accelerations, without and with the longitudinal dampers."""
    from ..plotting.reproduction_plots import plot_ride_index_over_time, plot_time_history
    from ..plotting.study_plots import panel_grid

    fig, axes = panel_grid(5, 2, 0.95, 6.5, legend_rows=1)
    outputs = ["theta_c_ddot", None, "z_c_ddot", "x_c_ddot", "z_b1_ddot", "x_b1_ddot", "theta_b1_ddot", "z_b2_ddot",
               "x_b2_ddot", "theta_b2_ddot"]
    for ax, o in zip(axes.flat, outputs):
        if o is None:
            plot_ride_index_over_time(r, ax=ax)
            ax.set_title("Ride index over time (paper Fig. 14); dotted: steady state", fontsize=7.5)
        else:
            plot_time_history(r, o, ax=ax)
            t = ax.get_title()
            ax.set_title(t.replace(" - start-up transient clipped", " *"), fontsize=7.5)
        ax.set_ylabel(ax.get_ylabel().replace("^2", "²").replace("acceleration ", "").replace(
            "ride index (Eq. 1)", "Eq. (1)"), fontsize=7)
        ax.xaxis.label.set_fontsize(7)
        ax.tick_params(labelsize=6.5)
        if ax.get_legend() is not None:
            ax.get_legend().remove()
    handles, labels = axes.flat[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=2, fontsize=8, frameon=False, borderaxespad=0.2)
    return fig


def lay_out_paper(doc, paper) -> None:
    """Lay out the paper's audit and reproduction.

    Parameters
    ----------
    doc : Document
        Receives the pages.
    paper : PaperReproduction
        From :func:`railride.evaluate_study` (``StudyResult.paper``).
    """
    from .._validate import instance_of
    from .document import Document

    instance_of("doc", doc, Document, "a Document (railride.report.document)")
    if not all(hasattr(paper, k) for k in ("audit", "reproduction", "printed")):
        from .._errors import ArgumentTypeError

        raise ArgumentTypeError(f"paper: expected a PaperReproduction (StudyResult.paper), got "
                                f"{type(paper).__name__}")
    _audit(doc, paper.audit)
    _reproduction(doc, paper.reproduction, paper.printed)

"""The report of a study: the user's vehicle, designs and case (``railride report STUDY.toml``).

Presents a :class:`railride.study.StudyResult` (every number is computed by
:func:`railride.evaluate_study`; this module only lays it out, as Typst
markup, :mod:`railride.report.document`). The executive summary comes first
(the study's own verdict, ``StudyResult.summary``), then the sections, then
an appendix with the vehicle's parameters, the modes and, for the paper's
vehicle, the paper's audit and reproduction.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .._validate import instance_of, path_like
from ..vehicle.parameters import PARAMETER_INFO
from ..plotting.signal_labels import signal_label, weighting_label
from .document import Document, esc, generated_utc, num, pct, prose, symbol, write_pdf

__all__ = ["STUDY_SECTIONS", "APPENDIX_SECTIONS", "study_document", "build_study_report", "report_steps"]

#: Sections of a study report, in order (``--sections`` picks a subset).
STUDY_SECTIONS = ("summary", "assumptions", "comfort", "resonances", "speed", "flexibility", "optimization", "active",
                  "vehicle", "modes", "reproduction")

#: The sections set in the appendix (details), in order.
APPENDIX_SECTIONS = ("vehicle", "modes", "reproduction")

_SHORT_WHERE = {"z_front_ddot": "front", "z_centre_ddot": "centre", "z_rear_ddot": "rear",
                "theta_c_ddot": "body pitch"}

_SHORT_POINT = {"z_front_ddot": "front (above bogie 1)", "z_centre_ddot": "car centre",
                "z_rear_ddot": "rear (above bogie 2)"}


def _point(output):
    return _SHORT_POINT.get(output, signal_label(output, unit=False))


def _w(weighting):
    return esc(weighting_label(weighting))


_SHORT_WEIGHTING = {None: "none", "sperling-vertical": "Sperling", "sperling-horizontal": "Sperling (horizontal)"}


def _ws(weighting):
    """A short weighting name for table cells (the full name is in the text)."""
    return esc(_SHORT_WEIGHTING.get(weighting, weighting))


def _vehicle_name(s) -> str:
    from ..study.summary import study_vehicle_name

    return study_vehicle_name(s)


#: Width of the report's figures (the text frame's). [in]
_FIG_W = 6.5


def _legend_rows(names) -> int:
    """Rows of a figure legend of four entries each."""
    return (len(list(names)) + 3) // 4


# ----------------------------------------------------------------- title and summary
def _title(doc, res, chosen):
    from .._version import __version__

    s, c = res.study, res.study.case
    doc.add(f"#align(center, text(19pt, weight: \"bold\")[{esc(s.title)}])")
    desc = getattr(s.vehicle, "description", None)
    rows = [["vehicle", esc(_vehicle_name(s)) + (f" — {esc(desc)}" if desc else "")],
            ["designs", "; ".join(f"*{esc(d.name)}*: {prose(d.describe())}" for d in s.designs)],
            ["case", esc(f"{', '.join(c.tracks)} at {', '.join(f'{v:g}' for v in c.speeds_kmh)} km/h; floor points "
                         f"{', '.join(_point(p) for p in c.points)}; weightings "
                         f"{', '.join(weighting_label(None if w == 'none' else w) for w in c.weightings)}")],
            ["reference", f"*{esc(s.designs[0].name)}* (the first design); differences below "
                          f"{s.significance_pct:g} % are not called findings (the study's own threshold)"],
            ["generated", esc(f"{generated_utc()} by railride {__version__}, formulation {s.formulation}")]]
    doc.add("#block(above: 1.2em, below: 1.2em, grid(columns: (auto, 1fr), column-gutter: 1em, row-gutter: 0.6em,\n  "
            + ",\n  ".join(f"text(weight: \"bold\")[{a}], [{b}]" for a, b in rows) + "))")


def _section_summary(doc, res):
    summary = getattr(res, "summary", None)
    doc.heading("Executive summary")
    if summary is not None:
        names = [d.name for d in res.study.designs]
        doc.add("\n".join(f"- {prose(t, names)}" for t in summary.sentences))
        if summary.notes:
            doc.para("Further findings, in detail, are listed in the appendix.", small=True)
        return
    # without the library's verdict: the significant comparisons, as the results state them
    sig = sorted((c for c in res.comparisons if c.significant), key=lambda c: -abs(c.change_pct))[:8]
    lines = [f"*{esc(c.design)}* changes the {esc(_point_label(c.key[2]))} ({_w(c.key[3])}) by {pct(c.change_pct)} "
             f"against *{esc(c.reference)}* on {esc(c.key[0])} at {c.key[1]:g} km/h." for c in sig]
    n = sum(not c.significant for c in res.comparisons)
    more = sum(c.significant for c in res.comparisons) - len(sig)
    if more:
        lines.append(f"{more} further differences reach the threshold (Comfort on the case).")
    if n:
        lines.append(f"{n} of {len(res.comparisons)} differences between the designs are below the study's "
                     f"{res.study.significance_pct:g} % threshold.")
    doc.add("\n".join(f"- {t}" for t in lines) if lines else "The study compares no designs.")


def _point_label(output):
    return signal_label(output, unit=False)


# ----------------------------------------------------------------- sections
def _section_assumptions(doc, res):
    s = res.study
    c = s.case
    body = s.vehicle.car_body
    if body is None:
        what = ("a rigid car body and two rigid bogies, each with bounce, longitudinal and pitch (9 degrees of "
                "freedom)")
        flex = "no car-body or bogie flexibility"
    else:
        what = (f"a car body with bounce, longitudinal, pitch and {body.n_modes} vertical bending mode(s) "
                f"({', '.join(f'{f:g}' for f in body.bending_frequencies)} Hz, "
                + ("FE mode shapes" if body.mode_shapes is not None else "uniform free-free beam")
                + ") and two rigid bogies")
        flex = "no shear, rotary inertia or longitudinal flexibility of the car body, no bogie flexibility"
    doc.heading("Assumptions and method")
    doc.para(f"*Model.* {esc('A linear model in the vertical-longitudinal plane: ' + what)}; linear springs and "
             "viscous dampers in the primary and secondary suspension, vertical and longitudinal; equations by "
             f"Lagrange's method from the element deflections (formulation {esc(s.formulation)}). Small motions "
             "about static equilibrium; no wheel–rail contact dynamics (the wheels follow the track), no lateral, "
             f"roll or yaw motion, {esc(flex)}, no bump stops or damper nonlinearity"
             + (", no air-spring dynamics." if not _network_rows(s) else
                "; where a design names a suspension network (springs, dampers and inerters, linear), its force "
                "law replaces the spring and damper (appendix, Suspension networks)."))
    doc.para("*Track input.* A stationary random vertical irregularity from the named spectrum; the four wheels "
             "see the same profile, each delayed by its distance behind the leading wheel over the speed, combined "
             "coherently with exact delays (no Padé approximation). "
             f"Tracks: {esc(', '.join(c.tracks))}; speeds {', '.join(f'{v:g}' for v in c.speeds_kmh)} km/h.")
    doc.para("*Responses.* RMS values by integration of the output PSD over frequency on an adaptive grid, with "
             "an analytic tail (checked in the test suite against a Lyapunov covariance solution to "
             "2 × 10⁻⁴). Weightings: Sperling's $B(f)$ as an exact rational filter, the ISO 2631-1 / "
             "EN 12299 weightings as in ISO 8041.")
    doc.para("*Indices.* Sperling's $W_z = 4.42 thin a_w^(0.3)$ ($a_w$ the Sperling-weighted RMS in m/s²) applies "
             "only to floor accelerations; its ride-quality category is the highest level of Sperling's scale "
             "not above $W_z$. The same formula on the unweighted body pitch acceleration in rad/s² is the "
             "paper's own index, called here the _paper pitch index_; it is not a Sperling value. Wb-weighted "
             "accelerations are given as RMS with the ISO 2631-1 Annex C comfort band. "
             + (prose(res.summary.en12299) if res.summary is not None else
                "This vertical-plane model gives no EN 12299 comfort index $N_\"MV\"$: it needs the lateral and "
                "longitudinal floor accelerations as well."))
    sig = (prose(res.summary.significance_note) if res.summary is not None else
           f"Differences smaller than {s.significance_pct:g} % of the reference RMS are not called findings: the "
           "threshold is the study's own choice (significance\\_pct), not a property of the model.")
    doc.para(f"*Significance.* The first design, *{esc(s.designs[0].name)}*, is the reference. {sig}")


def _sperling_category(wz):
    from ..comfort.indices import sperling_scale

    return esc(sperling_scale(wz))


def _index_cells(v):
    """``(index, category)`` cells of a ComfortValue."""
    ix = v.indices
    if "sperling_wz" in ix:
        return num(ix["sperling_wz"], ".3f"), _sperling_category(ix["sperling_wz"])
    if "paper_pitch_index" in ix:
        return num(ix["paper_pitch_index"], ".3f"), "–"
    if "iso2631_comfort" in ix:
        return "–", esc(f"ISO 2631-1: {ix['iso2631_comfort']}")
    return "–", "–"


def _section_comfort(doc, res):
    s = res.study
    names = [d.name for d in s.designs]
    comps = {(c.design, *c.key): c for c in res.comparisons}
    doc.heading("Comfort on the case")
    doc.para(f"Every design at every floor point and speed. The change is against the reference "
             f"*{esc(names[0])}*; a change of {s.significance_pct:g} % or more is set in bold.")
    signals = s.case.signals()
    floor = [sg for sg in signals if sg[0] != "theta_c_ddot"]
    pitch = [sg for sg in signals if sg[0] == "theta_c_ddot"]
    for track in s.case.tracks:
        for group, unit, head in ((floor, "m/s²", "index $W_z$ [–]"), (pitch, "rad/s²", "index [–]")):
            if not group:
                continue
            rows = []
            for speed in s.case.speeds_kmh:
                for output, w in group:
                    for n in names:
                        v = res.value(n, output, w, track, speed)
                        ix, cat = _index_cells(v)
                        c = comps.get((n, track, speed, output, w))
                        ch = "–" if c is None else (f"*{pct(c.change_pct)}*" if c.significant else pct(c.change_pct))
                        where = esc(_SHORT_WHERE.get(output, _point(output)))
                        rows.append([f"{speed:g}", where, _ws(w), esc(n), num(v.rms, "#.4g"), ix, cat, ch])
            kind = "floor vertical acceleration" if group is floor else "body pitch acceleration"
            doc.table(["speed [km/h]", "where", "weighting", "design", f"RMS [{unit}]", head, "category",
                       "change [%]"], rows, align="rlllrrlr",
                      widths=["auto", "auto", "auto", "auto", "auto", "auto", "1fr", "auto"],
                      caption=f"{kind.capitalize()} on {esc(track)}.",
                      notes=["Where: the floor above bogie 1 (front), at the car centre, above bogie 2 (rear). "
                             "Sperling: Sperling's vertical weighting $B(f)$. Category: Sperling's ride-quality "
                             "scale for $W_z$; the ISO 2631-1 Annex C band for Wb."] if group is floor else
                      ["Index: the paper pitch index, Eq. (1) on the unweighted pitch acceleration in rad/s²; it "
                       "is not on Sperling's scale and has no category. We: the EN 12299 / ISO 2631-1 rotational "
                       "weighting (RMS only)."])
    ranks = getattr(res.summary, "rankings", ()) if len(names) > 1 else ()
    if ranks:
        rows = [[f"{r.speed_kmh:g}", esc(_SHORT_WHERE.get(r.output, _point(r.output))), _ws(r.weighting),
                 " < ".join(esc(d) for d in r.designs), pct(r.lead_pct, 2).lstrip("+"),
                 "yes" if r.significant else "no"] for r in ranks]
        doc.table(["speed [km/h]", "where", "weighting", "designs, lowest RMS first", "lead of the best [%]",
                   "counts"], rows, align="rlllrl", widths=["auto", "auto", "auto", "1fr", "auto", "auto"],
                  caption=f"Ranking of the designs on {esc(ranks[0].track)}" if len(s.case.tracks) == 1 else
                  "Ranking of the designs",
                  notes=[f"Lead: how much lower the best design's RMS is than the runner-up's; it counts from "
                         f"{s.significance_pct:g} % (the study's threshold)."])
    if not res.psds:
        return
    doc.figure(_psd_figure, (res.psds, names, [float(v) for v in s.case.speeds_kmh]),
               caption=f"PSDs of the weighted responses on {esc(s.case.tracks[0])}: one row per floor point "
                       f"({_w(floor[0][1]) if floor else ''}) and the We-weighted body pitch, one column per speed; "
                       "the top five decades are shown.")


def _psd_figure(psds, names, speeds):
    """The figure of the comfort section: the PSDs of ``psds`` (:attr:`StudyResult.psds`), one panel per
    signal and speed (``speeds`` [km/h]), one curve per design of ``names``."""
    from ..plotting.study_plots import design_legend, design_styles, panel_grid, plot_design_psd

    styles = design_styles(names)
    by_signal = {}
    for (o, w, v), by in psds.items():
        by_signal.setdefault((o, w), {})[v] = by
    panels = [((o, w), v) for (o, w) in by_signal for v in speeds if v in by_signal[(o, w)]]
    # one row per signal and one column per speed; a single speed: the signals side by side
    ncol = len(speeds) if len(speeds) > 1 else min(2, len(panels))
    nrow = (len(panels) + ncol - 1) // ncol
    fig, axes = panel_grid(nrow, ncol, 1.25, _FIG_W, legend_rows=_legend_rows(names))
    for k, (((o, w), v), ax) in enumerate(zip(panels, axes.flat)):
        plot_design_psd(by_signal[(o, w)][v], styles, ax=ax, legend=False,
                        title=f"{_SHORT_WHERE.get(o, o)}, {v:g} km/h")
        if k < len(panels) - ncol:
            ax.set_xlabel("")
        if k % ncol:
            ax.set_ylabel("")
    for ax in list(axes.flat)[len(panels):]:
        ax.set_visible(False)
    design_legend(fig, styles)
    return fig


def _section_resonances(doc, res):
    s = res.study
    if not res.transmissibility:
        return
    doc.heading("Resonances")
    doc.para(f"Frequency responses from the coherent four-wheel track input at {s.case.speeds_kmh[0]:g} km/h (the "
             "wheelbase filtering included). The resonances are the interior local maxima, with a prominence of at "
             "least 0.5 dB, of the response to the leading wheel $z_\"w1\"$ alone: the coherent response also has "
             "the lobes of the wheelbase and bogie-spacing filtering, which are not resonances of the vehicle. The "
             "markers sit on the plotted (coherent) curves at the resonance frequencies; the table gives the "
             "magnitude of the single-wheel response, which is smaller than the coherent one.")
    doc.figure(_resonance_figure, (res.transmissibility, res.peaks, [d.name for d in s.designs]),
               caption="Magnitude of the response per metre of coherent track input, one curve per design; "
                       "markers at the vehicle's resonances.")
    for group, unit in (([o for o in res.peaks if o != "theta_c_ddot"], "(m/s²)/m"),
                        ([o for o in res.peaks if o == "theta_c_ddot"], "(rad/s²)/m")):
        rows = []
        for o in group:
            for name, pk in res.peaks[o].items():
                where = esc(_SHORT_WHERE.get(o, _point(o)))
                if not pk:
                    rows.append([where, esc(name), "–", "–", "no peak of 0.5 dB prominence"])
                for k, p in enumerate(pk[:3], 1):
                    rows.append([where, esc(name), str(k), num(p.frequency_hz, ".2f"), num(p.magnitude, ".3g")])
        if rows:
            kind = "floor" if unit.startswith("(m") else "body pitch"
            doc.table(["where", "design", "peak", "$f$ [Hz]", f"$|H|$ [{unit}]"], rows, align="llrrr",
                      caption=f"Resonances of the {kind}: magnitude of the response to a unit displacement of the "
                              "leading wheel $z_\"w1\"$ alone (the three largest peaks).",
                      notes=["The natural frequencies and damping ratios of every design are in the appendix "
                             "(Modes)."] if kind == "body pitch" or "theta_c_ddot" not in res.peaks else ())


def _resonance_figure(transmissibility, peaks, names):
    """The figure of the resonances section: ``transmissibility`` (:attr:`StudyResult.transmissibility`) with
    the markers of ``peaks``, one panel per output, one curve per design of ``names``."""
    from ..plotting.study_plots import design_legend, design_styles, panel_grid, plot_design_transmissibility

    styles = design_styles(names)
    items = list(transmissibility.items())
    ncol = 2 if len(items) > 1 else 1
    nrow = (len(items) + ncol - 1) // ncol
    fig, axes = panel_grid(nrow, ncol, 1.6, _FIG_W, legend_rows=_legend_rows(styles))
    for ax, (o, by) in zip(axes.flat, items):
        plot_design_transmissibility(by, peaks[o], styles, ax=ax, legend=False,
                                     title=_point(o) if o != "theta_c_ddot" else "body pitch")
    for ax in list(axes.flat)[len(items):]:
        ax.set_visible(False)
    design_legend(fig, styles)
    return fig


def _section_speed(doc, res):
    s = res.study
    if not res.speed_sweeps:
        return
    lo, hi = s.case.speed_range_kmh
    doc.heading("Ride over speed")
    doc.para(f"Every floor point (the car centre always) and the body pitch on {esc(s.case.tracks[0])} from {lo:g} "
             f"to {hi:g} km/h; dotted lines mark the speeds of the comfort tables.")
    doc.figure(_speed_figure, (res.speed_sweeps, [d.name for d in s.designs], list(s.case.speeds_kmh)),
               caption="Comfort index against speed, one curve per design (Sperling $W_z$ for the floor, the "
                       "paper pitch index for the body pitch).")


def _speed_figure(speed_sweeps, names, speeds_kmh):
    """The figure of the ride-over-speed section: ``speed_sweeps`` (:attr:`StudyResult.speed_sweeps`), one
    panel per signal, one curve per design of ``names``, dotted lines at ``speeds_kmh`` [km/h]."""
    from ..comfort.naming import comfort_indices
    from ..plotting.study_plots import design_legend, design_styles, panel_grid, plot_design_speed

    styles = design_styles(names)
    groups = {}
    for (name, o, w), sw in speed_sweeps.items():
        groups.setdefault((o, w), {})[name] = sw
    ncol = 2 if len(groups) > 1 else 1
    nrow = (len(groups) + ncol - 1) // ncol
    fig, axes = panel_grid(nrow, ncol, 1.6, _FIG_W, legend_rows=_legend_rows(names), title_lines=2)
    for ax, ((o, w), by) in zip(axes.flat, groups.items()):
        sw = next(iter(by.values()))
        keys = list(comfort_indices(float(sw.rms[0]), o, w, sw.unit.split(" ")[0]))
        key = keys[0] if keys and keys[0] in ("sperling_wz", "paper_pitch_index") else None
        plot_design_speed(by, styles, key, ax=ax, legend=False,
                          title=(f"{_point(o)}, {weighting_label(w)}" if o != "theta_c_ddot" else "body pitch"))
        for v in speeds_kmh:
            ax.axvline(v, color="0.6", lw=0.7, ls=":")
    for ax in list(axes.flat)[len(groups):]:
        ax.set_visible(False)
    design_legend(fig, styles)
    return fig


def _section_flexibility(doc, res):
    s = res.study
    doc.heading("Car-body flexibility")
    doc.para("The car body carries vertical bending modes (free-free Euler–Bernoulli beam of uniform mass, or the "
             "mode shapes of an FE model; see docs/flexible.md): the secondary suspension acts on the bending line "
             "at the pivots and the secondary longitudinal links on its slope, $h_\"2c\"$ below the neutral axis. "
             "Each design is compared with the same design on a rigid body. Not modelled: shear deformation, "
             "rotary inertia of the sections, longitudinal flexibility, flexible bogies.")
    doc.figure(_flexibility_figure, (res.flexibility, [d.name for d in s.designs]),
               caption="Floor comfort along the car at the first speed (left) and at the car centre over speed "
                       "(right): flexible car body (solid) against the rigid body (dotted).")
    rows = []
    for name, r in res.flexibility.items():
        for i in sorted({0, int(np.argmin(np.abs(r.xi_m))), len(r.xi_m) - 1}):
            rows.append([esc(name), ", ".join(f"{f:g}" for f in r.bending_frequencies_hz), num(r.xi_m[i], "+.2f"),
                         num(r.rms_rigid[i], "#.4g"), num(r.rms_flexible[i], "#.4g"),
                         pct(100 * (r.rms_flexible[i] / r.rms_rigid[i] - 1))])
    doc.table(["design", "bending modes [Hz]", "floor position $xi$ [m]", "rigid: RMS [m/s²]",
               "flexible: RMS [m/s²]", "change [%]"], rows, align="lrrrrr")


def _flexibility_figure(flexibility, names):
    """The figure of the flexibility section: ``flexibility`` (:attr:`StudyResult.flexibility`) along the car
    and over speed, flexible body against rigid, one colour per design of ``names``."""
    from ..plotting.study_plots import (design_legend, design_styles, panel_grid, plot_design_speed,
                                        plot_floor_profile)

    styles = design_styles(names)
    fig, axes = panel_grid(1, 2, 1.8, _FIG_W, legend_rows=_legend_rows([*names, "flexible", "rigid"]),
                           title_lines=2)
    axes = axes[0]
    plot_floor_profile(flexibility, styles, ax=axes[0], legend=False)
    sweeps, st2 = {}, {}
    for name, r in flexibility.items():
        sweeps[f"{name}, flexible"] = r.speed_sweep_flexible
        sweeps[f"{name}, rigid body"] = r.speed_sweep_rigid
        st2[f"{name}, flexible"] = dict(styles[name], linestyle="-")
        st2[f"{name}, rigid body"] = dict(styles[name], linestyle=":")
    key = "sperling_wz" if (next(iter(flexibility.values())).weighting or "").startswith("sperling") else None
    plot_design_speed(sweeps, st2, key, ax=axes[1], legend=False, title="car centre over speed")
    design_legend(fig, styles, extra=[("flexible body", {"color": "0.3", "linestyle": "-"}),
                                      ("rigid body", {"color": "0.3", "linestyle": ":"})])
    return fig


def _effect_notes(o, e, sig):
    """Sentences on the centre floor and the pitch, from :class:`OptimizationEffect` fields (markup)."""
    d = e.designs
    w = _w(e.centre_weighting)
    unit = prose(e.centre_unit)
    out = []
    c, p = pct(e.centre_change_pct), pct(e.pitch_change_pct)
    pair = (f"{num(d['optimum']['centre_rms'], '#.4g')} against {num(d['as_given']['centre_rms'], '#.4g')} {unit} "
            f"for the vehicle as given ({c})")
    if e.optimum_worsens_centre:
        out.append(f"The optimum of the {esc(o.objective['name'])} objective makes the centre floor worse: its {w} "
                   f"RMS is {pair}, while the body pitch changes by {p}. The longitudinal weights that suit the "
                   "objective do not suit the middle of the car.")
    elif e.centre_change_pct <= -sig:
        out.append(f"The optimum also improves the centre floor: {w} RMS {pair}; body pitch {p}.")
    else:
        out.append(f"The optimum leaves the centre floor unchanged within the study's {sig:g} % threshold: {w} RMS "
                   f"{pair}; body pitch {p}.")
    lc = e.longitudinal_centre_change_pct
    both = (f"{num(d['as_given']['centre_rms'], '#.4g')} {unit} as given against "
            f"{num(d['no_longitudinal']['centre_rms'], '#.4g')} {unit} without them ({pct(lc)})")
    if e.longitudinal_worsens_centre:
        out.append(f"The longitudinal elements of the vehicle as given make the centre floor worse than none at all: "
                   f"{w} RMS {both}.")
    elif lc <= -sig:
        out.append(f"The longitudinal elements of the vehicle as given improve the centre floor: {w} RMS {both}.")
    else:
        out.append(f"The longitudinal elements change the centre floor by less than {sig:g} %: {w} RMS {both}.")
    return out


def _weight_map_figure(maps, optimum, significance_pct):
    """The figure of the optimization section: one contour map per ``(label, primary weights, secondary
    weights, values, colour-bar label)`` of ``maps``, the ``optimum`` starred, contours in steps of
    ``significance_pct`` [%]."""
    import matplotlib.pyplot as plt

    from ..plotting.study_plots import plot_weight_map

    fig, axes = plt.subplots(1, len(maps), squeeze=False, figsize=(min(_FIG_W, 3.25 * len(maps)), 3.0),
                             layout="constrained")
    for ax, m in zip(axes[0], maps):
        plot_weight_map(m[1], m[2], m[3], optimum, significance_pct, m[4], ax=ax)
        ax.set_title(f"{m[0]}\n{ax.get_title()}", fontsize=8)
    return fig


def _section_optimization(doc, res):
    o = res.optimization
    e = res.optimization_effect
    s = res.study
    spec = s.optimization
    sig = s.significance_pct
    doc.heading("Damper optimization")
    bounds = ", ".join(f"{esc(k)} {lo:g} to {hi:g}" for k, (lo, hi) in o.bounds.items())
    cons = (f"; constraints: {esc(', '.join(f'{k} ≤ {v:g}' for k, v in spec.constraints.items()))}"
            if spec.constraints else "")
    speeds = ", ".join(f"{v:g}" for v in spec.speeds_kmh)
    over = f"the worst over {speeds} km/h" if len(spec.speeds_kmh) > 1 else f"at {speeds} km/h"
    doc.para(f"The longitudinal weights of the reference design *{esc(s.designs[0].name)}* are optimized for the "
             f"objective {esc(o.objective['name'])} on {esc(spec.track)}, {over}, over the {esc(spec.variables)} "
             f"weights (bounds {bounds}{cons}), by differential evolution polished by SLSQP and checked against a "
             "brute-force grid.")
    ref = o.baseline["as_given"]
    gain = 100.0 * (o.objective["value"] / ref["objective"] - 1.0)
    keys = list(o.optimum)
    head = ["design", *[f"{esc(k)} weight [–]" for k in keys],
            f"objective: RMS [{prose(o.objective['unit'])}]"]
    rows = [["optimum", *[num(o.optimum[k], ".2f") for k in keys], num(o.objective["value"], "#.4g")],
            ["as given", *["1.00" for _ in keys], num(ref["objective"], "#.4g")],
            ["no longitudinal elements", *["0.00" for _ in keys],
             num(o.baseline["no_longitudinal"]["objective"], "#.4g")]]
    if e is not None:
        head += ["body pitch: RMS [rad/s²]", "paper pitch index [–]", f"centre floor: RMS [{prose(e.centre_unit)}]",
                 "centre $W_z$ [–]"]
        for r, k in zip(rows, ("optimum", "as_given", "no_longitudinal")):
            d = e.designs[k]
            r += [num(d["pitch_rms"], "#.4g"), num(d["pitch_indices"].get("paper_pitch_index"), ".3f"),
                  num(d["centre_rms"], "#.4g"), num(d["centre_indices"].get("sperling_wz"), ".3f")]
    notes = []
    if o.at_bound:
        notes.append(f"The optimum lies on the bound of {esc(', '.join(o.at_bound))}: a wider range might do "
                     "better, or the bound is what limits the design.")
    if abs(gain) < sig:
        notes.append(f"The optimum changes the objective by {pct(gain, 2)} against the vehicle as given: below the "
                     f"study's {sig:g} % threshold, so the longitudinal weights do not matter for this objective "
                     "in this case.")
    else:
        notes.append(f"The optimum changes the objective by {pct(gain)} against the vehicle as given.")
    for k, (lo, _hi) in o.bounds.items():
        if lo == 0 and o.optimum.get(k, 1) < 1e-6 and k in ("primary", "k_1x"):
            notes.append(f"The optimum has no primary longitudinal stiffness ({esc(k)} = 0): the wheelsets would "
                         "have no longitudinal guidance; a lower bound on the primary weight excludes it.")
    if e is not None:
        notes.append(f"Centre floor: {esc(signal_label(e.centre_output, unit=False))}, {_w(e.centre_weighting)}, on "
                     f"{esc(e.track)} at {e.speed_kmh:g} km/h.")
    doc.table(head, rows, align="l" + "r" * (len(head) - 1), widths=["1.3fr"] + ["1fr"] * (len(head) - 1),
              caption="The optimum beside the vehicle as given and without longitudinal elements.", notes=notes)
    if e is not None:
        for t in _effect_notes(o, e, sig):
            doc.para(t)
    g = o.grid
    maps = []
    if g is not None and spec.variables == "stage":
        vals = g.evaluation.values[o.objective["name"]].reshape(len(g.axes[0]), len(g.axes[1]))
        maps.append(("objective " + o.objective["name"], g.axes[0], g.axes[1], vals,
                     f"objective RMS [{o.objective['unit']}]"))
        if e is not None and e.centre_map is not None:
            maps.append(("centre floor", e.primary, e.secondary, e.centre_map,
                         f"centre floor RMS [{e.centre_unit}]"))
    drawn, flat = [], []
    for m in maps:
        v = np.asarray(m[3], float)
        ok = np.isfinite(v)
        lo, hi = float(np.min(v[ok])), float(np.max(v[ok]))
        span = 100.0 * (hi / lo - 1.0) if lo > 0 else float("inf")
        (drawn if span >= sig else flat).append((m, span))
    for (m, span) in flat:
        doc.para(f"No map of the {esc(m[0])}: over the whole grid of weights it varies by {span:.2f} % only, "
                 f"inside one {sig:g} % significance step.")
    if drawn:
        doc.figure(_weight_map_figure, ([m for m, _span in drawn], o.optimum, sig),
                   caption="The measures over the stage weights (brute-force grid), contoured in steps of the "
                           f"{sig:g} % threshold; star: the objective's optimum.")
    elif e is not None and not maps:
        doc.para("No map: the optimization varies the four coefficient weights (a map needs the two stage "
                 "weights).", small=True)


def _plain_reason(note: str) -> str:
    """The reason of an ActiveResult note, without its message prefixes."""
    t = note
    for prefix in ("not designed:",):
        if t.startswith(prefix):
            t = t[len(prefix):].strip()
    if t.startswith("controller ") and ": " in t:
        t = t.split(": ", 1)[1]
    t = t.split("; got ")[0]
    return t.replace("'", "")


def _section_active(doc, res):
    s = res.study
    rows, notes, marks = [], [], {}
    for a in res.active:
        if a.evaluation is None:
            reason = _plain_reason(a.note)
            k = marks.setdefault(reason, len(marks) + 1)
            rows.append([esc(a.layout), esc(a.controller), f"not designed#super[{k}]", "–", "–"])
            continue
        rows.append([esc(a.layout), esc(a.controller), pct(a.floor_change_pct), pct(a.pitch_change_pct),
                     num(max(a.evaluation.actuator_force_rms_n), ".0f")])
    notes = [f"#super[{k}] {prose(r)}." for r, k in marks.items()]
    doc.heading("Active suspension")
    doc.para(f"Controllers on the reference design *{esc(s.designs[0].name)}*, each tuned so that its largest "
             f"actuator force RMS meets {s.active.force_budget_n:g} N on {esc(s.case.tracks[0])} at "
             f"{s.case.speeds_kmh[0]:g} km/h; changes against the passive vehicle under the same coherent track "
             "input.")
    body = s.vehicle.car_body
    if body is not None:
        doc.para(f"The actuated plants include the car body's {body.n_modes} vertical bending mode(s) "
                 f"({', '.join(f'{f:g}' for f in body.bending_frequencies)} Hz): the controllers are designed and "
                 "evaluated on the flexible body, passive and active alike.")
    doc.table(["actuators", "controller", "front floor, Sperling: RMS change [%]", "body pitch: RMS change [%]",
               "largest force RMS [N]"], rows, align="llrrr", widths=["auto", "auto", "1fr", "1fr", "1fr"],
              notes=notes)


def _section_vehicle(doc, res):
    s = res.study
    defaulted = set(getattr(s.vehicle, "defaulted", ()) or ())
    rows = [[symbol(name), esc(desc) + ("#super[T2]" if name in defaulted else ""),
             num(getattr(s.vehicle, name), ".6g"), prose(unit)]
            for name, (desc, unit, _) in PARAMETER_INFO.items()]
    body = s.vehicle.car_body
    doc.heading("Vehicle")
    doc.para(f"Vehicle: {esc(_vehicle_name(s))}. The pitch-plane model is half of the vehicle: a value _per "
             "wheel_ is that of one wheel's suspension on one side, _per bogie_ that of one bogie's secondary "
             "suspension on one side. $l_\"c\"$ and $l_\"b\"$ are half distances.")
    notes = []
    if body is not None:
        rows.append(["–", "car-body bending frequencies", esc(", ".join(f"{f:g}" for f in body.bending_frequencies)),
                     "Hz"])
        rows.append(["–", "car-body bending damping ratios", esc(", ".join(f"{z:g}" for z in body.bending_damping)),
                     "–"])
        rows.append(["$L$", "car-body length" + ("" if body.length is not None else " (not given: the beam spans "
                                                  "the pivots' distance)"),
                     num(body.length, ".4g"), "m"])
        ms = body.mode_shapes
        notes.append("Mode shapes: " + (f"the table {esc(Path(ms.path).name)} (FE model)." if ms is not None and ms.path
                                        else "an FE table of the vehicle file." if ms is not None
                                        else "the uniform free-free Euler–Bernoulli beam."))
    if defaulted:
        notes.append("#super[T2] Not given by the vehicle file: the value of the paper's Table 2.")
    warn = getattr(res.summary, "table2_warning", None)
    if warn:
        notes.append("*Table 2.* " + prose(warn))
    doc.table(["symbol", "quantity", "value", "unit"], rows, align="llrl", widths=["auto", "1fr", "auto", "auto"],
              notes=notes)
    nets = _network_rows(s)
    if nets:
        doc.heading("Suspension networks", 2)
        doc.table(["design", "element group", "network (force law)"], nets, align="lll",
                  widths=["auto", "auto", "1fr"],
                  notes=["Series-parallel networks of springs, dampers and inerters (docs/networks.md); every "
                         "group not listed is a spring in parallel with a viscous damper."])
    doc.heading("Designs", 2)
    doc.table(["design", "differs from the vehicle by"], [[esc(d.name), prose(d.describe())] for d in s.designs],
              align="ll", widths=["auto", "1fr"])


def _network_rows(study) -> list:
    """``[design, group, expression]`` of every group that is not a spring parallel to a damper."""
    rows = []
    for name, p in study.design_parameters().items():
        nets = p.networks
        if nets is None or nets.is_default:
            continue
        for group, expr in nets.changed().items():
            rows.append([esc(name), esc(group.replace("_", " ")), f"`{expr}`"])
    return rows


def _section_modes(doc, res):
    doc.heading("Modes")
    for name, ma in res.modes.items():
        osc = [m for m in ma.modes if m.kind == "oscillatory"]
        real = [m for m in ma.modes if m.kind == "real"]
        rigid = [m for m in ma.modes if m.kind == "rigid-body"]
        rows = [[str(i), num(m.frequency_hz, ".3f"), num(m.damping_ratio, ".3f"), prose(m.label),
                 num(m.energy_share[m.dominant_dof], ".2f")] for i, m in enumerate(osc, 1)]
        notes = []
        if real:
            notes.append("Overdamped (real) roots, not modes; time constants: " + "; ".join(
                f"{1 / abs(m.eigenvalue.real) * 1e3:.1f} ms ({prose(m.label)})" for m in real) + ".")
        if rigid:
            notes.append(f"{len(rigid)} rigid-body root(s) (no restoring stiffness): "
                         + ", ".join(prose(m.label) for m in rigid) + ".")
        doc.table(["no.", "$f$ [Hz]", "damping ratio $zeta$ [–]", "dominant DOF", "energy share [–]"], rows,
                  align="rrrlr", caption=f"Oscillatory modes of *{esc(name)}*.", notes=notes)


def _section_reproduction(doc, res):
    from .paper_pages import lay_out_paper

    lay_out_paper(doc, res.paper)


_BUILDERS = {"summary": _section_summary, "assumptions": _section_assumptions, "vehicle": _section_vehicle,
             "modes": _section_modes, "comfort": _section_comfort, "resonances": _section_resonances,
             "speed": _section_speed, "flexibility": _section_flexibility, "optimization": _section_optimization,
             "active": _section_active, "reproduction": _section_reproduction}


def _chosen(sections, missing: dict) -> list:
    """The sections of a report, in order: those asked for that have content (``missing``: :func:`_missing`)."""
    return [x for x in STUDY_SECTIONS if missing.get(x) is None and (sections is None or x in sections)]


def _missing(study) -> dict:
    """Why each optional section has no content (None where it has): ``{section: reason or None}``.

    ``study``: a :class:`~railride.study.spec.Study` (by what its evaluation
    will compute) or a :class:`~railride.study.evaluation.StudyResult` (by
    what it holds). The other sections always have content.
    """
    from ..study.evaluation import StudyResult

    if isinstance(study, StudyResult):
        r = study
        return {"optimization": None if r.optimization is not None else "the result has no optimization",
                "flexibility": None if r.flexibility else "the result has no flexible design's figures",
                "active": None if r.active else "the result has no active designs",
                "reproduction": None if r.paper is not None else "the result has no reproduction of the paper"}
    return {"optimization": None if study.optimization is not None else "the study has no [optimization]",
            "flexibility": None if any(p.car_body is not None for p in study.design_parameters().values())
            else "no design has a flexible car body",
            "active": None if study.active is not None and study.active.layouts and study.active.controllers
            else "the study has no [active] layouts and controllers",
            "reproduction": None if study.includes_reproduction
            else "the study does not reproduce the paper: reproduce_paper = false, or a vehicle other than "
                 "Table 2 without reproduce_paper = true"}


#: The evaluation parts each section needs (the other sections need only the always computed ones).
_NEEDS = {"comfort": {"comfort", "psd"}, "resonances": {"resonances"}, "speed": {"speed"},
          "flexibility": {"flexibility"}, "optimization": {"optimization"}, "active": {"active"},
          "reproduction": {"paper"}}


def _check_sections(sections):
    from .._errors import ParameterError

    if sections is not None:
        if isinstance(sections, (str, bytes)) or not hasattr(sections, "__iter__"):
            raise ParameterError(f"sections: expected a list of section names among {', '.join(STUDY_SECTIONS)}, "
                                 f"got {sections!r:.60}")
        unknown = [x for x in sections if x not in STUDY_SECTIONS]
        if unknown or not sections:
            raise ParameterError(f"sections: unknown section {unknown[0]!r}; expected a comma list of "
                                 f"{', '.join(STUDY_SECTIONS)}" if unknown else
                                 f"sections: expected at least one of {', '.join(STUDY_SECTIONS)}")


def _check_sections_have_content(study, sections) -> None:
    """Refuse a section asked for that has no content (:func:`_missing`): it would be left out silently."""
    from .._errors import ParameterError

    if sections is None:
        return
    why = _missing(study)
    empty = [x for x in sections if why.get(x)]
    if empty:
        raise ParameterError(f"sections: section {empty[0]!r} has no content ({why[empty[0]]}); "
                             f"expected sections among those it has, or none given for all of them")


def report_steps(study, sections=None) -> int:
    """How many times :func:`build_study_report` calls its ``progress`` (a progress bar's total).

    Parameters
    ----------
    study : Study or StudyResult
        As for :func:`build_study_report` (a result is not evaluated again).
    sections : sequence of str, optional
        Subset of :data:`STUDY_SECTIONS`.

    Returns
    -------
    int
        The evaluation steps (:func:`railride.study.evaluation.progress_steps`)
        plus one per section the report will contain.
    """
    from ..study.evaluation import StudyResult, progress_steps
    from ..study.spec import Study

    instance_of("study", study, (Study, StudyResult), "a Study (load_study) or a StudyResult (evaluate_study)")
    _check_sections(sections)
    _check_sections_have_content(study, sections)
    chosen = _chosen(sections, _missing(study))
    if isinstance(study, StudyResult):
        return len(chosen)
    parts = None if sections is None else set().union(*[_NEEDS.get(x, set()) for x in sections])
    return progress_steps(study, parts) + len(chosen)


def study_document(res, sections=None, progress=None, executor=None) -> tuple[Document, list]:
    """The Typst document of a study report.

    Parameters
    ----------
    res : StudyResult
        From :func:`railride.evaluate_study`.
    sections : sequence of str, optional
        Subset of :data:`STUDY_SECTIONS` (default: every section that has
        content for this study).
    progress : callable, optional
        ``progress(section)`` after each section.
    executor : concurrent.futures.Executor, optional
        Draws the figures while the document is built (the document's
        :attr:`~railride.report.document.Document.executor`; the same
        bytes as drawn here).

    Returns
    -------
    tuple
        ``(document, sections)``: the :class:`~railride.report.document.Document`
        and the sections included.
    """
    from ..study.evaluation import StudyResult

    instance_of("res", res, StudyResult, "a StudyResult (evaluate_study)")
    _check_sections(sections)
    _check_sections_have_content(res, sections)
    chosen = _chosen(sections, _missing(res))
    doc = Document(res.study.title, executor=executor)
    _title(doc, res, chosen)
    notes = res.summary.notes if res.summary is not None and "summary" in chosen else ()
    appendix = False

    def start_appendix():
        doc.add("#counter(heading).update(0)\n"
                "#set heading(numbering: (..n) => if n.pos().len() <= 2 { numbering(\"A.1\", ..n) })\n"
                "#heading(numbering: none)[Appendix]")
        if notes:
            doc.heading("Further findings")
            doc.add("\n".join(f"- {prose(t, [d.name for d in res.study.designs])}" for t in notes))

    for name in chosen:
        if name in APPENDIX_SECTIONS and not appendix:
            appendix = True
            start_appendix()
        if name == "assumptions" and "summary" in chosen:
            doc.add("#outline(depth: 1, indent: 1em)")
        _BUILDERS[name](doc, res)
        if progress:
            progress(name)
    if notes and not appendix:
        start_appendix()
    return doc, chosen


def build_study_report(study, out_path, sections=None, progress=None, executor=None, source_dir=None,
                       meanwhile=None) -> dict:
    """Evaluate a study and write its PDF report atomically.

    Parameters
    ----------
    study : Study or StudyResult
        The study (evaluated here) or its already computed result.
    out_path : str or Path
        Output PDF file; its folder must exist.
    sections : sequence of str, optional
        Subset of :data:`STUDY_SECTIONS`.
    progress : callable, optional
        ``progress(stage)`` after each evaluation step and section.
    executor : concurrent.futures.Executor, optional
        Runs parts of the study's evaluation (:func:`~railride.study.evaluation.evaluate_study`)
        and, if its tasks run in processes of their own (a process pool or
        dask), draws the figures (the same numbers and bytes as serially).
    source_dir : str or Path, optional
        Also write the editable Typst source (``report.typ``) and its
        figures there; ``typst compile report.typ`` gives the same PDF.
    meanwhile : callable, optional
        ``meanwhile(study_dict)``, called with the result's ``"study"`` while
        Typst compiles the PDF in another thread (the command line encodes
        the JSON then).

    Returns
    -------
    dict
        ``{"path", "sections", "pages", "figures", "study"}`` (the study's
        provenance and every computed number in ``study``), and
        ``"source"`` (the source folder, or None).
    """
    from .._errors import ParameterError
    from ..study.evaluation import StudyResult, evaluate_study
    from ..study.spec import Study

    instance_of("study", study, (Study, StudyResult), "a Study (load_study) or a StudyResult (evaluate_study)")
    path_like("out_path", out_path)
    if source_dir is not None:
        path_like("source_dir", source_dir)
        if Path(source_dir).exists() and not Path(source_dir).is_dir():
            raise ParameterError(f"source_dir: {str(source_dir)!r} exists and is not a directory")
    _check_sections(sections)
    _check_sections_have_content(study, sections)
    out_path = Path(out_path)
    parent = out_path.parent if str(out_path.parent) else Path(".")
    if not parent.is_dir():
        raise ParameterError(f"out: directory {str(parent)!r} does not exist")
    parts = None if sections is None else set().union(*[_NEEDS.get(x, set()) for x in sections])
    from .._executors import in_other_processes

    res = study if isinstance(study, StudyResult) else evaluate_study(
        study, executor=executor, progress=(lambda stage, detail: progress(stage)) if progress else None,
        parts=parts)
    # figures are drawn on the executor only where its tasks run in processes (matplotlib is
    # not thread-safe)
    drawing = executor if in_other_processes(executor) else None
    doc, chosen = study_document(res, sections, progress, drawing)
    study_dict = res.to_dict()              # while the executor draws the figures
    pages = write_pdf(doc, out_path, f"railride — {res.study.title}", source_dir=source_dir,
                      meanwhile=None if meanwhile is None else (lambda: meanwhile(study_dict)))
    return {"path": str(out_path), "sections": chosen, "pages": pages, "figures": len(doc.figures),
            "study": study_dict, "source": None if source_dir is None else str(source_dir)}

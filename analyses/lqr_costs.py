"""LQR costs and the state the gain acts on: the comparison table and the pitch bands.

Usage::

    python analyses/lqr_costs.py [--track erri-low] [--speed 120] [--max-force-rms 3000] [--json]

1. For every actuator layout, the plain LQR tuned to the force budget with each
   named cost (``body-acceleration``, ``sperling-weighted``) and each feedback
   (``physical``: the gain on the measured displacements and velocities;
   ``realization``: the gain on the displacement-input realization's states,
   how railride evaluated the LQR before): front floor Sperling RMS, body pitch
   RMS (unweighted and We), force RMS, goal.
2. Primary-longitudinal layout, Sperling-weighted cost: the body pitch
   acceleration variance by frequency band (passive, LQR on the realization
   state, LQR on the physical state), from the exact coherent-track PSD, and
   the size of the hidden wheel-displacement feedforward ``K S`` [N/m].

Presentation only: every number comes from :mod:`railride.active` and
:func:`railride.analysis.random_response.output_psd`.
"""

import argparse
import json
import sys

import numpy as np

from railride.active.evaluation import ActiveComparison, evaluate_controller
from railride.active.names import ACTUATOR_LAYOUTS
from railride.active.plants import actuated_plant
from railride.active.problem import COSTS, FEEDBACK_STATES, passive_design, physical_state_shift
from railride.active.tuning import design_controller
from railride.analysis.random_response import integrate_psd, output_psd
from railride.vehicle.model import HalfVehicle

BANDS_HZ = ((0.05, 0.8), (0.8, 1.5), (1.5, 4.0), (4.0, 8.0), (8.0, 15.0), (15.0, 50.0))


def comparison(track, speed, budget):
    rows = []
    for layout in ACTUATOR_LAYOUTS:
        plant = actuated_plant(HalfVehicle(), layout)
        passive = evaluate_controller(passive_design(plant), track, speed)
        for cost in COSTS:
            for feedback in FEEDBACK_STATES:
                d = design_controller(plant, "lqr", track, speed, budget, cost=cost, feedback=feedback)
                a = evaluate_controller(d, track, speed)
                versus = ActiveComparison(a, passive)
                g = versus.goal(budget)
                rows.append({
                    "layout": layout, "cost": cost, "feedback": feedback, "rho": d.parameter,
                    "max_force_rms_n": max(a.actuator_force_rms_n),
                    "front_sperling_change_pct": g["change_percent"],
                    "pitch_change_pct": versus.change_pct("theta_c_ddot_rms"),
                    "pitch_we_change_pct": versus.change_pct("theta_c_ddot_we_rms"),
                    "goal_met": g["met"]})
    return rows


def pitch_bands(track, speed, budget):
    plant = actuated_plant(HalfVehicle(), "primary-longitudinal")
    designs = {"passive": passive_design(plant)}
    for fb in FEEDBACK_STATES:
        designs[f"lqr ({fb})"] = design_controller(plant, "lqr", track, speed, budget,
                                                   cost="sperling-weighted", feedback=fb)
    f = np.geomspace(BANDS_HZ[0][0], BANDS_HZ[-1][1], 6000)
    res = {}
    for name, d in designs.items():
        psd = output_psd(d.closed_loop, "theta_c_ddot", track, speed, frequency_hz=f,
                         params=plant.model.params)
        bands = {}
        for lo, hi in BANDS_HZ:
            m = (f >= lo) & (f <= hi)
            bands[f"{lo:g}-{hi:g}"] = integrate_psd(f[m], psd.psd[m])
        res[name] = {"variance_by_band": bands, "rms": psd.rms}
    S = physical_state_shift(plant)
    K = designs["lqr (realization)"].gain[:, :plant.nstates]
    ff = K @ S           # F = -K x = -K x_phys + K S z_w: the hidden feedforward [N/m]
    res["hidden_feedforward_n_per_m"] = {"max_abs": float(np.abs(ff).max()), "matrix": ff.tolist()}
    return res


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--track", default="erri-low")
    ap.add_argument("--speed", type=float, default=120.0)
    ap.add_argument("--max-force-rms", type=float, default=3000.0)
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args(argv)
    rows = comparison(a.track, a.speed, a.max_force_rms)
    bands = pitch_bands(a.track, a.speed, a.max_force_rms)
    if a.json:
        sys.stdout.write(json.dumps({"comparison": rows, "primary_longitudinal_pitch": bands}) + "\n")
        return 0
    print("| layout | cost | feedback | rho | max force RMS [N] | front floor Sperling | pitch | pitch We | goal |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['layout']} | {r['cost']} | {r['feedback']} | {r['rho']:.3g} | {r['max_force_rms_n']:.0f} | "
              f"{r['front_sperling_change_pct']:+.1f} % | {r['pitch_change_pct']:+.1f} % | "
              f"{r['pitch_we_change_pct']:+.1f} % | {'met' if r['goal_met'] else 'no'} |")
    print()
    names = [k for k in bands if k != "hidden_feedforward_n_per_m"]
    print("primary-longitudinal, sperling-weighted: theta_c_ddot variance by band [(rad/s^2)^2]")
    print("| band [Hz] | " + " | ".join(names) + " |")
    print("|---|" + "---|" * len(names))
    for b in bands[names[0]]["variance_by_band"]:
        print(f"| {b} | " + " | ".join(f"{bands[n]['variance_by_band'][b]:.3e}" for n in names) + " |")
    print("| RMS | " + " | ".join(f"{bands[n]['rms']:.4g}" for n in names) + " |")
    print(f"hidden feedforward K S of the realization-state LQR: max |entry| "
          f"{bands['hidden_feedforward_n_per_m']['max_abs']:.3g} N/m")
    return 0


if __name__ == "__main__":
    sys.exit(main())

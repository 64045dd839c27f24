"""Eqs. (2)-(10) of the paper, as printed, as a force-distribution table.

Each printed equation has the form ``m_i q_i_ddot = sum_e s_ie F_e`` with the
element forces ``F_e = k_e d_e + c_e d_e_dot`` of :mod:`railride.vehicle.suspension`.
This module transcribes the coefficients ``s_ie`` from the paper term by
term; it is the second formulation (``formulation="paper"``), kept to show
what the printed equations change against the energy (Lagrange) form, for
which ``s_ie = -d d_e / d q_i``.

Typos in the printed text and how they are resolved here (also listed by
:func:`railride.audit`):

* Eq. (7) reads ``n I_by``: the stray ``n`` is dropped (Eq. 10 reads ``I_by``).
* Eq. (7) uses ``F_2xf``, never defined: read as the front secondary
  longitudinal force ``K_2x(x_b1 + h_2b theta_b1 - x_c + h_2c theta_c) +
  C_2x(...)``, by analogy with Eq. (10) which writes that force out.
* Eq. (7) has an unbalanced brace in the primary longitudinal term: read as
  ``-h_1b {F_x1_w1 + F_x1_w2}``, the grouping Eq. (10) uses for wheels 3, 4.
"""

from __future__ import annotations

import numpy as np

from .._validate import instance_of
from .parameters import VehicleParameters
from .suspension import DOFS, element_names

__all__ = ["paper_force_distribution", "PAPER_TYPOS"]

#: The typos of Eqs. (2)-(10) and the resolution chosen for each.
PAPER_TYPOS = (
    {
        "equation": "7",
        "printed": "n I_by \\ddot{theta}_b1",
        "resolution": "I_b theta_b1_ddot (the stray 'n' dropped; Eq. 10 reads I_by)",
    },
    {
        "equation": "7",
        "printed": "+ h_2b F_2xf",
        "resolution": "F_2xf = K_2x(x_b1 + h_2b theta_b1 - x_c + h_2c theta_c) + C_2x(rates), "
                      "the front secondary longitudinal force, by analogy with Eq. 10",
    },
    {
        "equation": "7",
        "printed": "- h_1b { K_1x(...w1...) + C_1x(...) } + K_1x(...w2...) + C_1x(...) }",
        "resolution": "-h_1b { F_x1_w1 + F_x1_w2 } (unbalanced brace closed as in Eq. 10); "
                      "the literal reading without h_1b on wheel 2 would make the moment "
                      "dimensionally inconsistent (N instead of N m)",
    },
)


def paper_force_distribution(p: VehicleParameters) -> np.ndarray:
    """Return the printed equations' coefficients ``s_ie``, shape (9, 12).

    Rows follow :data:`railride.vehicle.suspension.DOFS`, columns the
    elements of :func:`railride.vehicle.suspension.elements`. Units: [-] for
    translations, [m] for pitch rows (moment arms).

    Parameters
    ----------
    p : VehicleParameters
        The vehicle (geometry ``l_c``, ``l_b``, ``h_2c``, ``h_2b``, ``h_1b``).

    Returns
    -------
    numpy.ndarray
        ``s_ie``, shape (9, 12).
    """
    instance_of("p", p, VehicleParameters)
    lc, lb, h2c, h2b, h1b = p.l_c, p.l_b, p.h_2c, p.h_2b, p.h_1b
    names = element_names()
    col = {n: j for j, n in enumerate(names)}
    row = {n: i for i, n in enumerate(DOFS)}
    s = np.zeros((len(DOFS), len(names)))

    def put(dof, terms):
        for el, coef in terms.items():
            s[row[dof], col[el]] += coef

    put("z_c", {"z2_front": 1, "z2_rear": 1})                                    # Eq. (2)
    put("x_c", {"x2_front": 1, "x2_rear": 1})                                    # Eq. (3)
    put("theta_c", {"z2_front": lc, "z2_rear": -lc,                              # Eq. (4)
                    "x2_front": -h2c, "x2_rear": -h2c})
    put("z_b1", {"z2_front": -1, "z1_w1": 1, "z1_w2": 1})                        # Eq. (5)
    put("x_b1", {"x2_front": -1, "x1_w1": 1, "x1_w2": 1})                        # Eq. (6)
    put("theta_b1", {"z1_w1": lb, "z1_w2": -lb, "x2_front": +h2b,                # Eq. (7)
                     "x1_w1": -h1b, "x1_w2": -h1b})
    put("z_b2", {"z2_rear": -1, "z1_w3": 1, "z1_w4": 1})                         # Eq. (8)
    put("x_b2", {"x2_rear": -1, "x1_w3": 1, "x1_w4": 1})                         # Eq. (9)
    put("theta_b2", {"z1_w3": lb, "z1_w4": -lb, "x2_rear": +h2b,                 # Eq. (10)
                     "x1_w3": -h1b, "x1_w4": -h1b})
    return s

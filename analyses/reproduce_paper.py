"""Reproduce the paper's Tables 4 and 5 and Figures 5-14 (sine on z_w1).

Usage::

    python analyses/reproduce_paper.py [--formulation paper] [--frequency 6.2832] [--json]

Prints the tables beside the paper's values and writes the figures to
``reports/figures/``. Parsing and presentation only: the numbers come from
:func:`railride.paper.reproduction`.
"""

import sys
from pathlib import Path

from railride.cli import main

if __name__ == "__main__":
    out = Path(__file__).resolve().parent.parent / "reports" / "figures"
    argv = sys.argv[1:]
    if "--out" not in argv:
        argv += ["--out", str(out)]
    sys.exit(main(["reproduce", *argv]))

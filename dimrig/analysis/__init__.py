"""Measuring finished runs: what the figures, the chapters and the tests compute from a run's
History (or from the arrays a figure saved), apart from the code that makes the runs.

No experiment imports this package, so editing a measurement recomputes no run: a run's cache
key covers the code its experiment imports and nothing else (`dimrig.runs`;
`tests/test_runs.py` shows it).

- `rope`: the gripper's distance to the cylinder, how fast rho falls, who wins a race over
  seeds (Section V.A, Figs. 2-4);
- `cloth`: the grippers' distance to the table, how the spreading runs ended, why the
  paper-scale cloth stops short, whether the symmetry comes back (Sections V.B-V.D);
- `claims`: which of the paper's claims hold on each engine (chapter 14).
"""

from .claims import claims
from .cloth import COVERS, command_parts, convergence, stall, symmetry_recovery, table_clearance
from .rope import cylinder_clearance, race, winding_speed

__all__ = [
    "COVERS",
    "claims",
    "command_parts",
    "convergence",
    "cylinder_clearance",
    "race",
    "stall",
    "symmetry_recovery",
    "table_clearance",
    "winding_speed",
]

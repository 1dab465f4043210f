"""dimrig: manipulating deformable objects without modelling them (Berenson, IROS 2013).

The algorithm of Section IV, one function per idea:

- geodesic_distances            the natural-state distances D (Section IV.A)
- rigidity                      w(i, g), Eqs. 3-4
- jacobian                      the diminishing-rigidity Jacobian, Eqs. 5-8
- pseudo_inverse                Eq. 9 and footnote 2
- stretching_correction         Algorithm 1, used in Eq. 10
- point_jacobian                GripperPointJacobian of Algorithm 2
- avoid_obstacle                Algorithm 2 with Eqs. 11-13
- clamp_step, apply_twist       Algorithm 3, lines 16-19
- Controller                    the body of Algorithm 3
- run, History, Converged       Algorithm 3 against a world (dimrig.worlds), to convergence
- tasks.Coverage, tasks.Symmetry the tasks of Section V
- tuning                        choosing k online, the paper's future work (Section VI)

These modules import numpy and scipy only: the controller never sees a simulator.
"""

from . import tasks, tuning
from .avoidance import avoid_obstacle
from .controller import Controller
from .jacobian import geodesic_distances, jacobian, point_jacobian, rigidity
from .kinematics import apply_twist, pose_from
from .loop import Converged, History, run
from .solve import clamp_step, pseudo_inverse
from .stretching import strain, stretching_correction

__all__ = [
    "Controller",
    "Converged",
    "History",
    "apply_twist",
    "avoid_obstacle",
    "clamp_step",
    "geodesic_distances",
    "jacobian",
    "point_jacobian",
    "pose_from",
    "pseudo_inverse",
    "rigidity",
    "run",
    "strain",
    "stretching_correction",
    "tasks",
    "tuning",
]

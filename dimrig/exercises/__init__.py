"""Checkers for the chapters' exercises: run the reader's function, say what is wrong.

Each `check_*` calls the reader's function on inputs chosen so that the usual mistakes show
(a transposed block, a flipped sign, the printed misprint of Algorithm 1), compares with
the library's answer, and returns a Feedback that reads as advice, not as a traceback.

- feedback      the harness: Feedback, and calling, shape-checking and grading the answer
- registry      each checked exercise declared once (`@checked`)
- rigidity      chapter 1: geodesic distances (Section IV.A), rigidity (Eqs. 3-4)
- jacobian_blocks  chapter 2: the rotation block (Eq. 6), a held point's velocity (Eq. 5)
- stretching    chapter 3: the stretching correction (Algorithm 1) and the pairs it pulls
- obstacles     chapters 4-5: the null-space projector (Eq. 11), the way out of the nearest
                obstacle (Algorithm 2), the desired displacement
- clamp         chapters 5 and 7: the step clamp of Algorithm 3, as printed and in the
                paper's units
- rope          chapter 6: the cylinder's targets and the coverage task's rho (Section V.A)
- cloth         chapters 7-8: the table's targets, the reflection and a mirrored twist
- strain        chapter 9: the strain, its largest and every pair's (Section V.D)
- bandits       chapter 10: UCB1-Normal's index and choice
- beyond        chapters 11-12: a finite-difference column (forward and central), the chained
                Jacobian, the damped least-squares step
- models        chapter 13: Broyden's update of the adaptive Jacobian, a model's prediction error
- engines       chapter 14: where a held point is, from its offset in its gripper's frame

The teacher's answers are in `dimrig.exercises.solutions`. Importing this package needs
numpy and scipy only: no simulator, no viewer.
"""

from .bandits import check_ucb1_choice, check_ucb1_normal_index
from .beyond import (
    check_central_difference_column,
    check_chained_jacobian,
    check_damped_least_squares,
    check_finite_difference_column,
)
from .clamp import check_clamp_step, check_weighted_clamp
from .cloth import check_mirror_twist, check_reflection, check_turn_column
from .engines import check_held_point, check_mocap_quaternion
from .feedback import Feedback
from .jacobian_blocks import check_point_velocity, check_rotation_block
from .models import check_broyden_update, check_windowed_least_squares
from .obstacles import (
    check_coverage_desired,
    check_escape_direction,
    check_null_space_projector,
)
from .registry import EXERCISES
from .rigidity import check_geodesic_distances, check_rigidity
from .rope import check_approach, check_winding_rho
from .strain import check_opposition, check_strain
from .stretching import check_stretched_pairs, check_stretching_correction

__all__ = [
    "Feedback",
    "check_approach",
    "check_broyden_update",
    "check_central_difference_column",
    "check_chained_jacobian",
    "check_clamp_step",
    "check_coverage_desired",
    "check_damped_least_squares",
    "check_escape_direction",
    "check_finite_difference_column",
    "check_geodesic_distances",
    "check_held_point",
    "check_mirror_twist",
    "check_mocap_quaternion",
    "check_null_space_projector",
    "check_opposition",
    "check_point_velocity",
    "check_reflection",
    "check_rigidity",
    "check_rotation_block",
    "check_strain",
    "check_stretched_pairs",
    "check_stretching_correction",
    "check_turn_column",
    "check_ucb1_choice",
    "check_ucb1_normal_index",
    "check_weighted_clamp",
    "check_winding_rho",
    "check_windowed_least_squares",
]


def __getattr__(name):
    """A checker declared with `registry.checked` in one of this package's modules but not
    imported above (a new exercise's): `exercises.check_...` finds it all the same."""
    for exercise in EXERCISES.values():
        if exercise.checker.__name__ == name:
            return exercise.checker
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

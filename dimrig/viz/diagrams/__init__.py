"""Pictures of the book's ideas, one for each chapter, drawn before the chapter codes the idea.

Each function returns a matplotlib Figure. What a picture shows is computed with the
library's own functions (the rigidity, the Jacobian's blocks, Algorithm 1's correction,
Eq. 13, the clamp, the reflection, the bandit's index, Broyden's update), so a picture cannot
say something the library does not do.
"""

from .beyond import (
    bandit_index,
    broyden_update,
    chained_jacobian,
    finite_differences,
    one_interface,
)
from .experiments import gripper_patch, plane_of_symmetry, two_parts_of_the_command, winding_error
from .method import lever_arm, null_space_blend, rigidity_along_the_object, stretched_pair, the_loop

CHAPTERS = {
    1: rigidity_along_the_object,
    2: lever_arm,
    3: stretched_pair,
    4: null_space_blend,
    5: the_loop,
    6: winding_error,
    7: gripper_patch,
    8: plane_of_symmetry,
    9: two_parts_of_the_command,
    10: bandit_index,
    11: finite_differences,
    12: chained_jacobian,
    13: broyden_update,
    14: one_interface,
}

__all__ = ["CHAPTERS", *(drawing.__name__ for drawing in CHAPTERS.values())]

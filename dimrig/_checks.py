"""Argument checks shared by the public functions.

Every public function of dimrig checks what it is given and raises ValueError naming the
argument and what was expected, so that a mistake in a notebook points at itself instead of
surfacing as a NaN three cells later.
"""

import numpy as np

ROTATION_TOLERANCE = 1e-6
_LAST_ROW = np.array([0.0, 0.0, 0.0, 1.0])
_IDENTITY = np.eye(3)


def finite_array(value, name, shape=None):
    """`value` as a float array, checked to be finite and, if given, of `shape`.

    In `shape`, None stands for any length along that axis.
    """
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        got = type(value).__name__
        raise ValueError(f"{name} must be an array of numbers, got {got}") from None
    if shape is not None and (
        array.ndim != len(shape)
        or any(
            want is not None and have != want for have, want in zip(array.shape, shape, strict=True)
        )
    ):
        expected = "(" + ", ".join("any" if s is None else str(s) for s in shape) + ")"
        raise ValueError(f"{name} must have shape {expected}, got {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be finite, got NaN or inf")
    return array


def points(value, name="points"):
    """A (P, 3) finite array of points with P >= 1."""
    array = finite_array(value, name, (None, 3))
    if len(array) == 0:
        raise ValueError(f"{name} must hold at least one point, got shape {array.shape}")
    return array


def nonnegative(value, name):
    """A finite float >= 0."""
    number = finite_number(value, name)
    if number < 0:
        raise ValueError(f"{name} must be >= 0, got {number}")
    return number


def positive(value, name):
    """A finite float > 0."""
    number = finite_number(value, name)
    if number <= 0:
        raise ValueError(f"{name} must be > 0, got {number}")
    return number


def count(value, name, minimum=1):
    """An integer >= `minimum` (a bool or a float such as 2.5 is refused)."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum}, got {value!r}")
    return int(value)


def finite_number(value, name):
    """A finite float."""
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {value!r}") from None
    if not np.isfinite(number):
        raise ValueError(f"{name} must be finite, got {number}")
    return number


def distance_matrix(D, name="D"):
    """A square, symmetric, non-negative, finite distance matrix with a zero diagonal."""
    D = finite_array(D, name, (None, None))
    if D.shape[0] != D.shape[1] or len(D) == 0:
        raise ValueError(f"{name} must be a non-empty square (P, P) matrix, got shape {D.shape}")
    if np.any(D < 0):
        raise ValueError(f"{name} must hold distances >= 0")
    if not np.allclose(D, D.T, rtol=1e-9, atol=1e-12):
        raise ValueError(f"{name} must be symmetric (D[i, j] == D[j, i])")
    if np.any(np.diag(D) != 0):
        raise ValueError(f"{name} must have a zero diagonal (each point is 0 from itself)")
    return D


def grasp_sets(grasped, n_points, name="grasped"):
    """A list of G >= 1 non-empty integer index arrays, each index in [0, n_points)."""
    if isinstance(grasped, np.ndarray) and grasped.ndim == 1:
        raise ValueError(
            f"{name} must be a list with one index array per gripper, got a flat array; "
            f"for one gripper write [indices]"
        )
    try:
        sets = list(grasped)
    except TypeError:
        raise ValueError(
            f"{name} must be a list with one index array per gripper, got {grasped!r}"
        ) from None
    if not sets:
        raise ValueError(f"{name} must name at least one gripper, got an empty list")
    checked = []
    for g, indices in enumerate(sets):
        array = np.atleast_1d(np.asarray(indices))
        if array.size == 0:
            raise ValueError(f"{name}[{g}] is empty: each gripper must hold at least one point")
        if array.ndim != 1 or not np.issubdtype(array.dtype, np.integer):
            raise ValueError(f"{name}[{g}] must be a 1-D array of integer point indices")
        if array.min() < 0 or array.max() >= n_points:
            raise ValueError(
                f"{name}[{g}] holds indices outside [0, {n_points}): "
                f"min {array.min()}, max {array.max()}"
            )
        checked.append(array.astype(np.intp))
    return checked


def pose(value, name="gripper_pose"):
    """A 4x4 homogeneous transform whose rotation block is a rotation."""
    T = finite_array(value, name, (4, 4))
    _check_rotation(T[None], name)
    return T


def poses(value, n_grippers=None, name="gripper_poses"):
    """A (G, 4, 4) stack of homogeneous transforms, each with a rotation block."""
    T = finite_array(value, name, (n_grippers, 4, 4))
    _check_rotation(T, name)
    return T


def _check_rotation(T, name):
    if np.abs(T[:, 3] - _LAST_ROW).max() > ROTATION_TOLERANCE:
        raise ValueError(f"{name} must have last row [0, 0, 0, 1] (a homogeneous transform)")
    R = T[:, :3, :3]
    orthonormal = np.abs(R.transpose(0, 2, 1) @ R - _IDENTITY).max(axis=(1, 2))
    bad = (orthonormal > ROTATION_TOLERANCE) | (np.linalg.det(R) <= 0)
    if np.any(bad):
        which = int(np.argmax(bad))
        raise ValueError(
            f"{name}: the rotation block of pose {which} is not a rotation "
            f"(expected R^T R = I and det R = +1)"
        )


def dofs(value, name="dofs"):
    """Sorted unique twist components in 0..5, or None for all six."""
    if value is None:
        return np.arange(6)
    array = np.asarray(value)
    if array.ndim != 1 or array.size == 0 or not np.issubdtype(array.dtype, np.integer):
        raise ValueError(f"{name} must be a non-empty sequence of integers in 0..5, got {value!r}")
    if array.min() < 0 or array.max() > 5 or len(np.unique(array)) != len(array):
        raise ValueError(f"{name} must hold distinct twist components in 0..5, got {value!r}")
    return np.sort(array)


def flag(value, name):
    """A bool (numpy's too); a string such as "False" is refused, not read as True."""
    if not isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{name} must be True or False, got {value!r}")
    return bool(value)


def lever(value):
    return choice(value, "lever", ("grasp", "point"))


def choice(value, name, options):
    """`value` if it is one of the strings `options`."""
    if not isinstance(value, str) or value not in options:
        listed = " or ".join(f'"{option}"' for option in options)
        raise ValueError(f"{name} must be {listed}, got {value!r}")
    return value

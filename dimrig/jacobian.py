"""The diminishing-rigidity Jacobian (Section IV.A, Eqs. 3-8) and the gripper point Jacobian.

Points near a gripper move with it as if rigidly attached; farther points move less. The
rigidity w(i, g) = exp(-k d) of point i for gripper g weighs the rigid-body Jacobian of
that point, giving an approximation of dP/dq that needs no model of the object.
"""

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import shortest_path
from scipy.spatial.distance import cdist

from . import _checks
from .kinematics import skew


def geodesic_distances(rest_points, edges=None):
    """The matrix D of geodesic distances in the natural state (Section IV.A).

    With `edges=None` the distance is Euclidean, exact for convex objects (footnote 1) and
    what the lab's code used for a rope laid straight or a cloth laid flat. With `edges`,
    an (E, 2) array of point indices, it is the shortest path along those edges, each
    weighted by its length in `rest_points`: the path "contained in the object".

    >>> D = geodesic_distances([[0, 0, 0], [1, 0, 0], [1, 1, 0]], edges=[[0, 1], [1, 2]])
    >>> float(D[0, 2])
    2.0
    """
    rest = _checks.points(rest_points, "rest_points")
    if edges is None:
        return cdist(rest, rest)
    edges = np.asarray(edges)
    if edges.ndim != 2 or edges.shape[1] != 2 or not np.issubdtype(edges.dtype, np.integer):
        raise ValueError(f"edges must be an (E, 2) integer array of point indices, got {edges!r}")
    if edges.size and (edges.min() < 0 or edges.max() >= len(rest)):
        raise ValueError(f"edges must hold point indices in [0, {len(rest)})")
    # An edge listed twice (each triangle of a mesh lists its sides) must count once: a
    # sparse matrix would add the two lengths.
    edges = np.unique(np.sort(edges, axis=1), axis=0)
    lengths = np.linalg.norm(rest[edges[:, 0]] - rest[edges[:, 1]], axis=1)
    # Zero-length edges would vanish from a sparse matrix; they join coincident points.
    lengths = np.maximum(lengths, np.finfo(float).tiny)
    graph = coo_matrix((lengths, (edges[:, 0], edges[:, 1])), shape=(len(rest), len(rest)))
    D = shortest_path(graph.tocsr(), method="D", directed=False)
    if not np.all(np.isfinite(D)):
        raise ValueError("edges must connect every point to every other (the graph is split)")
    return D


def closest_grasped(D, grasped):
    """c(i, g) of Eq. 3 as indices: (P, G), the grasped point of gripper g nearest to i."""
    columns = [indices[np.argmin(D[:, indices], axis=1)] for indices in grasped]
    return np.stack(columns, axis=1)


def rigidity(D, grasped, k):
    """w(i, g) = exp(-k D[i, c(i, g)]), Eqs. 3-4: (P, G), one column per gripper.

    `grasped` holds one integer index array per gripper (the set C_g). Grasped points have
    w = 1, and w falls with the geodesic distance to the nearest grasped point.

    >>> w = rigidity(geodesic_distances([[0, 0, 0], [1, 0, 0]]), [[0]], k=2.0)
    >>> np.round(w[:, 0], 4).tolist()
    [1.0, 0.1353]
    """
    D = _checks.distance_matrix(D)
    grasped = _checks.grasp_sets(grasped, len(D))
    k = _checks.nonnegative(k, "k")
    return rigidity_unchecked(D, grasped, k)


def rigidity_unchecked(D, grasped, k):
    return np.exp(-k * grasp_distances(D, grasped))


def grasp_distances(D, grasped):
    """(P, G) D[i, c(i, g)]: each point's geodesic distance to gripper g's nearest grasped
    point, the distance that Eq. 4 discounts."""
    return np.stack([D[:, indices].min(axis=1) for indices in grasped], axis=1)


def jacobian(
    points,
    gripper_poses,
    grasped,
    D,
    k,
    *,
    rotation=True,
    rotation_scale=1.0,
    lever="grasp",
):
    """The diminishing-rigidity Jacobian, Eqs. 5-8: (3P, 6G).

    Block (i, g), rows 3i..3i+2 and columns 6g..6g+5, is w(i, g) [I, J_rot] (Eq. 7) with
    J_rot = [R[:,0] x r, R[:,1] x r, R[:,2] x r] (Eq. 6). The lever arm r is
    c(i, g) - v^g as printed when `lever="grasp"` (the grasped point nearest to i, as the
    2013 code did), or p_i - v^g when `lever="point"`, which makes the block the exact
    rigid-body Jacobian of point i when w = 1. The rotation columns are multiplied by
    `rotation_scale` (the cloth experiment's "scaled by 50") and are zero when
    `rotation=False` (the rope experiment).

    With `lever="grasp"` a gripper holding fewer than three grasped points that are not
    on one line gets rotation columns that its translation columns already span: a turn
    about the line through the grasped points moves none of them, so J loses rank and
    Eq. 9 needs the pseudo-inverse's rank-deficient fallback (see `pseudo_inverse`).

    >>> pose = np.eye(4)
    >>> J = jacobian([[0, 0, 0], [1, 0, 0]], [pose], [[0]], np.zeros((2, 2)), 0.0,
    ...              lever="point")
    >>> J[3:6] @ [0, 0, 0, 0, 0, 1.0]        # spin about z: the point at x=1 moves to +y
    array([0., 1., 0.])
    """
    points = _checks.points(points)
    D = _checks.distance_matrix(D)
    if len(D) != len(points):
        raise ValueError(
            f"D must be ({len(points)}, {len(points)}) for {len(points)} points, got {D.shape}"
        )
    grasped = _checks.grasp_sets(grasped, len(points))
    gripper_poses = _checks.poses(gripper_poses, len(grasped))
    k = _checks.nonnegative(k, "k")
    rotation_scale = _checks.nonnegative(rotation_scale, "rotation_scale")
    lever = _checks.lever(lever)
    rotation = _checks.flag(rotation, "rotation")
    lever_points = closest_grasped(D, grasped) if lever == "grasp" else None
    return jacobian_unchecked(
        points,
        gripper_poses,
        rigidity_unchecked(D, grasped, k),
        lever_points,
        rotation,
        rotation_scale,
    )


# [e_c]x for c = x, y, z: Eq. 6 is linear in r, since [r]x = sum_c r_c [e_c]x.
_UNIT_SKEWS = np.stack([skew(unit) for unit in np.eye(3)])


def jacobian_unchecked(
    points, gripper_poses, w, lever_points, rotation, rotation_scale, w_rotation=None
):
    """Eqs. 5-8 for checked arguments; `lever_points` is c(i, g) (P, G) or None for p_i;
    `w_rotation` weighs the rotation columns (None: w, the paper's one rate)."""
    P, G = w.shape
    J = np.zeros((P, 3, G, 6))
    for a in range(3):
        J[:, a, :, a] = w  # Eqs. 5 and 7: w I
    if rotation:
        lever_ends = points[:, None, :] if lever_points is None else points[lever_points]
        r = (lever_ends - gripper_poses[:, :3, 3]).transpose(1, 0, 2)  # (G, P, 3)
        # Eq. 6: column n is R[:, n] x r, so J_rot = -[r]x R = sum_c r_c (-[e_c]x R),
        # one (P, 3) @ (3, 9) product per gripper.
        per_component = -(_UNIT_SKEWS @ gripper_poses[:, None, :3, :3]).reshape(G, 3, 9)
        J_rot = (r @ per_component).reshape(G, P, 3, 3).transpose(1, 2, 0, 3)
        w_rotation = w if w_rotation is None else w_rotation
        J[:, :, :, 3:] = (rotation_scale * w_rotation)[:, None, :, None] * J_rot
    return J.reshape(3 * P, 6 * G)


def point_jacobian(gripper_pose, point):
    """GripperPointJacobian (Algorithm 2, line 8): (3, 6) for a point fixed to the gripper.

    The velocity of a point rigidly attached to the gripper for a twist (v, w) is
    v + (R w) x (p - t) = [I, -[p - t]x R] (v, w): Eqs. 5-7 with w = 1 and the point's own
    lever arm.

    >>> point_jacobian(np.eye(4), [0, 1, 0]) @ [0, 0, 0, 0, 0, 1.0]
    array([-1.,  0.,  0.])
    """
    T = _checks.pose(gripper_pose)
    point = _checks.finite_array(point, "point", (3,))
    return point_jacobian_unchecked(T, point)


def point_jacobian_unchecked(T, point):
    J = np.empty((3, 6))
    J[:, :3] = np.eye(3)
    J[:, 3:] = -skew(point - T[:3, 3]) @ T[:3, :3]  # column n: R[:, n] x (p - t)
    return J

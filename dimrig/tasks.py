"""Tasks: GetTargets, DesiredDisplacement and the alignment error rho (Section V).

A task meets `dimrig.interfaces.Task`: `targets(points)` -> (T, 3), `desired(points,
targets)` -> (P, 3), `error(points, targets)` -> rho and `coverage(points, targets)`, the
fraction of targets covered (NaN for a task without it). `Coverage` is the task of the
rope-winding and cloth-spreading experiments (Sections V.A and V.B); `Matching` gives every
point a target of its own, the simplest task there is; `Symmetry` is the folding task of
Section V.C.
"""

import numpy as np
from scipy.spatial import cKDTree

from . import _checks
from .interfaces import Evaluation, Task


class Coverage(Task):
    """Cover a fixed set of target points with the object (Sections V.A and V.B).

    rho is the sum over targets of the distance to the nearest point of the object. The
    desired displacement of a point is the sum of the vectors from it to every target for
    which it is the nearest point, leaving out the targets already "covered" (nearest point
    within `covered` metres): the object cannot sit inside the surface it covers, and those
    targets still count in rho.

    >>> task = Coverage([[0.0, 1.0, 0.0], [0.0, 0.005, 0.0]], covered=0.01)
    >>> points = np.zeros((1, 3))
    >>> task.desired(points, task.targets(points)).tolist()   # the covered target is ignored
    [[0.0, 1.0, 0.0]]
    >>> round(task.error(points, task.targets(points)), 3)
    1.005
    """

    def __init__(self, targets, covered=0.01):
        self.target_points = _checks.points(targets, "targets")
        self.covered = _checks.nonnegative(covered, "covered")

    def targets(self, points):
        """GetTargets: the fixed targets, whatever the object does."""
        return self.target_points

    def nearest(self, points, targets):
        """(distances, nearest): for each target, the distance to the object's nearest point
        and that point's index: what rho, the desired displacement and the coverage share."""
        points = _checks.points(points)
        targets = _checks.points(targets, "targets")
        return cKDTree(points).query(targets)

    def desired(self, points, targets):
        """DesiredDisplacement: (P, 3), each point pulled toward its uncovered targets."""
        return self._desired(points, targets, *self.nearest(points, targets))

    def _desired(self, points, targets, distances, nearest):
        pulling = distances > self.covered
        pulls = targets[pulling] - points[nearest[pulling]]
        desired = np.zeros_like(points)
        for axis in range(3):
            desired[:, axis] = np.bincount(nearest[pulling], pulls[:, axis], len(points))
        return desired

    def error(self, points, targets):
        """rho: the sum over targets of the distance to the nearest point of the object."""
        return float(self.nearest(points, targets)[0].sum())

    def uncovered(self, points, targets):
        """(U, 3) the targets not covered: no point within `covered` of them."""
        targets = _checks.points(targets, "targets")
        return targets[self.nearest(points, targets)[0] > self.covered]

    def coverage(self, points, targets):
        """The fraction of targets covered (nearest point within `covered`)."""
        return float(np.mean(self.nearest(points, targets)[0] <= self.covered))

    def evaluate(self, points):
        """The four answers for `points` from one nearest-point query (`interfaces.Task`)."""
        points = _checks.points(points)
        targets = self.targets(points)
        distances, nearest = self.nearest(points, targets)
        return Evaluation(
            targets,
            self._desired(points, targets, distances, nearest),
            float(distances.sum()),
            float(np.mean(distances <= self.covered)),
        )


class Matching(Task):
    """Move each point to its own target: desired = T - P, rho = sum_i |t_i - p_i|.

    >>> task = Matching([[1.0, 0.0, 0.0]])
    >>> task.desired(np.zeros((1, 3)), task.targets(None)).tolist()
    [[1.0, 0.0, 0.0]]
    """

    def __init__(self, targets):
        self.target_points = _checks.points(targets, "targets")

    def targets(self, points):
        """GetTargets: the fixed targets, one per point."""
        return self.target_points

    def _check(self, points, targets):
        points = _checks.points(points)
        targets = _checks.finite_array(targets, "targets", points.shape)
        return points, targets

    def desired(self, points, targets):
        """DesiredDisplacement: T - P."""
        points, targets = self._check(points, targets)
        return targets - points

    def error(self, points, targets):
        """rho: the sum of the distances from each point to its target."""
        points, targets = self._check(points, targets)
        return float(np.linalg.norm(targets - points, axis=1).sum())


def reflect(points, plane_point, plane_normal):
    """Mirror (P, 3) points across the plane through `plane_point` with unit `plane_normal`:
    p - 2 ((p - c) . n) n, each point moved twice its signed distance, through the plane.

    >>> reflect(np.array([[2.0, 1.0, 0.0]]), [1.0, 0, 0], [1.0, 0, 0]).tolist()
    [[0.0, 1.0, 0.0]]
    """
    side = (points - np.asarray(plane_point)) @ np.asarray(plane_normal)
    return points - 2.0 * side[:, None] * np.asarray(plane_normal)


class Symmetry(Task):
    """Keep the robot's half of the object the mirror image of the user's (Section V.C).

    The plane of symmetry passes through `plane_point` with unit normal `plane_normal`,
    pointing from the user's side to the robot's; it is fixed, as in the paper. Before the
    task begins the user's half of the natural shape `rest_points` is reflected across the
    plane and each reflected point is matched to the nearest point of the robot's half.
    Points within `tolerance` of the plane belong to neither half.

    GetTargets reflects the sensed user half: T = reflect(P_user). DesiredDisplacement is
    T - P_auto on the matched robot points and zero on the user's half (the robot does not
    disrupt the user's side on purpose). rho is the sum of the distances between each target
    and its matched point.

    >>> rest = np.array([[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    >>> task = Symmetry(rest, plane_point=[0, 0, 0], plane_normal=[1, 0, 0])
    >>> points = np.array([[-1.0, 0.5, 0.0], [1.0, 0.0, 0.0]])   # the user lifted its point
    >>> task.desired(points, task.targets(points)).tolist()
    [[0.0, 0.0, 0.0], [0.0, 0.5, 0.0]]
    """

    def __init__(self, rest_points, plane_point, plane_normal, tolerance=1e-6):
        rest_points = _checks.points(rest_points, "rest_points")
        self.plane_point = _checks.finite_array(plane_point, "plane_point", (3,))
        normal = _checks.finite_array(plane_normal, "plane_normal", (3,))
        if np.linalg.norm(normal) == 0:
            raise ValueError("plane_normal must be a non-zero vector")
        self.plane_normal = normal / np.linalg.norm(normal)
        tolerance = _checks.nonnegative(tolerance, "tolerance")
        side = (rest_points - self.plane_point) @ self.plane_normal
        self.user = np.flatnonzero(side < -tolerance)
        robot = np.flatnonzero(side > tolerance)
        if len(self.user) == 0 or len(robot) == 0:
            raise ValueError("rest_points must have points on both sides of the plane")
        self.n_points = len(rest_points)
        reflected = self.reflect(rest_points[self.user])
        self.match = robot[cKDTree(rest_points[robot]).query(reflected)[1]]

    def reflect(self, points):
        """Mirror points across the plane of symmetry."""
        return reflect(points, self.plane_point, self.plane_normal)

    def _check(self, points, targets):
        points = _checks.points(points)
        if len(points) != self.n_points:
            raise ValueError(f"points must have {self.n_points} rows, got {len(points)}")
        targets = _checks.finite_array(targets, "targets", (len(self.user), 3))
        return points, targets

    def targets(self, points):
        """GetTargets: the sensed user half reflected, one target per user point."""
        points = _checks.points(points)
        return self.reflect(points[self.user])

    def distances(self, points, targets):
        """(len(user),) the distance from each target to its matched robot point."""
        points, targets = self._check(points, targets)
        return np.linalg.norm(targets - points[self.match], axis=1)

    def desired(self, points, targets):
        """DesiredDisplacement: T - P_auto on the matched robot points, zero elsewhere."""
        points, targets = self._check(points, targets)
        desired = np.zeros_like(points)
        np.add.at(desired, self.match, targets - points[self.match])
        return desired

    def error(self, points, targets):
        """rho: the sum of the distances between the targets and their matched points."""
        return float(self.distances(points, targets).sum())

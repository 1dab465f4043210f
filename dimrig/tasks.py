"""Tasks: GetTargets, DesiredDisplacement and the alignment error rho (Section V).

A task has `targets(points)` -> (T, 3), `desired(points, targets)` -> (P, 3) and
`error(points, targets)` -> rho. `Coverage` is the task of the rope-winding and
cloth-spreading experiments (Sections V.A and V.B); `Matching` gives every point a target of
its own, the simplest task there is (and the shape of the folding task of Section V.C).
"""

import numpy as np
from scipy.spatial import cKDTree

from . import _checks


class Coverage:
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

    def _nearest(self, points, targets):
        points = _checks.points(points)
        targets = _checks.points(targets, "targets")
        distances, nearest = cKDTree(points).query(targets)
        return points, targets, distances, nearest

    def desired(self, points, targets):
        """DesiredDisplacement: (P, 3), each point pulled toward its uncovered targets."""
        points, targets, distances, nearest = self._nearest(points, targets)
        pulling = distances > self.covered
        pulls = targets[pulling] - points[nearest[pulling]]
        desired = np.zeros_like(points)
        for axis in range(3):
            desired[:, axis] = np.bincount(nearest[pulling], pulls[:, axis], len(points))
        return desired

    def error(self, points, targets):
        """rho: the sum over targets of the distance to the nearest point of the object."""
        return float(self._nearest(points, targets)[2].sum())

    def coverage(self, points, targets):
        """The fraction of targets covered (nearest point within `covered`)."""
        return float(np.mean(self._nearest(points, targets)[2] <= self.covered))


class Matching:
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

"""Correcting for excessive stretching (Section IV.B, Algorithm 1, Eq. 10).

D holds the largest distance each pair of points may take (their geodesic distance in the
natural state). Where the sensed distance E_ij exceeds D_ij by more than lambda, both
points are asked to move toward each other.
"""

import numpy as np
from scipy.spatial.distance import pdist

from . import _checks


class StretchLimits:
    """The pairs' rest distances D and tolerance lambda, prepared once for many calls.

    `StretchLimits(D, lam).correction(points)` is `stretching_correction(points, D, lam)`,
    Algorithm 1: the controller builds one and calls it every iteration, so the O(P^2)
    preparation of D is not repeated.
    """

    def __init__(self, D, lam):
        D = _checks.distance_matrix(D)
        self.lam = _checks.nonnegative(lam, "lam")
        self.n_points = len(D)
        self.i, self.j = np.triu_indices(self.n_points, k=1)
        self.i, self.j = self.i.astype(np.int32), self.j.astype(np.int32)
        self.rest = D[self.i, self.j]
        # Compare squared lengths, so that only the few stretched pairs need a square root.
        self.limit_squared = (self.rest + self.lam) ** 2

    def _check(self, points):
        points = _checks.points(points)
        if len(points) != self.n_points:
            raise ValueError(f"points must have {self.n_points} rows to match D, got {len(points)}")
        return points

    def correction(self, points):
        """StretchingCorrection, Algorithm 1, for these limits: see `stretching_correction`."""
        points = self._check(points)
        correction = np.zeros(3 * self.n_points)
        if self.n_points < 2:
            return correction.reshape(-1, 3)
        stretched = np.flatnonzero(pdist(points, "sqeuclidean") > self.limit_squared)
        if len(stretched) == 0:
            return correction.reshape(-1, 3)
        i, j = self.i[stretched], self.j[stretched]
        offset = points[j] - points[i]
        excess = np.sqrt(np.einsum("ij,ij->i", offset, offset)) - self.rest[stretched]
        half_pull = 0.5 * excess[:, None] * offset  # Algorithm 1, lines 6-8: +v/2 to i, -v/2 to j
        components = 3 * np.concatenate([i, j])[:, None] + np.arange(3)
        pulls = np.concatenate([half_pull, -half_pull])
        correction += np.bincount(components.ravel(), pulls.ravel(), 3 * self.n_points)
        return correction.reshape(-1, 3)

    def strain(self, points):
        """The largest relative stretch max (E_ij - D_ij) / D_ij over pairs with D_ij > 0."""
        return self.most_stretched(points)[2]

    def most_stretched(self, points):
        """(i, j, strain): the pair i < j of largest (E_ij - D_ij) / D_ij among pairs with
        D_ij > 0, and that strain ((0, 0, 0.0) when no pair is apart at rest)."""
        points = self._check(points)
        apart = np.flatnonzero(self.rest > 0)
        if len(apart) == 0:
            return 0, 0, 0.0
        E = pdist(points)[apart]
        strains = (E - self.rest[apart]) / self.rest[apart]
        pair = apart[np.argmax(strains)]
        return int(self.i[pair]), int(self.j[pair]), float(strains.max())


def stretching_correction(points, D, lam):
    """StretchingCorrection, Algorithm 1: (P, 3) displacements that undo excessive stretching.

    For every pair with Delta_ij = E_ij - D_ij > lam, v = Delta_ij (p_j - p_i) is split
    between the two points: p_i gets +v/2, p_j gets -v/2, so both move toward each other,
    by an amount that grows with the excess. The direction is not normalised.

    Misprint: Algorithm 1 prints the condition "Delta_ij - lambda < 0", which would fire on
    every pair that is *not* stretched and push points apart. This fires on
    Delta_ij - lambda > 0, as the paper's text and the 2013 code do (book/notes.md, 'Misprints').

    >>> from dimrig import geodesic_distances
    >>> D = geodesic_distances([[0, 0, 0], [1, 0, 0]])
    >>> stretching_correction([[0, 0, 0], [1.5, 0, 0]], D, lam=0.1)
    array([[ 0.375,  0.   ,  0.   ],
           [-0.375,  0.   ,  0.   ]])
    """
    return StretchLimits(D, lam).correction(points)


def strain(points, D):
    """The largest relative stretch max (E_ij - D_ij) / D_ij over pairs with D_ij > 0.

    0 for an object at its natural lengths, 0.1 when some pair is 10 % longer than it may
    be, and negative when every pair is closer than its rest distance (slack).

    >>> from dimrig import geodesic_distances
    >>> strain([[0, 0, 0], [1.1, 0, 0]], geodesic_distances([[0, 0, 0], [1, 0, 0]]))
    0.1...
    """
    return StretchLimits(D, 0.0).strain(points)

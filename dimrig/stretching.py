"""Correcting for excessive stretching (Section IV.B, Algorithm 1, Eq. 10).

D holds the largest distance each pair of points may take (their geodesic distance in the
natural state). Where the sensed distance E_ij exceeds D_ij by more than lambda, both
points are asked to move toward each other.
"""

import numpy as np

from . import _checks


class StretchLimits:
    """The pairs' rest distances D and tolerance lambda, prepared once for many calls.

    `StretchLimits(D, lam).correction(points)` is `stretching_correction(points, D, lam)`,
    Algorithm 1: the controller builds one and calls it every iteration.

    Every pair is looked at, as Algorithm 1 does, a block of rows at a time (`block_bytes`
    of working memory, so that a block stays in the processor's cache and a P = 10 000 cloth
    needs no P^2 temporary). A block's squared distances are one matrix product,
    [-2 p_i, |p_i|^2, 1] . [p_j, 1, |p_j|^2]; they are compared with (D + lambda)^2, kept
    with +inf below the diagonal so that each pair counts once; and the pulls are summed by
    two more products, Sum_j w_ij (p_j - p_i) = (W p)_i - (Sum_j w_ij) p_i. A block found
    stretched is not tested on squared lengths at the next call (the cloth that sags past
    lambda stays so). Kept: D, its limits squared and 1 / D^2 (for the strain), 24 P^2 bytes.
    """

    def __init__(self, D, lam, block_bytes=2**18):
        D = _checks.distance_matrix(D)
        self.lam = _checks.nonnegative(lam, "lam")
        self.n_points = len(D)
        self.rows = max(1, min(self.n_points, int(block_bytes) // (8 * self.n_points)))
        self.D = np.ascontiguousarray(D, dtype=float)
        below = np.tri(self.n_points, dtype=bool)  # the diagonal and the pairs seen already
        # the limits squared and 1 / D^2, with the pairs below the diagonal ruled out
        self.limit_squared = np.where(below, np.inf, (self.D + self.lam) ** 2)
        with np.errstate(divide="ignore"):
            self.inverse_squared = np.where(below | (D == 0), 0.0, 1.0 / D**2)
        self.upper = np.triu(np.ones((self.rows, self.rows), dtype=bool), k=1)  # j > i
        self._stretched = np.zeros(-(-self.n_points // self.rows), dtype=bool)

    def _check(self, points):
        points = _checks.points(points)
        if len(points) != self.n_points:
            raise ValueError(f"points must have {self.n_points} rows to match D, got {len(points)}")
        return points

    def _squared_distances(self, points):
        """(a, b, [centred points, 1], E^2): for each block of rows a:b, E^2[r, c] is the squared
        distance of the pair (a + r, a + c), over the columns a:. The points are centred on
        their mean first, which keeps the rounding of E far below lambda."""
        p = points - points.mean(axis=0)
        squared = np.einsum("ij,ij->i", p, p)
        ones = np.ones(self.n_points)
        left = np.c_[-2.0 * p, squared, ones]
        right = np.c_[p, ones, squared]
        with_ones = np.c_[p, ones]  # for the pulls' products: (W p, Sum_j w_ij) at once
        for a in range(0, self.n_points, self.rows):
            b = min(self.n_points, a + self.rows)
            yield a, b, with_ones, left[a:b] @ right[a:].T

    def correction(self, points):
        """StretchingCorrection, Algorithm 1, for these limits: see `stretching_correction`."""
        points = self._check(points)
        # per point, (Sum_j w_ij p_j, Sum_j w_ij) over its pairs as i, and over its pairs as j
        sums = np.zeros((self.n_points, 4))
        for block, (a, b, p1, e2) in enumerate(self._squared_distances(points)):
            # the quick test on squared lengths, where the last call found nothing stretched
            if not self._stretched[block] and not (e2 > self.limit_squared[a:b, a:]).any():
                continue
            with np.errstate(invalid="ignore"):  # a -1e-17 for two coincident points: unused
                delta = np.sqrt(e2, out=e2)
            delta -= self.D[a:b, a:]  # Delta_ij = E_ij - D_ij
            stretched = delta > self.lam
            own = slice(0, b - a)  # the block's own square, where only j > i are new pairs
            stretched[:, own] &= self.upper[: b - a, : b - a]
            self._stretched[block] = stretched.any()
            if not self._stretched[block]:
                continue
            if stretched[:, b - a :].all():  # every pair stretched, as in a sagging cloth
                weight = delta
                weight[:, own] = np.where(stretched[:, own], delta[:, own], 0.0)
            else:
                weight = np.where(stretched, delta, 0.0)
            sums[a:b] += weight @ p1[a:]  # the block's rows: (W p, Sum_j w_ij)
            sums[a:] += weight.T @ p1[a:b]  # its columns: (W^T p, Sum_i w_ij)
        p = p1[:, :3]
        # Algorithm 1, lines 6-8: v = Delta (p_j - p_i), +v/2 to i and -v/2 to j
        return 0.5 * (sums[:, :3] - sums[:, 3:] * p)

    def strain(self, points):
        """The largest relative stretch max (E_ij - D_ij) / D_ij over pairs with D_ij > 0."""
        return self.most_stretched(points)[2]

    def most_stretched(self, points):
        """(i, j, strain): the pair i < j of largest (E_ij - D_ij) / D_ij among pairs with
        D_ij > 0, and that strain ((0, 0, 0.0) when no pair is apart at rest). The largest
        strain is the largest E_ij^2 / D_ij^2, so no square root is taken but one."""
        points = self._check(points)
        best, pair = -1.0, (0, 0)
        for a, b, _, e2 in self._squared_distances(points):
            inverse = self.inverse_squared[a:b, a:]
            ratio = np.multiply(e2, inverse, out=e2)
            r, c = np.unravel_index(np.argmax(ratio), ratio.shape)
            if inverse[r, c] == 0:  # every pair of the block collapsed (or none apart at rest)
                ratio[inverse == 0] = -np.inf
                r, c = np.unravel_index(np.argmax(ratio), ratio.shape)
            if inverse[r, c] > 0 and ratio[r, c] > best:
                best, pair = ratio[r, c], (int(a + r), int(a + c))
        if best < 0:
            return 0, 0, 0.0
        i, j = pair
        rest = 1.0 / np.sqrt(self.inverse_squared[i, j])
        return i, j, float(np.linalg.norm(points[j] - points[i]) / rest - 1.0)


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

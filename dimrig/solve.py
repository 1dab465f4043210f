"""The pseudo-inverse of Eq. 9 and the step clamp of Algorithm 3 (lines 16-18)."""

import numpy as np
from scipy.linalg import lapack

from . import _checks

# A^T A (A A^T for a wide A) counts as singular when LAPACK's estimate of its reciprocal
# condition number is below this: the normal equations would amplify rounding by > 1e10.
RANK_TOLERANCE = 1e-10
# Damping of the fallback, relative to the size of A^T A, so that it does not depend on units.
DAMPING = 1e-8


def pseudo_inverse(A, *, rank_tolerance=RANK_TOLERANCE, damping=DAMPING):
    """A+ for Eq. 9 (qdot = J+ Pdot) and Eq. 11 (J_p+).

    Footnote 2 writes A+ = (A^T A)^-1 A^T "for any matrix A"; that holds only when A has
    full column rank. So: a tall A of full column rank gets exactly (A^T A)^-1 A^T; a wide A
    of full row rank gets A^T (A A^T)^-1 (the Moore-Penrose inverse, which Eq. 11 needs for
    the 3 x 6 point Jacobian); a rank-deficient A (say, a huge k leaves only the grasped
    points with any weight) gets the damped least-squares inverse (A^T A + mu^2 I)^-1 A^T,
    which is finite and bounded, never NaN. "Rank-deficient" means that the Cholesky
    factorisation of A^T A fails or that LAPACK's estimate of its reciprocal condition
    number is below `rank_tolerance` (so A itself is treated as singular beyond a
    condition number of about 1e5); mu^2 = damping * |A^T A|_1 then.

    >>> A = np.array([[1.0, 0.0], [0.0, 2.0], [0.0, 0.0]])
    >>> pseudo_inverse(A)
    array([[1. , 0. , 0. ],
           [0. , 0.5, 0. ]])
    """
    A = _checks.finite_array(A, "A", (None, None))
    if A.size == 0:
        raise ValueError(f"A must have at least one row and one column, got shape {A.shape}")
    rank_tolerance = _checks.nonnegative(rank_tolerance, "rank_tolerance")
    damping = _checks.positive(damping, "damping")
    # Scaled to a largest entry of 1 first, so that A^T A neither underflows nor overflows;
    # (A / s)+ / s = A+. The controller's own calls skip this: its J is of order 1 already.
    scale = np.abs(A).max()
    if scale == 0.0:
        return np.zeros(A.T.shape)
    inverse = apply_pseudo_inverse(A / scale, np.eye(A.shape[0]), rank_tolerance, damping)
    return inverse / scale


def apply_pseudo_inverse(A, B, rank_tolerance=RANK_TOLERANCE, damping=DAMPING):
    """A+ @ B, solved from the normal equations without forming A+ (B: vector or matrix).

    LAPACK is called directly: for the 12 x 12 systems of a step, numpy's wrappers cost
    more than the arithmetic.
    """
    wide = A.shape[0] < A.shape[1]
    gram = A @ A.T if wide else A.T @ A
    size = np.abs(gram).sum(axis=0).max()  # the 1-norm, which dpocon needs
    if size == 0.0:
        return np.zeros((A.shape[1],) + np.shape(B)[1:])
    rhs = B if wide else A.T @ B
    factor, failed = lapack.dpotrf(gram)
    if failed or lapack.dpocon(factor, size)[0] < rank_tolerance:
        damped = gram + damping * size * np.eye(len(gram))
        factor, failed = lapack.dpotrf(damped)
        if failed:
            raise np.linalg.LinAlgError("the damped normal equations are not positive definite")
    solution, _ = lapack.dpotrs(factor, rhs)
    return A.T @ solution if wide else solution


def clamp_step(qdot, alpha, weights=None):
    """Algorithm 3, lines 16-18: if |qdot| > alpha then qdot <- alpha qdot / |qdot|.

    The norm is taken over the whole command, all grippers and all six components at once,
    as printed; the direction is kept, only the length is capped. `weights` (broadcast
    against qdot) scale each component in the norm alone: the paper's lengths were Bullet
    units of 5 cm, so in metres its clamp counted a radian as 0.05 m (`Controller`'s
    `radian_length`).

    >>> clamp_step([3.0, 4.0], 1.0)
    array([0.6, 0.8])
    >>> clamp_step([3.0, 4.0], 1.0, weights=[1.0, 0.0])   # only the first counted: 3 -> 1
    array([1.        , 1.33333333])
    """
    qdot = _checks.finite_array(qdot, "qdot")
    alpha = _checks.positive(alpha, "alpha")
    if weights is not None:
        weights = _checks.finite_array(weights, "weights")
        if np.any(weights < 0):
            raise ValueError("weights must be non-negative")
        try:
            np.broadcast_to(weights, qdot.shape)
        except ValueError:
            raise ValueError(
                f"weights of shape {weights.shape} must broadcast against qdot {qdot.shape}"
            ) from None
    return clamp_step_unchecked(qdot, alpha, weights)


def clamp_step_unchecked(qdot, alpha, weights=None):
    length = np.linalg.norm(qdot if weights is None else qdot * weights)
    return qdot * (alpha / length) if length > alpha else qdot

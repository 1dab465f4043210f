"""The cloth's runs measured (Sections V.B-V.D; chapters 7-9): how close the grippers came to
the table, how the spreading runs ended, why the paper-scale cloth stops short (what the task
and Algorithm 1 each ask of the grippers), and whether the symmetry comes back."""

import numpy as np

from .. import _checks
from ..controller import Controller
from ..experiments.cloth import CLOTH_SIZE, PAPER_SCALE, corner_patch
from ..jacobian import geodesic_distances
from ..loop import Converged
from ..params import CLOTH_SPREADING
from ..scenes import GRIPPER_RADIUS, TABLE_HALF, TABLE_TOP, flat_grid, table_targets
from ..solve import apply_pseudo_inverse
from ..tasks import Coverage

COVERS = 0.85  # a cloth covers the table, as the paper's did, when 85 % of its targets are


def table_clearance(history, half=TABLE_HALF, top=TABLE_TOP, gripper_radius=GRIPPER_RADIUS):
    """(T, G) the distance from each gripper's sphere to the table box, from the geometry
    (negative inside it): an independent check of Bullet's closest points."""
    centres = history.gripper_poses[:, :, :3, 3]
    low = np.array([-half, -half, 0.0])
    high = np.array([half, half, top])
    outside = np.linalg.norm(np.maximum(np.maximum(low - centres, centres - high), 0.0), axis=-1)
    inside = np.minimum(np.max(np.maximum(low - centres, centres - high), axis=-1), 0.0)
    return outside + inside - gripper_radius


def convergence(histories):
    """The sentence on how a figure's runs (their Histories) ended, by the book's one rule
    (`loop.Converged`): where each run to convergence stopped, or whether fixed-length runs
    had converged."""
    rule = Converged()
    said = (
        f"converged meaning that, once it has gained {100 * rule.gain:.0f} point on its start, "
        f"the best coverage of the last {rule.window} iterations is less than "
        f"{100 * rule.gain:.0f} point above the best before them"
    )
    ends = [rule.at(h.coverage) for h in histories]
    lengths = [len(h) for h in histories]
    if all(end == length for end, length in zip(ends, lengths, strict=True)):
        return f"every run stopped when it converged ({said}), at iterations " + ", ".join(
            str(length) for length in lengths
        )
    converged = [end for end in ends if end is not None]
    return (
        f"{len(converged)} of {len(histories)} runs had converged by their {max(lengths)} "
        f"iterations ({said}"
        + (f"; at iterations {', '.join(map(str, converged))}" if converged else "")
        + ")"
    )


def command_parts(points, gripper_poses, lam=CLOTH_SPREADING.lam, covered=PAPER_SCALE["covered"]):
    """(from the task, from Algorithm 1): the spreading controller's twists (G, 6) at one
    state of a run, from the task's desired displacement alone and from the stretching
    correction alone, before avoidance and the clamp (Eq. 10 is linear in the two). Their
    sum is what Eq. 10 asks for; opposite and equal, they leave the grippers still."""
    n = round(np.sqrt(len(points)))
    grasped = [corner_patch(n, corner) for corner in (n * (n - 1), n * n - 1)]
    params = CLOTH_SPREADING.varied(lam=lam, beta=0.0, alpha=1.0)  # J and Algorithm 1 alone
    controller = Controller(geodesic_distances(flat_grid(n, CLOTH_SIZE)), grasped, params)
    task = Coverage(table_targets(), covered=covered)
    desired = task.desired(points, task.targets(points))
    correction = controller.stretch_limits.correction(points)
    J = controller.jacobian(points, gripper_poses)
    return tuple(
        apply_pseudo_inverse(J, np.asarray(wanted, dtype=float).ravel()).reshape(-1, 6)
        for wanted in (desired, correction)
    )


def stall(history, lam=CLOTH_SPREADING.lam, covered=PAPER_SCALE["covered"], last=100):
    """How a run's grippers end: per gripper, the net distance moved over the `last`
    iterations and the length of the path (metres), and, at the last state, the cosine
    between the twists the task (targets covered within `covered`) and Algorithm 1 ask for
    (-1: they cancel)."""
    positions = history.gripper_poses[-last:, :, :3, 3]
    net = np.linalg.norm(positions[-1] - positions[0], axis=1)
    path = np.linalg.norm(np.diff(positions, axis=0), axis=2).sum(axis=0)
    from_task, from_correction = command_parts(
        history.points[-1], history.gripper_poses[-1], lam, covered
    )
    a, b = from_task.ravel(), from_correction.ravel()
    cosine = float(a @ b / max(np.linalg.norm(a) * np.linalg.norm(b), 1e-300))
    return net, path, cosine


def symmetry_recovery(errors):
    """Section V.D's "the symmetry preservation is re-established", measured on a run's rho:
    (end / start, the share of the rise to its peak undone by the end, a verdict). We call it
    re-established when rho ends within twice its start, mostly re-established when at least
    90 % of the rise is undone but not that, and not re-established otherwise.

    >>> symmetry_recovery([0.1, 2.0, 0.15])[2]
    're-established'
    """
    errors = _checks.finite_array(errors, "errors")
    if errors.ndim != 1 or len(errors) < 2 or errors[0] <= 0:
        raise ValueError("errors must be a run's rho, at least two values, starting above 0")
    ratio = errors[-1] / errors[0]
    rise = errors.max() - errors[0]
    undone = (errors.max() - errors[-1]) / rise if rise > 0 else 1.0
    if ratio <= 2.0:
        verdict = "re-established"
    elif undone >= 0.9:
        verdict = "mostly re-established"
    else:
        verdict = "not re-established"
    return float(ratio), float(undone), verdict

"""Why the paper-scale cloth stops short (chapter 7): what the task and Algorithm 1 each ask
of the grippers at a state of a run, and how the grippers end. Analysis of runs, not a run:
no experiment imports it, so editing it recomputes nothing (`dimrig.runs`)."""

import numpy as np

from .. import Controller, geodesic_distances
from ..params import CLOTH_SPREADING
from ..scenes import flat_grid, table_targets
from ..solve import apply_pseudo_inverse
from ..tasks import Coverage
from .cloth import CLOTH_SIZE, PAPER_SCALE, corner_patch


def command_parts(points, gripper_poses, lam=CLOTH_SPREADING.lam, covered=PAPER_SCALE["covered"]):
    """(from the task, from Algorithm 1): the spreading controller's twists (G, 6) at one
    state of a run, from the task's desired displacement alone and from the stretching
    correction alone, before avoidance and the clamp (Eq. 10 is linear in the two). Their
    sum is what Eq. 10 asks for; opposite and equal, they leave the grippers still."""
    n = round(np.sqrt(len(points)))
    grasped = [corner_patch(n, corner) for corner in (n * (n - 1), n * n - 1)]
    params = CLOTH_SPREADING.varied(lam=lam, beta=0.0, alpha=1.0)  # J and Algorithm 1 alone
    controller = Controller(
        geodesic_distances(flat_grid(n, CLOTH_SIZE)), grasped, **params.options()
    )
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

"""Figs. 6 and 8: with the user, collaborative folding (chapter 8) and the stretching
compensation (chapter 9)."""

import numpy as np

from ..params import COLLABORATIVE
from .figure_runs import experiment_run, varied
from .output import save

# The scripted user's pace in Fig. 6, full and quick: (its pause after each move in
# iterations, its speed in metres an iteration); quick is twice the speed, half the pauses.
USER_PACE = {False: (40, 0.003), True: (20, 0.006)}


def fig6_runs(quick):
    """The collaborative folding, once, at the user's pace spelled out."""
    pause, speed = USER_PACE[bool(quick)]
    return {"folding": experiment_run("collaborative_folding", quick, pause=pause, speed=speed)}


def fig8_runs(quick):
    """The stretching compensation, with the correction and without (one length only: the
    whole plan takes about 200 iterations)."""
    return {
        flag: experiment_run(
            "stretching_compensation", quick, **varied(COLLABORATIVE, correction=flag)
        )
        for flag in (True, False)
    }


def _pauses(history, users=2, shortest=5):
    """(first, last) iteration of each pause of the user: its commands zero for at least
    `shortest` iterations."""
    still = np.r_[False, np.all(history.commands[:, :users] == 0, axis=(1, 2)), False]
    starts = np.flatnonzero(~still[:-1] & still[1:])
    ends = np.flatnonzero(still[:-1] & ~still[1:]) - 1
    return [(int(a), int(b)) for a, b in zip(starts, ends, strict=True) if b - a + 1 >= shortest]


def _symmetry(history):
    """The task of Sections V.C-D for a run's cloth: its first frame, flattened, is matched
    as the natural state would be (the cloth and its mesh are mirror-symmetric)."""
    from ..tasks import Symmetry

    return Symmetry(history.points[0] * [1, 1, 0], [0, 0, 0], [1, 0, 0], tolerance=1e-3)


def draw_fig6(out, quick, results):
    """Fig. 6: the collaborative folding, with the plane of symmetry and the robot's points
    coloured by the distance to their match; and a replay page."""
    from ..viz.replay import save_replay
    from ..viz.snapshots import (
        USER_AND_ROBOT,
        USER_AND_ROBOT_LEGEND,
        snapshot_strip,
        symmetry_marks,
    )

    history = results["folding"]
    n = round(np.sqrt(history.points.shape[1]))
    task = _symmetry(history)
    spans = _pauses(history)
    pauses = [end for _, end in spans]
    frames = [0, pauses[0] // 2, *pauses, len(history) - 1]

    fig = snapshot_strip(
        history,
        sorted(set(frames)),
        grid=n,
        gripper_colors=USER_AND_ROBOT,
        decorate=symmetry_marks(task),
        elevation=50,
        azimuth=-100,
    )
    png = save(fig, out / "fig6-collaborative-folding.png")
    data = out / "fig6-collaborative-folding.npz"
    np.savez_compressed(data, errors=history.errors, frames=np.array(frames))
    replay = save_replay(
        out / "fig6-collaborative-folding-replay.html",
        history,
        every=4,
        grid=n,
        gripper_colors=USER_AND_ROBOT,
        legend=USER_AND_ROBOT_LEGEND,
        azimuth=-100,
        elevation=40,
    )
    pairs = len(task.match)
    gaps = [1000 * history.errors[p] / pairs for p in pauses]
    settled = ", ".join(f"{history.errors[p]:.2f}" for p in pauses)
    shows = (
        f"{n} x {n} cloth, two folds and the hand-off in {len(history)} iterations: rho (sum "
        f"over {pairs} matched pairs) at most {history.errors.max():.2f} m, and {settled} m at "
        f"the ends of the user's {len(pauses)} pauses (a mean gap of "
        + ", ".join(f"{gap:.0f}" for gap in gaps)
        + " mm a pair)"
    )
    change = [history.errors[end] - history.errors[start] for start, end in spans]
    differs = (
        f"the paper reports the error low once the user has aligned the grippers for the first "
        f"re-grasp (its frame 5); ours at the end of that pause is {gaps[0]:.0f} mm a pair "
        f"(rho {history.errors[pauses[0]]:.2f} m, against {history.errors.max():.2f} m at "
        f"most); over each pause rho changes by "
        + ", ".join(f"{delta:+.2f}" for delta in change)
        + " m (negative: the robot caught up); translation only (`collaborative_cloth` says why)"
    )
    return [png, data, replay], shows, differs


def _most_stretched_side(history, size=0.5):
    """Where the pair of largest strain lies, at the iteration of the largest strain: "the
    user's side" (x < 0 at rest), "the robot's side" or "both sides"."""
    from ..jacobian import geodesic_distances
    from ..scenes import flat_grid
    from ..stretching import StretchLimits

    n = round(np.sqrt(history.points.shape[1]))
    rest = flat_grid(n, size, corner=(-size / 2, -size / 2))
    limits = StretchLimits(geodesic_distances(rest), 0.0)
    i, j, _ = limits.most_stretched(history.points[int(np.argmax(history.stretch))])
    user = rest[[i, j], 0] < 0
    return (
        "the user's side" if user.all() else "the robot's side" if not user.any() else "both sides"
    )


def _fig8_differs(runs, n, size=0.5):
    """Section V.D's two claims against our runs: symmetry re-established, stretching held."""
    from ..analysis import symmetry_recovery

    rho = runs[True].errors
    pairs = len(_symmetry(runs[True]).match)
    ratio, undone, verdict = symmetry_recovery(rho)
    verdict += f" ({100 * undone:.0f} % of the rise undone by the end)"
    allowed = COLLABORATIVE.lam / (
        size / (n - 1)
    )  # the strain lambda allows between neighbouring nodes
    strain = runs[True].stretch.max()
    return (
        f"the paper says symmetry preservation is re-established once the user's gripper comes "
        f"back; ours: rho {rho[0]:.2f} m at the start ({1000 * rho[0] / pairs:.1f} mm a pair), "
        f"{rho.max():.2f} m at its peak, {rho[-1]:.2f} m at the end ({1000 * rho[-1] / pairs:.1f} "
        f"mm a pair, {ratio:.1f} times the start; without the correction it ends at "
        f"{runs[False].errors[-1]:.2f} m): {verdict}. The correction keeps the largest strain to "
        f"{100 * strain:.0f} % (without it {100 * runs[False].stretch.max():.0f} %), "
        f"{strain / allowed:.1f} times what lambda allows between neighbouring nodes "
        f"({100 * allowed:.0f} %); at its most, the most stretched pair is on "
        f"{_most_stretched_side(runs[True], size)}"
    )


def draw_fig8(out, quick, results):
    """Fig. 8: the stretching compensation, snapshots with the correction, and the largest
    strain over time with and without it."""
    import matplotlib.pyplot as plt

    from ..viz.replay import save_replay
    from ..viz.snapshots import (
        USER_AND_ROBOT,
        USER_AND_ROBOT_LEGEND,
        snapshot_strip,
        symmetry_marks,
    )

    runs = results  # by correction: with it (True) and without
    history = runs[True]
    pulled = int(np.argmin(history.gripper_poses[:, 1, 0, 3]))  # the user's farthest pull
    frames = [0, pulled // 2, pulled, (pulled + len(history)) // 2, len(history) - 1]
    n = round(np.sqrt(history.points.shape[1]))
    fig = snapshot_strip(
        history,
        frames,
        grid=n,
        gripper_colors=USER_AND_ROBOT,
        decorate=symmetry_marks(_symmetry(history)),
        elevation=50,
        azimuth=-100,
    )
    png = save(fig, out / "fig8-stretching-compensation.png")
    fig, ax = plt.subplots(figsize=(6, 3.5))
    for flag, style in ((True, "-"), (False, "--")):
        label = "with the correction" if flag else "without"
        ax.plot(100 * runs[flag].stretch, style, color="k", label=label)
    ax.set_xlabel("iteration")
    ax.set_ylabel("largest strain (E - D) / D (%)")
    ax.legend()
    fig.tight_layout()
    strain = save(fig, out / "fig8-stretching-strain.png", dpi=120)
    data = out / "fig8-stretching-compensation.npz"
    np.savez_compressed(
        data,
        with_correction=runs[True].stretch,
        without=runs[False].stretch,
        errors_with_correction=runs[True].errors,
        errors_without=runs[False].errors,
    )
    replay = save_replay(
        out / "fig8-stretching-compensation-replay.html",
        history,
        every=2,
        grid=round(np.sqrt(history.points.shape[1])),
        gripper_colors=USER_AND_ROBOT,
        legend=USER_AND_ROBOT_LEGEND,
        azimuth=-100,
        elevation=40,
    )
    x = {flag: runs[flag].gripper_poses[pulled, 3, 0, 3] for flag in runs}
    rho = history.errors
    shows = (
        f"largest strain {100 * runs[True].stretch.max():.0f} % with the correction, "
        f"{100 * runs[False].stretch.max():.0f} % without; at the user's farthest pull the "
        f"robot's far gripper is at x = {x[True]:.2f} m with it, {x[False]:.2f} m without; "
        f"rho {rho[0]:.2f} m at the start, {rho[pulled]:.2f} m at the farthest pull (peak "
        f"{rho.max():.2f} m), {rho[-1]:.2f} m at the end"
    )
    differs = _fig8_differs(runs, n)
    return [png, strain, data, replay], shows, differs

"""`python -m dimrig figures`: regenerate the paper's figures into figures/.

Each figure of the paper is listed here with its caption and the part of the book that
makes it. A figure whose maker is not built yet is reported as missing, and the index
figures/README.md says so, so that `make figures` always tells the truth about what it made.
"""

import argparse
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np


@dataclass(frozen=True)
class Figure:
    name: str
    caption: str  # the paper's caption, shortened
    needs: str  # what makes it, and which issue builds that
    make: object = None  # make(out_dir, quick) -> (written paths, what ours shows)


def make_fig1(out, quick):
    """Fig. 1 (left) from data: drag the planar rope's end sideways, and tow it lengthwise."""
    import matplotlib.pyplot as plt
    from scipy.optimize import curve_fit

    from .experiments import rigidity_profile

    steps = 4 if quick else 8
    sideways = rigidity_profile([0.0, 0.01, 0.0, 0.0, 0.0, 0.0], steps)
    towed = rigidity_profile([-0.01, 0.0, 0.0, 0.0, 0.0, 0.0], steps)
    (k_fit,), _ = curve_fit(lambda d, k: np.exp(-k * d), sideways[0], sideways[1], p0=[10.0])
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot(sideways[0], sideways[1], "o", ms=4, label="end dragged sideways")
    ax.plot(sideways[0], np.exp(-k_fit * sideways[0]), "-", label=f"exp(-k d), k = {k_fit:.1f} /m")
    ax.plot(towed[0], towed[1], "s", ms=4, label="end towed along the rope")
    ax.set_xlabel("geodesic distance from the gripper (m)")
    ax.set_ylabel("fraction of the gripper's motion")
    ax.set_ylim(0, 1.1)
    ax.legend()
    fig.tight_layout()
    png, csv = out / "fig1-diminishing-rigidity.png", out / "fig1-diminishing-rigidity.csv"
    fig.savefig(png, dpi=120)
    plt.close(fig)
    np.savetxt(
        csv,
        np.c_[sideways[0], sideways[1], towed[1]],
        delimiter=",",
        header="distance_m,fraction_dragged_sideways,fraction_towed",
        comments="",
    )
    far = sideways[1][sideways[0] > 0.5].mean()
    shows = (
        f"planar rope (pymunk), {steps} steps of 1 cm: dragged sideways, the motion falls "
        f"off with distance (fit k = {k_fit:.1f} /m; the paper used 10 /m) down to a plateau "
        f"of {100 * far:.0f} % (the far rope slides lengthwise); towed, every node follows "
        f"fully (k ~ 0)"
    )
    return [png, csv], shows


CYLINDER = (0.0, 0.25, 0.15, 0.3)  # the rope experiment's cylinder: x, y, radius, height
_runs = {}


def _winding(k, noise, quick):
    """rope_winding runs, kept for the other figures of the same invocation."""
    from .experiments import rope_winding

    key = (float(k), float(noise), bool(quick))
    if key not in _runs:
        _runs[key] = rope_winding(k=k, noise=noise, quick=quick)
    return _runs[key]


def _halfway(errors, floor):
    """The first iteration at which rho is halfway from its start down to `floor`."""
    reached = np.flatnonzero(errors <= 0.5 * (errors[0] + floor))
    return int(reached[0]) if len(reached) else None


def _curves(out, name, runs, label, xlabel="iteration"):
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 3.5))
    shades = np.linspace(0.3, 1.0, len(runs))
    for shade, (value, history) in zip(shades, runs.items(), strict=True):
        ax.plot(history.errors, color=plt.cm.Greys(shade), label=label(value))
    ax.set_xlabel(xlabel)
    ax.set_ylabel("rho (m)")
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    png, data = out / f"{name}.png", out / f"{name}.npz"
    fig.savefig(png, dpi=120)
    plt.close(fig)
    np.savez_compressed(
        data, values=np.array(list(runs)), errors=np.stack([h.errors for h in runs.values()])
    )
    return png, data


def make_fig2(out, quick):
    """Fig. 2: snapshots of the rope winding around the cylinder, and a replay page."""
    import matplotlib.pyplot as plt

    from .experiments import cylinder_clearance, cylinder_targets
    from .viz.scene import save_replay
    from .viz.snapshots import snapshot_strip

    history = _winding(10.0, 0.0, quick)
    T = len(history)
    frames = [0, T // 8, T // 4, T // 2, T - 1]
    fig = snapshot_strip(history, frames, cylinders=[CYLINDER], targets=cylinder_targets())
    png = out / "fig2-rope-winding.png"
    fig.savefig(png, dpi=110)
    plt.close(fig)
    replay = save_replay(
        out / "fig2-rope-winding-replay.html",
        history,
        every=2,
        cylinders=[CYLINDER],
        table=((-0.5, -0.5), (1.5, 0.7)),
        targets=cylinder_targets(),
    )
    shows = (
        f"pybullet rope, k = 10 /m, {T} iterations: rho from {history.errors[0]:.0f} to "
        f"{history.errors[-1]:.0f} m, {100 * history.coverage[-1]:.0f} % of the targets "
        f"covered, the gripper at least {1000 * cylinder_clearance(history).min():.1f} mm from "
        f"the cylinder"
    )
    return [png, replay], shows


def make_fig3(out, quick):
    """Fig. 3: rho against iteration for k from 4 to 40 per metre (0.2 to 2.0 per unit)."""
    ks = [4.0, 20.0, 40.0] if quick else [4.0 * i for i in range(1, 11)]
    runs = {k: _winding(k, 0.0, quick) for k in ks}
    png, data = _curves(out, "fig3-rope-winding-k", runs, lambda k: f"k = {k:.0f} /m")
    floor = min(h.errors.min() for h in runs.values())
    T = len(runs[ks[0]])
    when = {}
    for k, history in runs.items():
        n = _halfway(history.errors, floor)
        when[k] = f"after {n} iterations" if n is not None else f"not within {T} iterations"
    shows = (
        f"k = {ks[0]:.0f} /m reaches half of the best drop in rho {when[ks[0]]}, "
        f"k = {ks[-1]:.0f} /m {when[ks[-1]]}; final rho "
        f"{runs[ks[0]].errors[-1]:.0f} and {runs[ks[-1]].errors[-1]:.0f} m"
    )
    return [png, data], shows


def make_fig4(out, quick):
    """Fig. 4: rho against iteration for several levels of sensor noise, k = 10 per metre."""
    sigmas = [0.0, 0.01] if quick else [0.0, 0.005, 0.01, 0.02]
    runs = {sigma: _winding(10.0, sigma, quick) for sigma in sigmas}
    png, data = _curves(
        out, "fig4-rope-winding-noise", runs, lambda sigma: f"sigma = {1000 * sigma:.0f} mm"
    )
    finals = ", ".join(f"{1000 * sigma:.0f} mm: {h.errors[-1]:.0f} m" for sigma, h in runs.items())
    return [png, data], f"final rho by noise level: {finals}"


TABLE_BOX = [((0.0, 0.0, 0.15), (0.4, 0.4, 0.3))]  # the spreading table: centre, size
_cloth_runs = {}


def _spreading(noise, seed, quick):
    """cloth_spreading runs, kept for the other figures of the same invocation."""
    from .experiments import cloth_spreading

    key = ("spreading", float(noise), int(seed), bool(quick))
    if key not in _cloth_runs:
        _cloth_runs[key] = cloth_spreading(noise=noise, seed=seed, quick=quick)
    return _cloth_runs[key]


def _save(fig, path, dpi=110):
    import matplotlib.pyplot as plt

    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path


def _frames(T, parts=4):
    return sorted({round(f) for f in np.linspace(0, T - 1, parts + 1)})


def make_fig5(out, quick):
    """Fig. 5: snapshots of the cloth spreading across the table, with lines from table
    points to their closest cloth points, and a replay page."""
    from .experiments import table_clearance, table_targets
    from .viz.scene import save_replay
    from .viz.snapshots import snapshot_strip

    history = _spreading(0.0, 0, quick)
    targets = table_targets()
    shown = targets[::37]  # a few of the 1089 targets, for legible lines

    def lines(ax, t, points):
        nearest = points[np.argmin(np.linalg.norm(shown[:, None] - points[None], axis=2), axis=1)]
        for a, b in zip(shown, nearest, strict=True):
            ax.plot(*np.c_[a, b], color="purple", lw=0.6)
        square = np.array([[-0.2, -0.2], [0.2, -0.2], [0.2, 0.2], [-0.2, 0.2], [-0.2, -0.2]])
        ax.plot(square[:, 0], square[:, 1], 0.3, color="0.4", lw=1)

    n = round(np.sqrt(history.points.shape[1]))
    fig = snapshot_strip(history, _frames(len(history)), grid=n, decorate=lines, azimuth=-120)
    png = _save(fig, out / "fig5-cloth-spreading.png")
    data = out / "fig5-cloth-spreading.npz"
    np.savez_compressed(data, errors=history.errors, coverage=history.coverage)
    replay = save_replay(
        out / "fig5-cloth-spreading-replay.html", history, every=4, boxes=TABLE_BOX
    )
    shows = (
        f"pybullet cloth, {n} x {n} nodes, {len(history)} iterations: "
        f"{100 * history.coverage[0]:.0f} % of the table covered at the start, "
        f"{100 * history.coverage[-1]:.0f} % at the end (rho {history.errors[0]:.0f} -> "
        f"{history.errors[-1]:.0f} m); the grippers stay at least "
        f"{1000 * table_clearance(history).min():.1f} mm from the table"
    )
    return [png, data, replay], shows


def make_fig7(out, quick):
    """Fig. 7: cloth spreading, rho (and coverage) against iteration by noise level, the
    mean and the spread over seeds."""
    import matplotlib.pyplot as plt

    sigmas = [0.0, 0.01] if quick else [0.0, 0.005, 0.01, 0.02]
    seeds = [0] if quick else [0, 1, 2]
    errors, coverage = {}, {}
    for sigma in sigmas:
        runs = [_spreading(sigma, seed, quick) for seed in (seeds if sigma else [0])]
        errors[sigma] = np.stack([h.errors for h in runs])
        coverage[sigma] = np.stack([h.coverage for h in runs])
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.5))
    for shade, sigma in zip(np.linspace(0.35, 1.0, len(sigmas)), sigmas, strict=True):
        color = plt.cm.Greys(shade)
        for ax, values in zip(axes, (errors[sigma], 100 * coverage[sigma]), strict=True):
            ax.plot(values.mean(axis=0), color=color, label=f"sigma = {1000 * sigma:.0f} mm")
            ax.fill_between(
                np.arange(values.shape[1]),
                values.min(axis=0),
                values.max(axis=0),
                color=color,
                alpha=0.25,
                lw=0,
            )
    axes[0].set_ylabel("rho (m)")
    axes[1].set_ylabel("table covered (%)")
    for ax in axes:
        ax.set_xlabel("iteration")
        ax.legend(fontsize=7)
    fig.suptitle(f"mean and range over {len(seeds)} seed(s) (sigma = 0 is deterministic)")
    fig.tight_layout()
    png = _save(fig, out / "fig7-cloth-spreading-noise.png", dpi=120)
    data = out / "fig7-cloth-spreading-noise.npz"
    np.savez_compressed(
        data,
        sigmas=np.array(sigmas),
        **{f"errors_{i}": errors[s] for i, s in enumerate(sigmas)},
        **{f"coverage_{i}": coverage[s] for i, s in enumerate(sigmas)},
    )
    finals = ", ".join(
        f"{1000 * s:.0f} mm: {100 * coverage[s][:, -1].min():.0f}-"
        f"{100 * coverage[s][:, -1].max():.0f} %"
        for s in sigmas
    )
    return [png, data], f"final coverage by noise level (range over seeds): {finals}"


def make_fig6(out, quick):
    """Fig. 6: the collaborative folding, with the plane of symmetry and the robot's points
    coloured by the distance to their match; and a replay page."""
    from .experiments import ScriptedUser, collaborative_folding, folding_plan
    from .tasks import Symmetry
    from .viz.scene import save_replay
    from .viz.snapshots import snapshot_strip

    n = 14
    pause, speed = (20, 0.006) if quick else (40, 0.003)
    user = ScriptedUser(folding_plan(n, pause=pause), speed=speed)
    history = collaborative_folding(user=user, quick=quick)
    rest = history.points[0]
    task = Symmetry(rest * [1, 1, 0], [0, 0, 0], [1, 0, 0], tolerance=1e-3)
    waits = [i - 1 for i, step in user.log if user.plan[step][0] == "wait"]
    frames = [0, waits[0] // 2, *waits, len(history) - 1]

    def plane_and_match(ax, t, points):
        distance = task.distances(points, task.targets(points))
        shade = np.clip(distance / 0.05, 0, 1)  # red at 5 cm or more, black when matched
        ax.scatter(*points[task.match].T, c=np.c_[shade, 0 * shade, 0 * shade], s=4)
        z = [points[:, 2].min(), points[:, 2].max()]
        ax.plot([0, 0], [-0.25, -0.25], z, color="red", lw=1.5)
        ax.plot([0, 0], [0.25, 0.25], z, color="red", lw=1.5)
        ax.plot([0, 0], [-0.25, 0.25], [z[1], z[1]], color="red", lw=1.5)

    colors = ["0.5", "0.5", "tab:blue", "tab:blue"]
    fig = snapshot_strip(
        history, frames, grid=n, gripper_colors=colors, decorate=plane_and_match, azimuth=-70
    )
    png = _save(fig, out / "fig6-collaborative-folding.png")
    data = out / "fig6-collaborative-folding.npz"
    np.savez_compressed(data, errors=history.errors, frames=np.array(frames))
    replay = save_replay(out / "fig6-collaborative-folding-replay.html", history, every=4)
    pairs = len(task.match)
    settled = ", ".join(f"{history.errors[w]:.2f}" for w in waits)
    shows = (
        f"14 x 14 cloth, two folds and the hand-off in {len(history)} iterations: rho (sum "
        f"over {pairs} matched pairs) at most {history.errors.max():.2f} m, and "
        f"{settled} m when the user pauses (mean gap under "
        f"{1000 * max(history.errors[w] for w in waits) / pairs:.0f} mm)"
    )
    return [png, data, replay], shows


def make_fig8(out, quick):
    """Fig. 8: the stretching compensation, snapshots with the correction, and the largest
    strain over time with and without it."""
    import matplotlib.pyplot as plt

    from .experiments import stretching_compensation
    from .viz.snapshots import snapshot_strip

    runs = {flag: stretching_compensation(correction=flag, quick=quick) for flag in (True, False)}
    history = runs[True]
    pulled = int(np.argmax(runs[False].stretch))
    frames = [0, pulled // 2, pulled, (pulled + len(history)) // 2, len(history) - 1]
    colors = ["0.5", "0.5", "tab:blue", "tab:blue"]
    fig = snapshot_strip(history, frames, grid=14, gripper_colors=colors, azimuth=-70)
    png = _save(fig, out / "fig8-stretching-compensation.png")
    fig, ax = plt.subplots(figsize=(6, 3.5))
    for flag, style in ((True, "-"), (False, "--")):
        label = "with the correction" if flag else "without"
        ax.plot(100 * runs[flag].stretch, style, color="k", label=label)
    ax.set_xlabel("iteration")
    ax.set_ylabel("largest strain (E - D) / D (%)")
    ax.legend()
    fig.tight_layout()
    strain = _save(fig, out / "fig8-stretching-strain.png", dpi=120)
    data = out / "fig8-stretching-compensation.npz"
    np.savez_compressed(data, with_correction=runs[True].stretch, without=runs[False].stretch)
    x = {flag: runs[flag].gripper_poses[pulled, 3, 0, 3] for flag in runs}
    shows = (
        f"largest strain {100 * runs[True].stretch.max():.0f} % with the correction, "
        f"{100 * runs[False].stretch.max():.0f} % without; at the user's farthest pull the "
        f"robot's far gripper is at x = {x[True]:.2f} m with it, {x[False]:.2f} m (the "
        f"mirror image) without; rho back to {runs[True].errors[-1]:.2f} m at the end"
    )
    return [png, strain, data], shows


FIGURES = [
    Figure(
        "fig1",
        "Diminishing rigidity: twine moved from one end",
        "dimrig.experiments.rigidity_profile (chapter 1)",
        make_fig1,
    ),
    Figure(
        "fig2",
        "Snapshots of the rope winding around a cylinder",
        "dimrig.experiments.rope_winding (chapter 6)",
        make_fig2,
    ),
    Figure(
        "fig3",
        "Rope winding: rho against iteration for k from 0.2 to 2.0 per unit",
        "dimrig.experiments.rope_winding (chapter 6)",
        make_fig3,
    ),
    Figure(
        "fig4",
        "Rope winding: rho against iteration for several noise levels",
        "dimrig.experiments.rope_winding (chapter 6)",
        make_fig4,
    ),
    Figure(
        "fig5",
        "Snapshots of the cloth spreading across a table",
        "dimrig.experiments.cloth_spreading (chapter 7)",
        make_fig5,
    ),
    Figure(
        "fig6",
        "Snapshots of collaborative folding with the plane of symmetry",
        "dimrig.experiments.collaborative_folding (chapter 8)",
        make_fig6,
    ),
    Figure(
        "fig7",
        "Cloth spreading: rho against iteration for several noise levels",
        "dimrig.experiments.cloth_spreading (chapter 7)",
        make_fig7,
    ),
    Figure(
        "fig8",
        "Snapshots of the stretching compensation",
        "dimrig.experiments.stretching_compensation (chapter 9)",
        make_fig8,
    ),
]


def _parse(argv):
    parser = argparse.ArgumentParser(
        prog="python -m dimrig figures", description="Regenerate the paper's figures."
    )
    parser.add_argument("--quick", action="store_true", help="short runs, for a first look")
    parser.add_argument("--only", default=None, help="comma-separated figure names, e.g. fig3,fig7")
    parser.add_argument("--out", default="figures", help="output folder (default: figures)")
    args = parser.parse_args(argv)
    known = [figure.name for figure in FIGURES]
    if args.only is None:
        args.only = known
    else:
        args.only = [name.strip() for name in args.only.split(",") if name.strip()]
        unknown = [name for name in args.only if name not in known]
        if unknown or not args.only:
            parser.error(
                f"--only: unknown figure {', '.join(unknown) or '(none given)'}; "
                f"choose from {', '.join(known)}"
            )
    return args


def _index(made, missing, previous=""):
    """The index of figures/: a row per figure. A figure not made in this run keeps the row
    an earlier run wrote for it (in `previous`, the old index), so `--only` updates rows."""
    earlier = {}
    for line in previous.splitlines():
        cells = line.split(" | ")
        if line.startswith("| fig") and len(cells) >= 3:
            earlier[cells[0][2:]] = line
    lines = [
        "# The paper's figures, regenerated",
        "",
        "Written by `make figures` (`python -m dimrig figures`); do not edit by hand.",
        "",
        "| figure | the paper's caption | ours | what ours shows |",
        "| --- | --- | --- | --- |",
    ]
    for figure in FIGURES:
        if figure.name in made:
            paths, shows = made[figure.name]
            status = ", ".join(f"`{Path(path).name}`" for path in paths) + f" | {shows}"
        elif figure.name in missing:
            status = f"not made yet | needs {figure.needs}"
        elif figure.name in earlier:
            lines.append(earlier[figure.name])
            continue
        else:
            status = "not made yet | not requested in this run"
        lines.append(f"| {figure.name} | {figure.caption} | {status} |")
    return "\n".join(lines) + "\n"


def main(argv=None):
    args = _parse(argv)
    import matplotlib

    matplotlib.use("Agg")  # files only, no display: set once, before any figure is made
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    made, missing = {}, []
    for figure in FIGURES:
        if figure.name not in args.only:
            continue
        if figure.make is None:
            missing.append(figure.name)
            print(f"{figure.name}: not made yet, needs {figure.needs}")
        else:
            made[figure.name] = figure.make(out, args.quick)
            print(f"{figure.name}: wrote {', '.join(str(p) for p in made[figure.name][0])}")
    index = out / "README.md"
    index.write_text(_index(made, missing, index.read_text() if index.exists() else ""))
    print(f"{len(made)} of {len(args.only)} figures made; index in {out / 'README.md'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

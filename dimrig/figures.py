"""`python -m dimrig figures`: regenerate the paper's figures into figures/.

Each figure of the paper is listed here with its caption, the runs it needs and how it is
drawn from them. Runs are `dimrig.sweeps.Run`s: cached by a hash of everything that
determines them, computed on a process pool (or Dask) with a progress bar, so that an
interrupted `make figures` resumes where it stopped and a second one only redraws.
Curves are over several seeds: the sensor noise differs by seed, and so does where the
object is first laid (`JITTER`, a few millimetres), so that noise-free runs vary too.
Every number the index states is computed here from the runs it describes (medians over
seeds, with their range), so that no sentence outlives its data.
"""

import argparse
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import sweeps

SEEDS = {False: [0, 1, 2, 3, 4], True: [0, 1]}  # full, quick: Figs. 2-5, 7 and ext1
FD_SEEDS = {False: [0, 1, 2], True: [0, 1]}  # ext2: each of its studies restarts a world 60 times
JITTER = 0.005  # metres: where the object is laid, drawn per seed
ITERATIONS = {"rope_winding": (800, 40), "cloth_spreading": (400, 120)}  # full, quick
CYLINDER = (0.0, 0.25, 0.15, 0.3)  # the rope experiment's cylinder: x, y, radius, height
TABLE_BOX = [((0.0, 0.0, 0.15), (0.4, 0.4, 0.3))]  # the spreading table: centre, size


@dataclass(frozen=True)
class Figure:
    name: str
    caption: str  # the paper's caption, shortened
    made_by: str  # the experiment and the chapter
    runs: object  # runs(quick) -> [Run]
    # draw(out, quick, results) -> (written paths, what ours shows, how it compares with the
    # paper's): the two sentences computed from the results
    draw: object


def _experiment(name, short, **kwargs):
    """A Run of dimrig.experiments.<name>, its length spelled out so that the cache key holds
    it (the book's test mode shortens runs whose length is left to the experiment)."""
    if name in ITERATIONS:
        kwargs["iterations"] = ITERATIONS[name][bool(short)]
    return sweeps.Run(f"dimrig.experiments:{name}", kwargs)


def _k(k):
    return k if isinstance(k, str) else float(k)  # a tuner's name, or a fixed k


def _rope(quick, k=10.0, noise=0.0, seed=0):
    return _experiment("rope_winding", quick, k=_k(k), noise=float(noise), seed=seed, jitter=JITTER)


def _spreading(quick, k=14.0, noise=0.0, seed=0):
    return _experiment(
        "cloth_spreading", quick, k=_k(k), noise=float(noise), seed=seed, jitter=JITTER
    )


def _save(fig, path, dpi=110):
    import matplotlib.pyplot as plt

    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path


def _reached(errors, floor, share):
    """The first iteration at which rho has made `share` of the drop from its start down to
    `floor`, or None if it never does."""
    reached = np.flatnonzero(errors <= errors[0] - share * (errors[0] - floor))
    return int(reached[0]) if len(reached) else None


def _median(values, digits=1, scale=1.0):
    """ "m (a-b)": the median over seeds and their range, for the index's sentences."""
    values = scale * np.asarray(values, dtype=float)
    return f"{np.median(values):.{digits}f} ({values.min():.{digits}f}-{values.max():.{digits}f})"


def _listed(values):
    return ", ".join(f"{value:g}" for value in values) or "none"


def _bands(out, name, curves, label, ylabel="rho (m)", extra=None):
    """Median and range over seeds of each curve: `curves` maps a value to (seeds, T)."""
    import matplotlib.pyplot as plt

    panels = [(curves, ylabel)] + ([extra] if extra else [])
    fig, axes = plt.subplots(1, len(panels), figsize=(6 * len(panels), 3.5), squeeze=False)
    for ax, (series, axis_label) in zip(axes[0], panels, strict=True):
        shades = np.linspace(0.0, 0.9, len(series))
        for shade, (value, values) in zip(shades, series.items(), strict=True):
            middle, low, high = sweeps.spread(values)
            color = plt.cm.viridis(shade)
            ax.plot(middle, color=color, label=label(value))
            ax.fill_between(np.arange(len(middle)), low, high, color=color, alpha=0.25, lw=0)
        ax.set_xlabel("iteration")
        ax.set_ylabel(axis_label)
        ax.legend(fontsize=7, ncol=2)
    seeds = len(next(iter(curves.values())))
    fig.suptitle(f"median (line) and range (band) over {seeds} seeds", fontsize=9)
    fig.tight_layout()
    png = _save(fig, out / f"{name}.png", dpi=120)
    data = out / f"{name}.npz"
    arrays = {"values": np.array(list(curves)), "errors": np.stack(list(curves.values()))}
    if extra:
        arrays["extra"] = np.stack(list(extra[0].values()))
    np.savez_compressed(data, **arrays)
    return png, data


# -- Fig. 1 -----------------------------------------------------------------------------------


def _fig1_runs(quick):
    steps = 4 if quick else 8
    return [
        sweeps.Run("dimrig.experiments:rigidity_profile", {"twist": twist, "steps": steps})
        for twist in ([0.0, 0.01, 0.0, 0.0, 0.0, 0.0], [-0.01, 0.0, 0.0, 0.0, 0.0, 0.0])
    ]


def _fig1(out, quick, results):
    """Fig. 1 (left) from data: drag the planar rope's end sideways, and tow it lengthwise."""
    import matplotlib.pyplot as plt
    from scipy.optimize import curve_fit

    sideways, towed = results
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
    png = _save(fig, out / "fig1-diminishing-rigidity.png", dpi=120)
    csv = out / "fig1-diminishing-rigidity.csv"
    np.savetxt(
        csv,
        np.c_[sideways[0], sideways[1], towed[1]],
        delimiter=",",
        header="distance_m,fraction_dragged_sideways,fraction_towed",
        comments="",
    )
    far = sideways[1][sideways[0] > 0.5].mean()
    steps = len(sideways[2]) - 1
    shows = (
        f"planar rope (pymunk), {steps} steps of 1 cm: dragged sideways, the motion falls "
        f"off with distance (fit k = {k_fit:.1f} /m; the paper used 10 /m) down to a plateau "
        f"of {100 * far:.0f} % (the far rope slides lengthwise); towed, every node follows "
        f"at least {100 * towed[1].min():.0f} % of the way (k ~ 0)"
    )
    differs = (
        f"the paper's Fig. 1 is a photograph of twine; ours is measured on the planar rope, whose "
        f"motion falls off as exp(-k d) with k = {k_fit:.1f} /m (the paper's rope used 10 /m) "
        f"and levels off at {100 * far:.0f} % instead of going to zero"
    )
    return [png, csv], shows, differs


# -- Figs. 2-4: the rope ----------------------------------------------------------------------


def _every_seed(make):
    """runs(quick) for the experiment `make` at its defaults, every seed: for Fig. 2 the
    same runs as Fig. 4's 0 mm, for Fig. 5 Fig. 7's."""
    return lambda quick: [make(quick, seed=seed) for seed in SEEDS[quick]]


def _fig2(out, quick, results):
    """Fig. 2: snapshots of the rope winding around the cylinder (the first seed), a replay
    page, and its numbers over every seed."""
    from .experiments import cylinder_clearance, cylinder_targets
    from .experiments.rope import ROPE_RADIUS
    from .viz.scene import save_replay
    from .viz.snapshots import snapshot_strip

    history = results[0]
    T = len(history)
    frames = [0, T // 8, T // 4, T // 2, T - 1]
    fig = snapshot_strip(history, frames, cylinders=[CYLINDER], targets=cylinder_targets())
    png = _save(fig, out / "fig2-rope-winding.png")
    replay = save_replay(
        out / "fig2-rope-winding-replay.html",
        history,
        every=2,
        cylinders=[CYLINDER],
        table=((-0.5, -0.5), (1.5, 0.7)),
        targets=cylinder_targets(),
    )
    start = [h.errors[0] for h in results]
    end = [h.errors[-1] for h in results]
    covered = [h.coverage[-1] for h in results]
    clearance = min(cylinder_clearance(h).min() for h in results)
    shows = (
        f"pybullet rope, k = 10 /m, {T} iterations, median (range) over {len(results)} seeds: "
        f"rho from {_median(start, 0)} to {_median(end)} m, {_median(covered, 1, 100)} % of the "
        f"targets covered at the end; the gripper at least {1000 * clearance:.1f} mm from the "
        f"cylinder in every seed (snapshots and replay: seed {SEEDS[quick][0]})"
    )
    # The paper: the cylinder is much larger than the rope, so rho stays high. Laid flat on
    # the cylinder's side, the rope (as long as its chain of nodes, as wide as its capsules)
    # covers at most this share of it:
    length = np.linalg.norm(np.diff(history.points[0], axis=0), axis=1).sum()
    rope_share = length * 2 * ROPE_RADIUS / (2 * np.pi * CYLINDER[2] * CYLINDER[3])
    differs = (
        f"the paper's rho stays high because the cylinder is much larger than the rope; ours: the "
        f"rope (its strip at most {100 * rope_share:.0f} % of the cylinder's side) covers "
        f"{_median(covered, 1, 100)} % of the targets and rho ends at "
        f"{100 * np.median(end) / np.median(start):.0f} % of its start (medians over "
        f"{len(results)} seeds)"
    )
    return [png, replay], shows, differs


def _ks(quick):
    return [4.0, 20.0, 40.0] if quick else [4.0 * i for i in range(1, 11)]


def _fig3_runs(quick):
    return [_rope(quick, k=k, seed=seed) for k in _ks(quick) for seed in SEEDS[quick]]


def _by_value(values, results, seeds):
    """{value: (seeds, T) errors} from results listed value by value, seed by seed."""
    errors = np.array([h.errors for h in results]).reshape(len(values), len(seeds), -1)
    return dict(zip(values, errors, strict=True))


def winding_speed(curves, share):
    """For Fig. 3: {k: [iteration per seed (None: never)]} at which rho has made `share` of the
    drop from its start to the lowest median rho of any k: 0.5 for how fast it starts, 0.9 for
    how fast it converges (the paper's "converged to the minimum error the fastest")."""
    floor = min(np.median(values, axis=0).min() for values in curves.values())
    return {
        k: [_reached(errors, floor, share) for errors in values] for k, values in curves.items()
    }


def race(times):
    """Who wins a race run over seeds: `times` maps a contender to its iterations per seed
    (None: never got there). Returns (fastest, tied, every, some, never): the fastest by
    median among those that get there in every seed, those whose seed-to-seed range overlaps
    the fastest's (a tie), and who gets there in every seed, in some, in none."""
    every = [k for k, each in times.items() if all(n is not None for n in each)]
    some = [k for k, each in times.items() if k not in every and any(n is not None for n in each)]
    never = [k for k, each in times.items() if all(n is None for n in each)]
    if not every:
        return None, [], every, some, never
    fastest = min(every, key=lambda k: np.median(times[k]))
    tied = [k for k in every if k != fastest and min(times[k]) <= max(times[fastest])]
    return fastest, tied, every, some, never


def _fig3(out, quick, results):
    """Fig. 3: rho against iteration for k from 4 to 40 per metre (0.2 to 2.0 per unit)."""
    ks, seeds = _ks(quick), SEEDS[quick]
    curves = _by_value(ks, results, seeds)
    png, data = _bands(out, "fig3-rope-winding-k", curves, lambda k: f"k = {k:.0f} /m")
    T = curves[ks[0]].shape[1]
    lowest = ks[0]

    def told(share, what):
        times = winding_speed(curves, share)
        fastest, tied, _, _, never = race(times)
        if fastest is None:
            return f"{what}: no k in every seed within {T} iterations", None, tied, never
        reached = times[fastest]
        text = (
            f"{what}: fastest k = {fastest:g} /m, median {np.median(reached):.0f} iterations "
            f"(range {min(reached)}-{max(reached)})"
            + (f", tied within that range with k = {_listed(tied)} /m" if tied else "")
            + f"; k = {lowest:g} /m gets there in "
            + f"{sum(n is not None for n in times[lowest])} of {len(seeds)} seeds"
            + (f"; no seed of k = {_listed(never)} /m within {T} iterations" if never else "")
        )
        return text, fastest, tied, never

    converged, fastest, tied, never = told(0.9, "to 90 % of it (converged)")
    early, _, _, _ = told(0.5, "to half of it (early)")
    finals = {k: curves[k][:, -1] for k in (lowest, fastest or lowest, ks[-1])}
    shows = (
        f"over {len(seeds)} seeds, iterations until rho has made a share of its drop from its "
        f"start to the lowest median rho of any k: {converged}; {early}. Final rho, median "
        f"(range): " + ", ".join(f"k = {k:g}: {_median(finals[k])} m" for k in sorted(finals))
    )
    if fastest == lowest or lowest in tied:
        verdict = f"as in the paper, the lowest k ({lowest:g} /m, 0.2 per unit) converges fastest"
    elif fastest is None:
        verdict = "the paper's lowest k converged fastest; ours: no k converges in every seed"
    else:
        verdict = (
            f"the paper's lowest k (0.2 per unit, {lowest:g} /m) converged fastest; ours is not "
            f"the fastest: k = {fastest:g} /m converges first"
            + (f" (tied with {_listed(tied)} /m)" if tied else "")
        )
    slow = f"; no seed of k = {_listed(never)} /m converges within {T} iterations" if never else ""
    differs = verdict + slow
    return [png, data], shows, differs


def _rope_sigmas(quick):
    return [0.0, 0.01] if quick else [0.0, 0.005, 0.01, 0.02]


def _fig4_runs(quick):
    return [_rope(quick, noise=s, seed=seed) for s in _rope_sigmas(quick) for seed in SEEDS[quick]]


def _fig4(out, quick, results):
    """Fig. 4: rho against iteration for several levels of sensor noise, k = 10 per metre."""
    sigmas = _rope_sigmas(quick)
    curves = _by_value(sigmas, results, SEEDS[quick])
    png, data = _bands(
        out, "fig4-rope-winding-noise", curves, lambda sigma: f"sigma = {1000 * sigma:.0f} mm"
    )
    finals = ", ".join(f"{1000 * s:.0f} mm: {_median(curves[s][:, -1])} m" for s in sigmas)
    shows = f"final rho by noise level, median (range) over {len(SEEDS[quick])} seeds: {finals}"
    low, high = (np.median(curves[s][:, -1]) for s in (sigmas[0], sigmas[-1]))
    worst = max(((s, curves[s][:, -1].max()) for s in sigmas), key=lambda pair: pair[1])
    differs = (
        f"the paper's method 'degraded gracefully with increasing noise'; ours: the median final "
        f"rho goes from {_median(curves[sigmas[0]][:, -1])} m without noise to "
        f"{_median(curves[sigmas[-1]][:, -1])} m at {1000 * sigmas[-1]:.0f} mm "
        f"({100 * (high / low - 1):+.0f} % in the median); the worst single run ends at "
        f"{worst[1]:.1f} m, at {1000 * worst[0]:.0f} mm"
    )
    return [png, data], shows, differs


# -- Figs. 5 and 7: spreading -----------------------------------------------------------------


def _uncovered_far(history, covered=0.03):
    """The fraction of the table's targets left uncovered at the end that lie in its far
    quarter (y > 0.1 m), where the grippers are."""
    from scipy.spatial import cKDTree

    from .experiments import table_targets
    from .experiments.cloth import TABLE_HALF

    targets = table_targets()
    distance, _ = cKDTree(history.points[-1]).query(targets)
    uncovered = targets[distance > covered]
    return float(np.mean(uncovered[:, 1] > TABLE_HALF / 2)) if len(uncovered) else 0.0


def _fig5(out, quick, results):
    """Fig. 5: snapshots of the cloth spreading across the table (the first seed), with lines
    from table points to their closest cloth points, a replay page, and numbers over seeds."""
    from .experiments import table_clearance, table_targets
    from .experiments.cloth import TABLE_HALF
    from .viz.scene import save_replay
    from .viz.snapshots import coverage_lines, snapshot_strip

    history = results[0]
    lines = coverage_lines(table_targets(), table=(0.2, 0.3))
    n = round(np.sqrt(history.points.shape[1]))
    frames = sorted({round(f) for f in np.linspace(0, len(history) - 1, 5)})
    fig = snapshot_strip(history, frames, grid=n, decorate=lines, azimuth=-120)
    png = _save(fig, out / "fig5-cloth-spreading.png")
    data = out / "fig5-cloth-spreading.npz"
    np.savez_compressed(
        data,
        errors=np.stack([h.errors for h in results]),
        coverage=np.stack([h.coverage for h in results]),
        commands=history.commands,
    )
    replay = save_replay(
        out / "fig5-cloth-spreading-replay.html", history, every=4, boxes=TABLE_BOX
    )
    start = [h.coverage[0] for h in results]
    end = [h.coverage[-1] for h in results]
    # How far each gripper turned: the sum of its steps' rotation angles (|w| of each twist).
    turned = np.degrees(np.linalg.norm(history.commands[:, :, 3:], axis=2).sum(axis=0))
    far = [_uncovered_far(h) for h in results]
    grippers_far = all(np.all(h.gripper_poses[-1, :, 1, 3] > TABLE_HALF / 2) for h in results)
    shows = (
        f"pybullet cloth, {n} x {n} nodes, {len(history)} iterations, median (range) over "
        f"{len(results)} seeds: {_median(start, 0, 100)} % of the table covered at the start, "
        f"{_median(end, 0, 100)} % at the end (rho {_median([h.errors[0] for h in results], 0)}"
        f" -> {_median([h.errors[-1] for h in results], 0)} m); the grippers stay at least "
        f"{1000 * min(table_clearance(h).min() for h in results):.1f} mm from the table; each "
        f"gripper pinches 2 x 2 nodes and turns through "
        + " and ".join(f"{angle:.0f}" for angle in turned)
        + f" degrees in all (the sum of its steps' rotation angles, seed {SEEDS[quick][0]})"
    )
    differs = (
        f"the paper's cloth covered the table at low noise; ours, at the paper's k = 14 /m and "
        f"no noise, covers {_median(end, 0, 100)} % of it; of the targets left uncovered, "
        f"{_median(far, 0, 100)} % lie in the table's far quarter (y > {TABLE_HALF / 2} m)"
        + (", where both grippers end in every seed" if grippers_far else "")
    )
    return [png, data, replay], shows, differs


def _cloth_sigmas(quick):
    return [0.0, 0.01] if quick else [0.0, 0.005, 0.01, 0.02]


def _fig7_runs(quick):
    return [
        _spreading(quick, noise=s, seed=seed) for s in _cloth_sigmas(quick) for seed in SEEDS[quick]
    ]


def _fig7(out, quick, results):
    """Fig. 7: cloth spreading, rho (and coverage) against iteration by noise level."""
    sigmas, seeds = _cloth_sigmas(quick), SEEDS[quick]
    curves = _by_value(sigmas, results, seeds)
    covered = np.array([100 * h.coverage for h in results]).reshape(len(sigmas), len(seeds), -1)
    coverage = dict(zip(sigmas, covered, strict=True))
    png, data = _bands(
        out,
        "fig7-cloth-spreading-noise",
        curves,
        lambda sigma: f"sigma = {1000 * sigma:.0f} mm",
        extra=(coverage, "table covered (%)"),
    )
    finals = ", ".join(f"{1000 * s:.0f} mm: {_median(coverage[s][:, -1], 0)} %" for s in sigmas)
    # Diverged: ended with rho above where it started.
    diverged = {s: int(np.sum(curves[s][:, -1] > curves[s][:, 0])) for s in sigmas}
    shows = (
        f"final coverage by noise level, median (range) over {len(seeds)} seeds: {finals}; "
        f"runs that ended with rho above its start: "
        + ", ".join(f"{1000 * s:.0f} mm: {diverged[s]}" for s in sigmas)
    )
    high = sigmas[-1]
    medians = [np.median(coverage[s][:, -1]) for s in sigmas]
    falling = bool(np.all(np.diff(medians) <= 0))
    differs = (
        f"the paper's cloth diverged at high noise; ours diverged (ended with rho above its "
        f"start) in {diverged[high]} of {len(seeds)} runs at {1000 * high:.0f} mm; the median "
        f"final coverage {'falls' if falling else 'does not fall steadily'} with noise, from "
        f"{_median(coverage[sigmas[0]][:, -1], 0)} % without it to "
        f"{_median(coverage[high][:, -1], 0)} % at {1000 * high:.0f} mm"
    )
    return [png, data], shows, differs


# -- Figs. 6 and 8: with a user ---------------------------------------------------------------

USER_AND_ROBOT = ["0.5", "0.5", "tab:blue", "tab:blue"]  # grey user grippers, blue robot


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
    from .tasks import Symmetry

    return Symmetry(history.points[0] * [1, 1, 0], [0, 0, 0], [1, 0, 0], tolerance=1e-3)


def _fig6(out, quick, results):
    """Fig. 6: the collaborative folding, with the plane of symmetry and the robot's points
    coloured by the distance to their match; and a replay page."""
    from .viz.scene import save_replay
    from .viz.snapshots import snapshot_strip, symmetry_marks

    (history,) = results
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
    png = _save(fig, out / "fig6-collaborative-folding.png")
    data = out / "fig6-collaborative-folding.npz"
    np.savez_compressed(data, errors=history.errors, frames=np.array(frames))
    replay = save_replay(out / "fig6-collaborative-folding-replay.html", history, every=4)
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
    from scipy.spatial.distance import pdist

    n = round(np.sqrt(history.points.shape[1]))
    xs = np.linspace(-size / 2, size / 2, n)
    rest = np.c_[np.tile(xs, n), np.repeat(xs, n), np.zeros(n * n)]
    D = pdist(rest)
    strain = (pdist(history.points[int(np.argmax(history.stretch))]) - D) / D
    i, j = np.triu_indices(n * n, k=1)
    pair = int(np.argmax(strain))
    user = rest[[i[pair], j[pair]], 0] < 0
    return (
        "the user's side" if user.all() else "the robot's side" if not user.any() else "both sides"
    )


def _fig8_differs(runs, n, size=0.5):
    """Section V.D's two claims against our runs: symmetry re-established, stretching held."""
    import inspect

    from .experiments import collaborative_cloth, symmetry_recovery

    rho = runs[True].errors
    pairs = len(_symmetry(runs[True]).match)
    ratio, undone, verdict = symmetry_recovery(rho)
    verdict += f" ({100 * undone:.0f} % of the rise undone by the end)"
    lam = inspect.signature(collaborative_cloth).parameters["lam"].default
    allowed = lam / (size / (n - 1))  # the strain lambda allows between neighbouring nodes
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


def _fig8(out, quick, results):
    """Fig. 8: the stretching compensation, snapshots with the correction, and the largest
    strain over time with and without it."""
    import matplotlib.pyplot as plt

    from .viz.scene import save_replay
    from .viz.snapshots import snapshot_strip, symmetry_marks

    runs = dict(zip((True, False), results, strict=True))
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
    np.savez_compressed(
        data,
        with_correction=runs[True].stretch,
        without=runs[False].stretch,
        errors_with_correction=runs[True].errors,
        errors_without=runs[False].errors,
    )
    replay = save_replay(out / "fig8-stretching-compensation-replay.html", history, every=2)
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


CHOICES = """## Where ours differ from the paper's

Our choices (the reasons are in the experiments' docstrings and in `book/notes.md`):

- Units: the paper's lengths are Bullet units of 1/20 m; ours are metres (k 0.5 -> 10 /m,
  lambda 0.1 -> 0.005 m, beta 10 -> 200 /m for the rope; k 0.7 -> 14 /m for the cloth).
- Algorithm 2's push: the paper's xdot is a unit vector; by default ours is as long as the
  task's own speed at the gripper's closest point (`push="speed"`), so that Eq. 13's two terms
  are of one size in any units. `push="unit"` is the printed rule; chapter 4 runs both.
- Cloth avoidance: the paper's beta, 100 per unit = 2000 /m, with our 2 mm steps gives
  alpha * beta = 4; we use 400 /m (alpha * beta < 1, chapter 6).
- Cloth: 15 x 15 nodes (the paper's code had 45 x 45), so a table target counts as covered
  within 3 cm, not 1 cm. Each spreading gripper pinches the 2 x 2 nodes of its corner, so that
  rotation (scaled by 50, as in Section V.B) takes part. Folding and stretching use a 14 x 14
  cloth held in the air, stiffer and lighter than the spreading one (the softer one sags past
  lambda), and translation only (`collaborative_cloth` measures why).
- Each curve is the median and range over several seeds (the paper shows one run each): the
  seed draws the sensor noise and where the object is first laid (within a few mm).
- The user of Figs. 6 and 8 is a script (`experiments.ScriptedUser`), not a person; chapter 8
  lets a person take over.

What the data shows against the paper's claims (computed when the figures are made):
"""


# -- beyond the paper: tuning k online (chapter 10) ----------------------------------------

TUNERS = ["fit", "ucb1", "kalman"]
ROPE_KS = [4.0, 10.0, 40.0]  # Fig. 3's lowest and highest, and the paper's
CLOTH_KS = [3.5, 7.0, 14.0, 28.0]  # around the paper's 14 /m


def _tuning_runs(quick):
    seeds = SEEDS[quick]
    rope = [_rope(quick, k=k, seed=s) for k in ROPE_KS + TUNERS for s in seeds]
    cloth = [_spreading(quick, k=k, seed=s) for k in CLOTH_KS + TUNERS for s in seeds]
    return rope + cloth


def _label(k):
    return f"k = {k:g} /m" if not isinstance(k, str) else f"tuned: {k}"


def _ext1(out, quick, results):
    """Tuning k online against fixed k, on rope winding and cloth spreading."""
    import matplotlib.pyplot as plt

    seeds = SEEDS[quick]
    methods = {"rope": ROPE_KS + TUNERS, "cloth": CLOTH_KS + TUNERS}
    split = len(methods["rope"]) * len(seeds)
    runs = {"rope": results[:split], "cloth": results[split:]}
    fig, axes = plt.subplots(1, 2, figsize=(12, 3.8))
    rows, arrays = [], {}
    for ax, (task, keys) in zip(axes, methods.items(), strict=True):
        histories = np.array(runs[task], dtype=object).reshape(len(keys), len(seeds))
        for i, (key, group) in enumerate(zip(keys, histories, strict=True)):
            values = np.stack([h.errors for h in group])
            middle, low, high = sweeps.spread(values)
            style = "-" if isinstance(key, str) else "--"
            color = plt.cm.tab10(i)
            ax.plot(middle, style, color=color, label=_label(key))
            ax.fill_between(np.arange(len(middle)), low, high, color=color, alpha=0.2, lw=0)
            arrays[f"{task}_{key}_errors"] = values
            arrays[f"{task}_{key}_k"] = np.stack([h.k for h in group])
            coverage = np.array([h.coverage[-1] for h in group])  # NaN for the rope
            arrays[f"{task}_{key}_coverage"] = coverage
            k_used = np.array([h.k.mean() for h in group])
            rows.append((task, key, values[:, -1], k_used, coverage))
        ax.set(xlabel="iteration", ylabel="rho (m)", title=f"{task}: fixed k (dashed), tuned")
        ax.legend(fontsize=7, ncol=2)
    fig.suptitle(f"median and range over {len(seeds)} seeds", fontsize=9)
    fig.tight_layout()
    png = _save(fig, out / "ext1-k-tuning.png", dpi=120)
    data = out / "ext1-k-tuning.npz"
    np.savez_compressed(data, **arrays)
    table = out / "ext1-k-tuning.csv"
    with open(table, "w") as file:
        file.write(
            "task,k,final_rho_median_m,final_rho_range_m,median_mean_k_used,final_coverage_median\n"
        )
        for task, key, final, k_used, coverage in rows:
            file.write(
                f"{task},{key},{np.median(final):.2f},{np.ptp(final):.2f},"
                f"{np.median(k_used):.2f},{np.median(coverage):.3f}\n"
            )

    def best(task, tuned):
        pool = [r for r in rows if r[0] == task and isinstance(r[1], str) == tuned]
        return min(pool, key=lambda r: np.median(r[2]))

    parts = []
    for task in methods:
        fixed, tuned = best(task, False), best(task, True)
        parts.append(
            f"{task}: best fixed k = {fixed[1]:g} /m ends at rho {_median(fixed[2])} m, the best "
            f"tuner ({tuned[1]}, k {_median(tuned[3])} on average) at {_median(tuned[2])} m"
        )
    shows = (
        f"median (range) over {len(seeds)} seeds: " + "; ".join(parts) + " (all rows in the csv)"
    )
    cloth = {r[1]: r for r in rows if r[0] == "cloth"}
    fixed = best("cloth", False)
    differs = (
        f"not in the paper; on the cloth the best fixed k is {fixed[1]:g} /m (final coverage "
        f"{_median(fixed[4], 0, 100)} %), against {_median(cloth[14.0][4], 0, 100)} % at the "
        f"paper's 14 /m"
    )
    return [png, data, table], shows, differs


# -- beyond the paper: the finite-difference Jacobian (chapter 11) --------------------------

FD_SIZES = {False: [1e-4, 3e-4, 1e-3, 3e-3, 1e-2, 3e-2], True: [1e-4, 3e-3, 3e-2]}


def _fd_runs(quick):
    return [
        sweeps.Run(
            "dimrig.experiments:finite_difference_study",
            {"which": which, "sizes": FD_SIZES[quick], "history": 3 if quick else 10, "seed": s},
        )
        for which in ("rope", "cloth")
        for s in FD_SEEDS[quick]
    ]


def _ext2(out, quick, results):
    """The finite-difference Jacobian's prediction error against its perturbation size, beside
    the diminishing-rigidity Jacobian's, and the cost of each."""
    import matplotlib.pyplot as plt

    sizes = np.array(FD_SIZES[quick])
    seeds = len(FD_SEEDS[quick])
    fig, ax = plt.subplots(figsize=(6.5, 3.8))
    lines, arrays, ratios = [], {"sizes": sizes}, []
    for i, which in enumerate(("rope", "cloth")):
        studies = results[i * seeds : (i + 1) * seeds]
        fd = np.array([study["fd"] for study in studies])
        rigidity = np.array([study["rigidity"] for study in studies])
        middle, low, high = sweeps.spread(fd)
        color = plt.cm.tab10(i)
        ax.plot(sizes, middle, "o-", color=color, label=f"{which}: finite differences")
        ax.fill_between(sizes, low, high, color=color, alpha=0.2, lw=0)
        ax.axhline(
            np.median(rigidity), color=color, ls="--", label=f"{which}: diminishing rigidity"
        )
        seconds = np.median([c["seconds"] for study in studies for c in study["cost"]])
        steps = studies[0]["cost"][0]["steps"]
        dr_seconds = np.median([study["rigidity_seconds"] for study in studies])
        arrays[f"{which}_fd"], arrays[f"{which}_rigidity"] = fd, rigidity
        best = sizes[int(np.argmin(middle))]
        ratios.append((which, middle.max() / middle.min()))
        lines.append(
            f"{which}: finite differences err {middle.min():.2f} at best (h = {1000 * best:g} "
            f"mm), {middle.max():.2f} at worst, against {np.median(rigidity):.2f} for diminishing "
            f"rigidity; one finite-difference J costs {steps} simulation steps, {seconds:.1f} s, "
            f"against {1000 * dr_seconds:.2f} ms"
        )
    ax.set(xscale="log", xlabel="perturbation h (m)", ylabel="relative prediction error")
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=7)
    ax.set_title(f"median and range over {seeds} seeds", fontsize=9)
    fig.tight_layout()
    png = _save(fig, out / "ext2-finite-difference.png", dpi=120)
    data = out / "ext2-finite-difference.npz"
    np.savez_compressed(data, **arrays)
    shows = f"medians over {seeds} seeds: " + "; ".join(lines)
    differs = (
        "the paper found finite differences 'very sensitive to the size of the perturbation "
        "applied'; ours: the worst h errs "
        + ", ".join(f"{ratio:.1f} times the best on the {which}" for which, ratio in ratios)
    )
    return [png, data], shows, differs


FIGURES = [
    Figure(
        "fig1",
        "Diminishing rigidity: twine moved from one end",
        "experiments.rigidity_profile (chapter 1)",
        _fig1_runs,
        _fig1,
    ),
    Figure(
        "fig2",
        "Snapshots of the rope winding around a cylinder",
        "experiments.rope_winding (chapter 6)",
        _every_seed(_rope),
        _fig2,
    ),
    Figure(
        "fig3",
        "Rope winding: rho against iteration for k from 0.2 to 2.0 per unit",
        "experiments.rope_winding (chapter 6)",
        _fig3_runs,
        _fig3,
    ),
    Figure(
        "fig4",
        "Rope winding: rho against iteration for several noise levels",
        "experiments.rope_winding (chapter 6)",
        _fig4_runs,
        _fig4,
    ),
    Figure(
        "fig5",
        "Snapshots of the cloth spreading across a table",
        "experiments.cloth_spreading (chapter 7)",
        _every_seed(_spreading),
        _fig5,
    ),
    Figure(
        "fig6",
        "Snapshots of collaborative folding with the plane of symmetry",
        "experiments.collaborative_folding (chapter 8)",
        lambda quick: [_experiment("collaborative_folding", quick, quick=quick)],
        _fig6,
    ),
    Figure(
        "fig7",
        "Cloth spreading: rho against iteration for several noise levels",
        "experiments.cloth_spreading (chapter 7)",
        _fig7_runs,
        _fig7,
    ),
    Figure(
        "fig8",
        "Snapshots of the stretching compensation",
        "experiments.stretching_compensation (chapter 9)",
        lambda quick: [
            _experiment("stretching_compensation", quick, correction=flag, quick=quick)
            for flag in (True, False)
        ],
        _fig8,
    ),
    Figure(
        "ext1",
        "(not in the paper) Tuning k online, its future work: rho for fixed and tuned k",
        "dimrig.tuning with experiments.rope_winding and cloth_spreading (chapter 10)",
        _tuning_runs,
        _ext1,
    ),
    Figure(
        "ext2",
        "(not in the paper) Section IV.A's finite-difference Jacobian, measured",
        "experiments.finite_difference_study (chapter 11)",
        _fd_runs,
        _ext2,
    ),
]


class _OneLineParser(argparse.ArgumentParser):
    """Bad arguments get one line of error and exit status 2, no usage dump."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message}\n")


def _jobs(text):
    try:
        jobs = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {text!r}") from None
    if jobs < 1:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {jobs}")
    return jobs


def _parse(argv):
    parser = _OneLineParser(
        prog="python -m dimrig figures", description="Regenerate the paper's figures."
    )
    parser.add_argument("--quick", action="store_true", help="short runs, for a first look")
    parser.add_argument("--only", default=None, help="comma-separated figure names, e.g. fig3,fig7")
    parser.add_argument("--out", default="figures", help="output folder (default: figures)")
    parser.add_argument(
        "--jobs", type=_jobs, default=None, help="parallel runs (default: one per core)"
    )
    parser.add_argument(
        "--executor",
        default="process",
        help="serial, process (default), dask-local, or dask://host:port",
    )
    parser.add_argument("--force", action="store_true", help="recompute cached runs")
    parser.add_argument(
        "--cache", default=".cache/runs", help="where results are kept (default: .cache/runs)"
    )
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
    return parser, args


def _index(made, quick, previous=""):
    """The index of figures/: a row per figure, then where ours differ from the paper's, a
    line per figure. A figure not made in this run keeps the row and the line an earlier run
    wrote for it (in `previous`, the old index), so `--only` updates rows."""
    earlier, earlier_differs = {}, {}
    for line in previous.splitlines():
        cells = line.split(" | ")
        if line.startswith(("| fig", "| ext")) and len(cells) >= 3:
            earlier[cells[0][2:]] = line
        if line.startswith("- **") and "**: " in line:
            earlier_differs[line[4 : line.index("**: ")]] = line
    lines = [
        "# The paper's figures, regenerated",
        "",
        "Written by `make figures` (`python -m dimrig figures`); do not edit by hand."
        + (" These are the `--quick` versions: short runs." if quick else ""),
        "",
        "| figure | the paper's caption | ours | what ours shows |",
        "| --- | --- | --- | --- |",
    ]
    differs = []
    for figure in FIGURES:
        if figure.name in made:
            paths, shows, compared = made[figure.name]
            status = ", ".join(f"`{Path(path).name}`" for path in paths) + f" | {shows}"
            differs.append(f"- **{figure.name}**: {compared}")
        elif figure.name in earlier:
            lines.append(earlier[figure.name])
            if figure.name in earlier_differs:
                differs.append(earlier_differs[figure.name])
            continue
        else:
            status = f"not made yet | made by {figure.made_by}; not requested in this run"
        lines.append(f"| {figure.name} | {figure.caption} | {status} |")
    return "\n".join(lines) + "\n\n" + CHOICES + "\n" + "\n".join(differs) + "\n"


def main(argv=None):
    parser, args = _parse(argv)
    import matplotlib

    matplotlib.use("Agg")  # files only, no display: set once, before any figure is made
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    cache = sweeps.Cache(args.cache)
    made, fresh = {}, set()  # fresh: runs computed in this invocation, forced only once
    try:
        executor = sweeps.make_executor(args.executor, args.jobs)
    except sweeps.ExecutorError as error:
        parser.error(str(error))
    with executor:  # entered at once: nothing can fail between making it and closing it
        for figure in FIGURES:
            if figure.name not in args.only:
                continue
            results = sweeps.compute(
                figure.runs(args.quick),
                executor=executor,
                cache=cache,
                force=args.force,
                fresh=fresh,
                progress=figure.name,
            )
            made[figure.name] = figure.draw(out, args.quick, results)
            print(f"{figure.name}: wrote {', '.join(str(p) for p in made[figure.name][0])}")
    index = out / "README.md"
    previous = index.read_text() if index.exists() else ""
    index.write_text(_index(made, args.quick, previous))
    print(f"{len(made)} of {len(args.only)} figures made; index in {out / 'README.md'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

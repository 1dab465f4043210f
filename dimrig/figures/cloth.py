"""Figs. 5 and 7: the cloth spreading across the table (chapter 7): snapshots, and rho and
the coverage against iteration for the sensor noise; at our 15 x 15 nodes, and with
`--paper-scale` at the paper's 45 x 45 (`experiments.cloth.PAPER_SCALE`) into their own files."""

from functools import partial

import numpy as np

from ..analysis import COVERS, convergence, table_clearance
from ..experiments.cloth import COVERED, PAPER_SCALE
from ..scenes import TABLE_BOX, TABLE_HALF, TABLE_TOP, table_targets
from .figure_runs import (
    PAPER_CAP,
    PAPER_SEEDS,
    SEEDS,
    by_value,
    every_seed,
    held,
    spreading_run,
)
from .output import bands, engine_title, median_range, save

fig5_runs = every_seed(spreading_run)  # the same runs as Fig. 7's 0 mm
PAPER_STEM = (
    "-paper-scale"  # the files of the --paper-scale figures: fig5-cloth-spreading-paper-scale.png
)


def paper_scale_run(quick, noise=0.0, seed=0, **options):
    """A Run of the cloth spreading at the paper's 45 x 45 nodes and 1 cm coverage radius, on
    until its coverage stops improving (`loop.Converged`) or `PAPER_CAP` iterations."""
    return spreading_run(
        quick,
        noise=noise,
        seed=seed,
        iterations=PAPER_CAP[bool(quick)],
        converge=True,
        **PAPER_SCALE,
        **options,
    )


def fig5_paper_runs(quick):
    return {seed: paper_scale_run(quick, seed=seed) for seed in PAPER_SEEDS[quick]}


def _uncovered_far(history, covered):
    """The fraction of the table's targets left uncovered at the end that lie in its far
    quarter (y > 0.1 m), where the grippers are."""
    from ..tasks import Coverage

    uncovered = Coverage(table_targets(), covered).uncovered(history.points[-1], table_targets())
    return float(np.mean(uncovered[:, 1] > TABLE_HALF / 2)) if len(uncovered) else 0.0


def draw_fig5(out, quick, results, *, stem="", covered=COVERED, seeds=SEEDS, every=4):
    """Fig. 5: snapshots of the cloth spreading across the table (the first seed), with lines
    from table points to their closest cloth points, a replay page (one frame in `every`),
    and numbers over seeds. `stem` ends the files' names; `covered` is the runs' coverage
    radius and `seeds` their seeds."""
    from ..viz.replay import save_replay
    from ..viz.snapshots import coverage_lines, snapshot_strip

    history = results[seeds[quick][0]]
    results = list(results.values())  # every seed's, for the numbers and the data
    lines = coverage_lines(table_targets(), table=(TABLE_HALF, TABLE_TOP))
    n = round(np.sqrt(history.points.shape[1]))
    frames = sorted({round(f) for f in np.linspace(0, len(history) - 1, 5)})
    fig = snapshot_strip(history, frames, grid=n, decorate=lines, azimuth=-120)
    png = save(fig, out / f"fig5-cloth-spreading{stem}.png")
    data = out / f"fig5-cloth-spreading{stem}.npz"
    np.savez_compressed(
        data,
        errors=held([h.errors for h in results]),
        coverage=held([h.coverage for h in results]),
        stretch=held([h.stretch for h in results]),
        lengths=np.array([len(h) for h in results]),  # the rows are held past each length
        commands=history.commands,
        # each run's first and last cloth, and each gripper's translation a step (m), for the
        # chapter's look at where and why the cloth stops covering
        first_points=np.stack([h.points[0] for h in results]),
        final_points=np.stack([h.points[-1] for h in results]),
        final_poses=np.stack([h.gripper_poses[-1] for h in results]),
        gripper_positions=np.stack(
            [
                np.stack([held(h.gripper_poses[:, g, k, 3] for h in results) for k in range(3)], -1)
                for g in range(history.gripper_poses.shape[1])
            ],
            axis=2,
        ),  # (runs, T, G, 3), held
        translation=np.stack(
            [
                held(np.linalg.norm(h.commands[:, g, :3], axis=1) for h in results)
                for g in range(history.commands.shape[1])
            ],
            axis=-1,
        ),
    )
    replay = save_replay(
        out / f"fig5-cloth-spreading{stem}-replay.html",
        history,
        every=every,
        grid=n,
        boxes=[TABLE_BOX],
        targets=table_targets(),
        covered=covered,
    )
    start = [h.coverage[0] for h in results]
    end = [h.coverage[-1] for h in results]
    # How far each gripper turned: the sum of its steps' rotation angles (|w| of each twist).
    turned = np.degrees(np.linalg.norm(history.commands[:, :, 3:], axis=2).sum(axis=0))
    far = [_uncovered_far(h, covered) for h in results]
    during = [h.stretch[1:] for h in results]  # row 0 is the settled cloth, before control
    strain = [x.max() for x in during]
    typical = [np.median(x) for x in during]
    torn = [np.sum(x > 1.0) for x in during]
    grippers_far = all(np.all(h.gripper_poses[-1, :, 1, 3] > TABLE_HALF / 2) for h in results)
    shows = (
        f"{engine_title()} cloth, {n} x {n} nodes, "
        + (
            f"{len(history)} iterations"
            if len({len(h) for h in results}) == 1
            else f"{median_range([len(h) for h in results], 0)} iterations"
        )
        + f", a target covered within "
        f"{100 * covered:.0f} cm, median (range) over {len(results)} seeds: "
        f"{median_range(start, 0, 100)} % of the table covered at the "
        f"start, {median_range(end, 0, 100)} % at the end (rho "
        f"{median_range([h.errors[0] for h in results], 0)} -> "
        f"{median_range([h.errors[-1] for h in results], 0)} m); the grippers stay at least "
        f"{1000 * min(table_clearance(h).min() for h in results):.1f} mm from the table; each "
        f"gripper pinches 2 x 2 nodes and turns through "
        + " and ".join(f"{angle:.0f}" for angle in turned)
        + f" degrees in all (the sum of its steps' rotation angles, seed {seeds[quick][0]}); "
        f"the largest strain of any pair during control, its median over the iterations "
        f"{median_range(typical, 0, 100)} %, above 100 % in {median_range(torn, 0)} iterations "
        f"(its peak {median_range(strain, 0, 100)} %); {convergence(results)}"
    )
    covers = sum(c >= COVERS for c in end)
    differs = (
        f"the paper's cloth covered the table at low noise; ours, {n} x {n} nodes at the "
        f"paper's k = 14 /m and no noise, covers {median_range(end, 0, 100)} % of it within "
        f"{100 * covered:.0f} cm, so it covers the table ({100 * COVERS:.0f} % of its targets "
        f"or more) in {covers} of {len(end)} seeds; of the targets left uncovered, "
        f"{median_range(far, 0, 100)} % lie in the table's far quarter (y > {TABLE_HALF / 2} m)"
        + (", where both grippers end in every seed" if grippers_far else "")
    )
    return [png, data, replay], shows, differs


def _cloth_sigmas(quick):
    return [0.0, 0.01] if quick else [0.0, 0.005, 0.01, 0.02]


def _paper_sigmas(quick):
    """Two noise levels at 45 x 45, for the time: none, and 20 mm, where the paper's cloth
    diverged."""
    return [0.0, 0.02]


def fig7_runs(quick):
    return {
        (s, seed): spreading_run(quick, noise=s, seed=seed)
        for s in _cloth_sigmas(quick)
        for seed in SEEDS[quick]
    }


def fig7_paper_runs(quick):
    return {
        (s, seed): paper_scale_run(quick, noise=s, seed=seed)
        for s in _paper_sigmas(quick)
        for seed in PAPER_SEEDS[quick]
    }


def draw_fig7(out, quick, results, *, stem="", sigmas=_cloth_sigmas, seeds=SEEDS):
    """Fig. 7: cloth spreading, rho (and coverage) against iteration by noise level.
    `sigmas(quick)` are the runs' noise levels, `seeds` their seeds, `stem` ends the files'
    names."""
    sigmas, seeds = sigmas(quick), seeds[quick]
    curves = by_value(sigmas, results, seeds)
    named, results = results, [results[s, seed] for s in sigmas for seed in seeds]
    coverage = {s: 100 * c for s, c in by_value(sigmas, named, seeds, "coverage").items()}
    png, data = bands(
        out,
        f"fig7-cloth-spreading-noise{stem}",
        curves,
        lambda sigma: f"sigma = {1000 * sigma:.0f} mm",
        extra=(coverage, "table covered (%)"),
        # each run's largest strain and length, noise level by noise level, seed by seed
        saved=dict(
            stretch=held([h.stretch for h in results]),
            lengths=np.array([len(h) for h in results]),
        ),
    )
    finals = ", ".join(
        f"{1000 * s:.0f} mm: {median_range(coverage[s][:, -1], 0)} %" for s in sigmas
    )
    # Diverged: ended with rho above where it started.
    diverged = {s: int(np.sum(curves[s][:, -1] > curves[s][:, 0])) for s in sigmas}
    shows = (
        f"final coverage by noise level, median (range) over {len(seeds)} seeds: {finals}; "
        f"runs that ended with rho above its start: "
        + ", ".join(f"{1000 * s:.0f} mm: {diverged[s]}" for s in sigmas)
        + f"; {convergence(results)}"
    )
    high = sigmas[-1]
    medians = [np.median(coverage[s][:, -1]) for s in sigmas]
    falling = bool(np.all(np.diff(medians) <= 0))
    n = round(np.sqrt(results[0].points.shape[1]))
    higher = (
        ""
        if diverged[high]
        else f", so ours first diverges, if at all, at more noise than {1000 * high:.0f} mm"
    )
    differs = (
        f"the paper's cloth diverged at high noise; ours, {n} x {n} nodes, diverged (ended with "
        f"rho above its start) in {diverged[high]} of {len(seeds)} runs at {1000 * high:.0f} mm"
        f"{higher}; "
        f"the median "
        f"final coverage {'falls' if falling else 'does not fall steadily'} with noise, from "
        f"{median_range(coverage[sigmas[0]][:, -1], 0)} % without it to "
        f"{median_range(coverage[high][:, -1], 0)} % at {1000 * high:.0f} mm"
    )
    return [png, data], shows, differs


draw_fig5_paper = partial(
    draw_fig5, stem=PAPER_STEM, covered=PAPER_SCALE["covered"], seeds=PAPER_SEEDS, every=8
)
draw_fig7_paper = partial(draw_fig7, stem=PAPER_STEM, sigmas=_paper_sigmas, seeds=PAPER_SEEDS)

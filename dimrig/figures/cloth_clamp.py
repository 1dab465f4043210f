"""The step clamp in the paper's units (chapter 7): the cloth spread with Algorithm 3's clamp
counting a radian as 5 cm, the paper's Bullet unit (our default), and as 1 m; at 15 x 15, and
with `--paper-scale` at 45 x 45."""

from functools import partial

import numpy as np

from ..analysis import COVERS, convergence
from ..params import CLOTH_SPREADING
from .cloth import PAPER_STEM, paper_scale_run
from .figure_runs import CLAMP_PAPER_SEEDS, SEEDS, by_value, spreading_run, varied
from .output import bands, median_range

# the clamp's radian: the preset's, the paper's Bullet unit of 5 cm, and 1 m
RADIAN_LENGTHS = (CLOTH_SPREADING.radian_length, 1.0)


def _clamped(make, quick, seeds):
    """Runs of `make` with each clamp; the default's runs are those of Figs. 5 and 7."""
    return {
        (length, seed): make(quick, seed=seed, **varied(CLOTH_SPREADING, radian_length=length))
        for length in RADIAN_LENGTHS
        for seed in seeds[quick]
    }


def clamp_runs(quick):
    return _clamped(spreading_run, quick, SEEDS)


def clamp_paper_runs(quick):
    return _clamped(paper_scale_run, quick, CLAMP_PAPER_SEEDS)


def draw_clamp(out, quick, results, *, stem="", seeds=SEEDS):
    """Coverage against iteration with the step clamp counting a radian as 5 cm (the paper's
    Bullet unit) and as 1 m, and how far the grippers translate and turn a step."""
    seeds = seeds[quick]
    coverage = {
        length: 100 * curves
        for length, curves in by_value(RADIAN_LENGTHS, results, seeds, "coverage").items()
    }
    png, data = bands(
        out,
        f"fig5-clamp{stem}",
        coverage,
        lambda length: f"a radian counted as {100 * length:g} cm",
        ylabel="table covered (%)",
    )
    runs = {length: [results[length, seed] for seed in seeds] for length in RADIAN_LENGTHS}
    said = []
    for length, histories in runs.items():
        # per gripper and step, over the whole run: mm translated, mrad turned
        moved = [1000 * np.linalg.norm(h.commands[:, :, :3], axis=2).mean() for h in histories]
        turned = [1000 * np.linalg.norm(h.commands[:, :, 3:], axis=2).mean() for h in histories]
        median = np.median(coverage[length], axis=0)
        reach = np.flatnonzero(median >= 100 * COVERS)
        said.append(
            f"a radian counted as {100 * length:g} cm: the median coverage "
            + (
                f"reaches {100 * COVERS:.0f} % at iteration {reach[0]}"
                if len(reach)
                else f"never reaches {100 * COVERS:.0f} %"
            )
            + ", coverage at the end "
            f"{median_range(coverage[length][:, -1], 0)} %, each gripper translating "
            f"{median_range(moved, 2)} mm and turning {median_range(turned, 2)} mrad a step"
        )
    histories = [h for each in runs.values() for h in each]
    n = round(np.sqrt(histories[0].points.shape[1]))
    shows = (
        f"cloth {n} x {n}, median (range) over {len(seeds)} seeds; " + "; ".join(said)
    ) + f"; {convergence(histories)}"
    ours = coverage[CLOTH_SPREADING.radian_length]
    gained = np.median(ours[:, -1]) - np.median(coverage[1.0][:, -1])
    differs = (
        f"the paper's clamp took one norm over Bullet units (5 cm) and radians; ours, in metres, "
        f"counts a radian as 5 cm too by default (`radian_length`); counting it as 1 m instead "
        f"changes the median final coverage by {-gained:+.0f} points at {n} x {n}"
    )
    return [png, data], shows, differs


draw_clamp_paper = partial(draw_clamp, stem=PAPER_STEM, seeds=CLAMP_PAPER_SEEDS)

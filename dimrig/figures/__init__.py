"""`python -m dimrig figures`: regenerate the paper's figures into figures/.

Each figure of the paper is listed here with its caption, the runs it needs and how it is
drawn from them; each group's runs and drawing are in its module (planar: Fig. 1; rope:
Figs. 2-4; cloth: Figs. 5 and 7, with cloth_clamp, the clamp's units, and cloth_stops, why
the 45 x 45 cloth stops short; users: Figs. 6 and 8; beyond: ext1 and ext2; jacobians: ext3;
engines: ext4), the command line in `cli`. Runs are `dimrig.infra.runs.Run`s: cached by a hash of
everything that determines them, computed on a process pool (or Dask) with a progress bar,
so that an interrupted `make figures` resumes where it stopped and a second one only
redraws. Curves are over several seeds (`figure_runs.SEEDS`): the sensor noise differs by
seed, and so does where the object is first laid (`figure_runs.JITTER`, a few millimetres),
so that noise-free runs vary too. Every number the index states is computed from the runs it
describes (medians over seeds, with their range), so that no sentence outlives its data. A
chapter shows a figure through `in_chapters.figure_for_chapter`.
"""

from dataclasses import dataclass

from .beyond import draw_ext1, draw_ext2, fd_runs, tuning_runs
from .cloth import (
    draw_fig5,
    draw_fig5_paper,
    draw_fig7,
    draw_fig7_paper,
    fig5_paper_runs,
    fig5_runs,
    fig7_paper_runs,
    fig7_runs,
)
from .cloth_clamp import clamp_paper_runs, clamp_runs, draw_clamp, draw_clamp_paper
from .cloth_stops import draw_lambda_paper, lambda_paper_runs
from .engines import draw_ext4, engine_runs
from .figure_runs import FD_SEEDS, JITTER, SEEDS
from .jacobians import draw_ext3, model_runs
from .planar import draw_fig1, fig1_runs
from .rope import (
    draw_fig2,
    draw_fig3,
    draw_fig4,
    fig2_runs,
    fig3_runs,
    fig4_runs,
)
from .users import draw_fig6, draw_fig8, fig6_runs, fig8_runs

__all__ = ["FD_SEEDS", "FIGURES", "JITTER", "SEEDS", "Figure", "main"]


@dataclass(frozen=True)
class Figure:
    name: str
    caption: str  # the paper's caption, shortened
    made_by: str  # the experiment and the chapter
    runs: object  # runs(quick) -> {name: Run}, each run named (a seed, a (value, seed), ...)
    # draw(out, quick, results) -> (written paths, what ours shows, how it compares with the
    # paper's), `results` {name: result} by the names of `runs`: the two sentences computed
    # from the results
    draw: object
    paper_scale: bool = False  # made by --paper-scale only (the 45 x 45 cloth), not by default
    # the engines its runs need: None the book's (`worlds.book_engine`), () none (the planar
    # rope's pymunk), or the engines it compares
    engines: tuple | None = None


FIGURES = [
    Figure(
        "fig1",
        "Diminishing rigidity: twine moved from one end",
        "experiments.rigidity_profile (chapter 1)",
        fig1_runs,
        draw_fig1,
        engines=(),
    ),
    Figure(
        "fig2",
        "Snapshots of the rope winding around a cylinder",
        "experiments.rope_winding (chapter 6)",
        fig2_runs,
        draw_fig2,
    ),
    Figure(
        "fig3",
        "Rope winding: rho against iteration for k from 0.2 to 2.0 per unit",
        "experiments.rope_winding (chapter 6)",
        fig3_runs,
        draw_fig3,
    ),
    Figure(
        "fig4",
        "Rope winding: rho against iteration for several noise levels",
        "experiments.rope_winding (chapter 6)",
        fig4_runs,
        draw_fig4,
    ),
    Figure(
        "fig5",
        "Snapshots of the cloth spreading across a table",
        "experiments.cloth_spreading (chapter 7)",
        fig5_runs,
        draw_fig5,
    ),
    Figure(
        "fig6",
        "Snapshots of collaborative folding with the plane of symmetry",
        "experiments.collaborative_folding (chapter 8)",
        fig6_runs,
        draw_fig6,
    ),
    Figure(
        "fig7",
        "Cloth spreading: rho against iteration for several noise levels",
        "experiments.cloth_spreading (chapter 7)",
        fig7_runs,
        draw_fig7,
    ),
    Figure(
        "fig8",
        "Snapshots of the stretching compensation",
        "experiments.stretching_compensation (chapter 9)",
        fig8_runs,
        draw_fig8,
    ),
    Figure(
        "fig5-clamp",
        "(not in the paper's figures) Cloth spreading with Algorithm 3's step clamp in the "
        "paper's units and in metres",
        "experiments.cloth_spreading(radian_length=...) (chapter 7)",
        clamp_runs,
        draw_clamp,
    ),
    Figure(
        "fig5-paper-scale",
        "Snapshots of the cloth spreading across a table (at the paper's 45 x 45 nodes)",
        "experiments.cloth_spreading(**PAPER_SCALE), `--paper-scale` (chapter 7)",
        fig5_paper_runs,
        draw_fig5_paper,
        paper_scale=True,
    ),
    Figure(
        "fig7-paper-scale",
        "Cloth spreading: rho against iteration for several noise levels (at 45 x 45 nodes)",
        "experiments.cloth_spreading(**PAPER_SCALE), `--paper-scale` (chapter 7)",
        fig7_paper_runs,
        draw_fig7_paper,
        paper_scale=True,
    ),
    Figure(
        "fig5-clamp-paper-scale",
        "(not in the paper's figures) The step clamp in the paper's units and in metres (at "
        "45 x 45 nodes)",
        "experiments.cloth_spreading(**PAPER_SCALE, radian_length=...), `--paper-scale` "
        "(chapter 7)",
        clamp_paper_runs,
        draw_clamp_paper,
        paper_scale=True,
    ),
    Figure(
        "fig5-lambda-paper-scale",
        "(not in the paper's figures) Why the 45 x 45 cloth stops short: Algorithm 1 as in the "
        "paper, and loosened",
        "experiments.cloth_spreading(**PAPER_SCALE, lam=...), `--paper-scale` (chapter 7)",
        lambda_paper_runs,
        draw_lambda_paper,
        paper_scale=True,
    ),
    Figure(
        "ext1",
        "(not in the paper) Tuning k online, its future work: rho for fixed and tuned k",
        "dimrig.tuning with experiments.rope_winding and cloth_spreading (chapter 10)",
        tuning_runs,
        draw_ext1,
    ),
    Figure(
        "ext2",
        "(not in the paper) Section IV.A's finite-difference Jacobian, measured",
        "experiments.finite_difference_study (chapter 11)",
        fd_runs,
        draw_ext2,
    ),
    Figure(
        "ext3",
        "(not in the paper) The Jacobian models its authors compared next, and a bandit over them",
        "dimrig.models with experiments.rope_winding and cloth_spreading (chapter 13)",
        model_runs,
        draw_ext3,
    ),
    Figure(
        "ext4",
        "(not in the paper) A second black box: Figs. 2 and 5, and Fig. 7 at 20 mm, on pybullet "
        "and on MuJoCo",
        "experiments.rope_winding and cloth_spreading(engine=...), experiments.engines "
        "(chapter 14)",
        engine_runs,
        draw_ext4,
        engines=("bullet", "mujoco"),
    ),
]


def main(argv=None):
    """`python -m dimrig figures [options]`: the command line of `dimrig.figures.cli`."""
    from .cli import main as figures

    return figures(argv)

"""Why the paper-scale cloth stops short (chapter 7): the first seed at 45 x 45 with the
paper's lambda and with Algorithm 1 all but off, and how each run's grippers end."""

import numpy as np

from ..analysis import stall
from ..params import CLOTH_SPREADING
from ..scenes import TABLE_TOP
from .cloth import paper_scale_run
from .figure_runs import PAPER_SEEDS, held, varied
from .output import save

LOOSE_LAMBDA = 0.05  # metres: ten times the paper's lambda, so that Algorithm 1 corrects ~nothing


def lambda_paper_runs(quick):
    """The first seed at the paper's scale with the paper's lambda and with `LOOSE_LAMBDA`."""
    seed = PAPER_SEEDS[quick][0]
    return {
        CLOTH_SPREADING.lam: paper_scale_run(quick, seed=seed),
        LOOSE_LAMBDA: paper_scale_run(
            quick, seed=seed, **varied(CLOTH_SPREADING, lam=LOOSE_LAMBDA)
        ),
    }


def draw_lambda_paper(out, quick, results):
    """Coverage against iteration with lambda 5 mm (the paper's) and `LOOSE_LAMBDA`, and how
    each run's grippers end (`stall`)."""
    import matplotlib.pyplot as plt

    lams = (CLOTH_SPREADING.lam, LOOSE_LAMBDA)
    results = [results[lam] for lam in lams]
    fig, ax = plt.subplots(figsize=(7, 3.5))
    said = []
    for lam, history in zip(lams, results, strict=True):
        ax.plot(100 * history.coverage, label=f"lambda = {1000 * lam:g} mm")
        net, path, cosine = stall(history, lam)
        said.append(
            f"lambda {1000 * lam:g} mm: stopped after {len(history)} iterations covering "
            f"{100 * history.coverage[-1]:.0f} %, the grippers at y = "
            + " and ".join(f"{y:.2f}" for y in history.gripper_poses[-1, :, 1, 3])
            + " m, over the last 100 iterations moving "
            + " and ".join(f"{1000 * p:.0f}" for p in path)
            + " mm to get "
            + " and ".join(f"{1000 * d:.1f}" for d in net)
            + " mm away, at heights "
            + " and ".join(f"{z:.2f}" for z in history.gripper_poses[-1, :, 2, 3])
            + f" m (the table top at {TABLE_TOP} m); at the end the task's and Algorithm 1's "
            f"twists at cosine {cosine:.2f}; torn in {len(history.torn)} iterations"
        )
    ax.set(xlabel="iteration", ylabel="table covered (%)")
    ax.set_title(
        f"45 x 45, seed {PAPER_SEEDS[quick][0]}: Algorithm 1 as in the paper, and loosened"
    )
    ax.legend()
    fig.tight_layout()
    png = save(fig, out / "fig5-lambda-paper-scale.png")
    data = out / "fig5-lambda-paper-scale.npz"
    np.savez_compressed(
        data,
        lams=np.array(lams),
        coverage=held([h.coverage for h in results]),
        lengths=np.array([len(h) for h in results]),
        final_grippers=np.stack([h.gripper_poses[-1, :, :3, 3] for h in results]),
        torn=np.array([len(h.torn) for h in results]),
    )
    shows = "; ".join(said)
    gained = 100 * (results[1].coverage[-1] - results[0].coverage[-1])
    differs = (
        f"not in the paper: with Algorithm 1 all but off (lambda {1000 * LOOSE_LAMBDA:g} mm) the "
        f"45 x 45 cloth ends covering {abs(gained):.0f} points {'more' if gained > 0 else 'less'} "
        f"of the table than with the paper's lambda (one seed)"
    )
    return [png, data], shows, differs

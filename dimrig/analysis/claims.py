"""Which of the paper's claims hold, judged from a figure's saved curves (chapter 14, ext4)."""

import numpy as np

from .cloth import COVERS


def claims(curves):
    """Which of the paper's claims hold, from {(task, engine, noise): (errors, coverage)},
    each (seeds, iterations) (`figures.engines.saved_curves`): {(claim, engine): (holds, what
    was measured)}, engine by engine in the order the curves name them. Fig. 2: the rope
    winds around the cylinder, rho ending below its start in every seed; Fig. 5: without
    noise the cloth covers the table (`COVERS` of its targets) in every seed; Fig. 7: higher
    noise makes it diverge, some run at the highest noise of the cloth's curves ending with
    rho above its start."""
    engines = list(dict.fromkeys(engine for _, engine, _ in curves))
    noise = max(level for task, _, level in curves if task == "cloth")
    verdicts = {}
    for engine in engines:
        errors, _ = curves["rope", engine, 0.0]
        fell = int(np.sum(errors[:, -1] < errors[:, 0]))
        verdicts["fig2", engine] = (
            fell == len(errors),
            f"rho fell in {fell} of {len(errors)} seeds",
        )
        _, coverage = curves["cloth", engine, 0.0]
        covers = int(np.sum(coverage[:, -1] >= COVERS))
        verdicts["fig5", engine] = (
            covers == len(coverage),
            f"{covers} of {len(coverage)} seeds covered {100 * COVERS:.0f} % of the table",
        )
        errors, _ = curves["cloth", engine, noise]
        diverged = int(np.sum(errors[:, -1] > errors[:, 0]))
        verdicts["fig7", engine] = (
            diverged > 0,
            f"{diverged} of {len(errors)} runs at {1000 * noise:.0f} mm ended above their start",
        )
    return verdicts

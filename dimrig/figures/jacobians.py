"""ext3, beyond the paper (chapter 13): the Jacobian models its authors compared next, and a
bandit choosing among them, on rope winding and cloth spreading."""

import numpy as np

from ..experiments.control import model_name
from .figure_runs import SEEDS, rope_run, spreading_run
from .output import median_range, save

PAPER = None  # the experiments' own model: the paper's diminishing rigidity at their k
LEARNED = [
    {"kind": "adaptive", "learning_rate": 0.1},
    {"kind": "adaptive", "learning_rate": 0.5},
    {"kind": "least_squares", "window": 10},
    {"kind": "least_squares", "window": 40},
]
# The rope turns nothing (translation only, Section V.A), so a rotation rate of its own would
# change nothing there; the cloth gets the two-rate model, its rotation rate twice its k.
MODELS = {
    "rope": [PAPER, *LEARNED],
    "cloth": [PAPER, {"kind": "rigidity", "k_rotation": 28.0}, *LEARNED],
}
BANDIT = "bandit"  # a KF-MANB bandit over the task's models (a list as `model`)


def as_arm(spec):
    """A model of MODELS as a bandit's arm or a run's `model`: the paper's is "rigidity"."""
    return "rigidity" if spec is PAPER else spec


def _model_argument(key, task):
    """The experiments' `model` for one curve: a spec, a list of them, or None."""
    return [as_arm(spec) for spec in MODELS[task]] if key == BANDIT else key


def label(key):
    if key is PAPER:
        return "diminishing rigidity (the paper's)"
    if key == BANDIT:
        return "bandit over the models (KF-MANB)"
    return model_name(key)


def model_runs(quick):
    """Each task's models and the bandit over them, every seed."""
    seeds = SEEDS[quick]
    make = {"rope": rope_run, "cloth": spreading_run}
    return {
        (task, i, s): make[task](
            quick, seed=s, **({} if key is PAPER else {"model": _model_argument(key, task)})
        )
        for task, keys in MODELS.items()
        for i, key in enumerate([*keys, BANDIT])  # by its place: a spec is no dict key
        for s in seeds
    }


def draw_ext3(out, quick, results):
    """rho against iteration for each Jacobian model and the bandit, rope and cloth."""
    import matplotlib.pyplot as plt

    from ..viz.curves import median_band

    seeds = SEEDS[quick]
    fig, axes = plt.subplots(1, 2, figsize=(12, 3.8))
    arrays, rows, parts = {}, [], []
    for ax, (task, keys) in zip(axes, MODELS.items(), strict=True):
        keys = [*keys, BANDIT]
        curves = {}
        for i in range(len(keys)):
            group = [results[task, i, s] for s in seeds]
            curves[i] = np.stack([h.errors for h in group])
            arrays[f"{task}_{i}_errors"] = curves[i]
            rows.append((task, label(keys[i]), curves[i]))
        colors = [plt.cm.tab10(i) for i in range(len(keys))]
        styles = ["--" if key is PAPER else ":" if key == BANDIT else "-" for key in keys]
        median_band(ax, curves, lambda i, keys=keys: label(keys[i]), colors, styles, alpha=0.15)
        ax.set(xlabel="iteration", ylabel="rho (m)", title=task)
        ax.legend(fontsize=7)
        finals = {i: np.median(curves[i][:, -1]) for i in curves}
        best = min(finals, key=finals.get)
        learned = [i for i, key in enumerate(keys) if key in LEARNED]
        best_learned = min(learned, key=finals.get)
        lowest = "the paper's model" if best == 0 else label(keys[best])
        parts.append(
            f"{task}: lowest final rho: {lowest}; the paper's model ends at "
            f"{median_range(curves[0][:, -1])} m; the best learning model "
            f"({label(keys[best_learned])}) {median_range(curves[best_learned][:, -1])} m; the "
            f"bandit {median_range(curves[len(keys) - 1][:, -1])} m"
        )
    arrays["labels"] = np.array([f"{task}: {name}" for task, name, _ in rows])
    fig.suptitle(f"median and range over {len(seeds)} seeds", fontsize=9)
    fig.tight_layout()
    png = save(fig, out / "ext3-jacobian-models.png", dpi=120)
    data = out / "ext3-jacobian-models.npz"
    np.savez_compressed(data, **arrays)
    table = out / "ext3-jacobian-models.csv"
    with open(table, "w") as file:
        file.write("task,model,final_rho_median_m,final_rho_range_m,quarter_rho_median_m\n")
        for task, name, errors in rows:
            quarter = errors[:, errors.shape[1] // 4]
            file.write(
                f'{task},"{name}",{np.median(errors[:, -1]):.2f},{np.ptp(errors[:, -1]):.2f},'
                f"{np.median(quarter):.2f}\n"
            )
    shows = f"median (range) over {len(seeds)} seeds: " + "; ".join(parts) + " (all in the csv)"
    differs = (
        "not in the paper (McConachie and Berenson, WAFR 2016, compared such models); "
        + "; ".join(_verdict(task, rows) for task in MODELS)
    )
    return [png, data, table], shows, differs


def _verdict(task, rows):
    """Whether any model ended below the paper's on `task`, computed from the medians."""
    finals = {name: np.median(errors[:, -1]) for t, name, errors in rows if t == task}
    paper = finals[label(PAPER)]
    better = [name for name, value in finals.items() if value < paper]
    if not better:
        return f"on the {task} none ended below the paper's model"
    return f"on the {task} " + ", ".join(better) + " ended below the paper's model"

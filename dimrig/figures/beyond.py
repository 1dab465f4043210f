"""Beyond the paper: tuning k online (ext1, chapter 10) and the finite-difference Jacobian
measured (ext2, chapter 11)."""

import numpy as np

from ..infra.runs import Run
from ..params import CLOTH_SPREADING, ROPE_WINDING
from .figure_runs import FD_SEEDS, SEEDS, rope_run, spreading_run, varied
from .output import median_range, save

TUNERS = ["fit", "ucb1", "kalman"]  # the models that choose k (`experiments.control`)
ROPE_KS = [4.0, ROPE_WINDING.k, 40.0]  # Fig. 3's lowest and highest, and the paper's
CLOTH_KS = [CLOTH_SPREADING.k * f for f in (0.25, 0.5, 1.0, 2.0)]  # around the paper's


def tuning_runs(quick):
    """Rope winding and cloth spreading, each for a few fixed k and the three tuners (each
    started at the experiment's own k, where it starts at all)."""
    seeds = SEEDS[quick]
    rope = {
        ("rope", k, s): rope_run(quick, seed=s, **_chosen(k, ROPE_WINDING))
        for k in ROPE_KS + TUNERS
        for s in seeds
    }
    cloth = {
        ("cloth", k, s): spreading_run(quick, seed=s, **_chosen(k, CLOTH_SPREADING))
        for k in CLOTH_KS + TUNERS
        for s in seeds
    }
    return rope | cloth


def _chosen(k, preset):
    """The experiment's arguments for a curve: a fixed k, or the model that tunes it."""
    return {"model": k} if isinstance(k, str) else varied(preset, k=k)


def _label(k):
    return f"k = {k:g} /m" if not isinstance(k, str) else f"tuned: {k}"


def draw_ext1(out, quick, results):
    """Tuning k online against fixed k, on rope winding and cloth spreading."""
    import matplotlib.pyplot as plt

    from ..viz.curves import median_band

    seeds = SEEDS[quick]
    methods = {"rope": ROPE_KS + TUNERS, "cloth": CLOTH_KS + TUNERS}
    fig, axes = plt.subplots(1, 2, figsize=(12, 3.8))
    rows, arrays = [], {}
    for ax, (task, keys) in zip(axes, methods.items(), strict=True):
        curves = {}
        for key in keys:
            group = [results[task, key, s] for s in seeds]
            values = curves[key] = np.stack([h.errors for h in group])
            arrays[f"{task}_{key}_errors"] = values
            arrays[f"{task}_{key}_k"] = np.stack([h.k for h in group])
            coverage = np.array([h.coverage[-1] for h in group])  # NaN for the rope
            arrays[f"{task}_{key}_coverage"] = coverage
            k_used = np.array([h.k.mean() for h in group])
            rows.append((task, key, values[:, -1], k_used, coverage))
        colors = [plt.cm.tab10(i) for i in range(len(keys))]
        styles = ["-" if isinstance(key, str) else "--" for key in keys]
        median_band(ax, curves, _label, colors=colors, styles=styles, alpha=0.2)
        ax.set(xlabel="iteration", ylabel="rho (m)", title=f"{task}: fixed k (dashed), tuned")
        ax.legend(fontsize=7, ncol=2)
    fig.suptitle(f"median and range over {len(seeds)} seeds", fontsize=9)
    fig.tight_layout()
    png = save(fig, out / "ext1-k-tuning.png", dpi=120)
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
            f"{task}: best fixed k = {fixed[1]:g} /m ends at rho {median_range(fixed[2])} m, "
            f"the best tuner ({tuned[1]}, k {median_range(tuned[3])} on average) at "
            f"{median_range(tuned[2])} m"
        )
    shows = (
        f"median (range) over {len(seeds)} seeds: " + "; ".join(parts) + " (all rows in the csv)"
    )
    cloth = {r[1]: r for r in rows if r[0] == "cloth"}
    fixed = best("cloth", False)
    differs = (
        f"not in the paper; on the cloth the best fixed k is {fixed[1]:g} /m (final coverage "
        f"{median_range(fixed[4], 0, 100)} %), against "
        f"{median_range(cloth[CLOTH_SPREADING.k][4], 0, 100)} % at the paper's "
        f"{CLOTH_SPREADING.k:g} /m"
    )
    return [png, data, table], shows, differs


# -- beyond the paper: the finite-difference Jacobian (chapter 11) --------------------------

FD_SIZES = {False: [1e-4, 3e-4, 1e-3, 3e-3, 1e-2, 3e-2], True: [1e-4, 3e-3, 3e-2]}


def fd_runs(quick):
    """The finite-difference study, on the rope and the cloth, every seed of FD_SEEDS."""
    return {
        (which, s): Run(
            "dimrig.experiments:finite_difference_study",
            {"which": which, "sizes": FD_SIZES[quick], "history": 3 if quick else 10, "seed": s},
        )
        for which in ("rope", "cloth")
        for s in FD_SEEDS[quick]
    }


def draw_ext2(out, quick, results):
    """The finite-difference Jacobian's prediction error against its perturbation size, beside
    the diminishing-rigidity Jacobian's, and the cost of each."""
    import matplotlib.pyplot as plt

    from ..viz.curves import median_band

    sizes = np.array(FD_SIZES[quick])
    seeds = len(FD_SEEDS[quick])
    fig, ax = plt.subplots(figsize=(6.5, 3.8))
    lines, arrays, ratios = [], {"sizes": sizes}, []
    for i, which in enumerate(("rope", "cloth")):
        studies = [results[which, s] for s in FD_SEEDS[quick]]
        fd = np.array([study["fd"] for study in studies])
        rigidity = np.array([study["rigidity"] for study in studies])
        color = plt.cm.tab10(i)
        (middle,) = median_band(
            ax,
            {which: fd},
            lambda which: f"{which}: finite differences",
            colors=[color],
            styles=["o-"],
            x=sizes,
            alpha=0.2,
        ).values()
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
    png = save(fig, out / "ext2-finite-difference.png", dpi=120)
    data = out / "ext2-finite-difference.npz"
    np.savez_compressed(data, **arrays)
    shows = f"medians over {seeds} seeds: " + "; ".join(lines)
    differs = (
        "the paper found finite differences 'very sensitive to the size of the perturbation "
        "applied'; ours: the worst h errs "
        + ", ".join(f"{ratio:.1f} times the best on the {which}" for which, ratio in ratios)
    )
    return [png, data], shows, differs

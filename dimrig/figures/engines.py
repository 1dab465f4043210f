"""ext4, beyond the paper (chapter 14): the same controller, the same parameters, on a second
black box. Figs. 2 and 5, and Fig. 7 at 20 mm, on pybullet and on MuJoCo over every seed,
beside what the engines' probes measure of each physical difference that remains."""

import numpy as np

from ..analysis import claims
from ..infra.runs import Run
from .figure_runs import SEEDS, rope_run, spreading_run
from .output import median_range, save

ENGINES = ["bullet", "mujoco"]
NOISE = 0.02  # Fig. 7's highest level, where the paper's cloth diverged
PANELS = [("rope", 0.0), ("cloth", 0.0), ("cloth", NOISE)]  # Fig. 2, Fig. 5, Fig. 7 at 20 mm
PROBED = {
    "rope": ["settled_gap", "follow_k", "drag_strain"],
    "cloth": ["hang_strain", "hang_drop", "droop", "follow_k"],
}


def on_engine(engine):
    """The experiment's `engine` argument, spelled out whatever the book's engine: on
    pybullet's, its runs are Figs. 2, 5 and 7's own (one cache entry each)."""
    return {"engine": engine}


def engine_runs(quick):
    """Each panel's runs on each engine, every seed, and each engine's probes."""
    make = {"rope": rope_run, "cloth": spreading_run}
    runs = {
        (task, engine, noise, seed): make[task](quick, noise=noise, seed=seed, **on_engine(engine))
        for task, noise in PANELS
        for engine in ENGINES
        for seed in SEEDS[quick]
    }
    for engine in ENGINES:
        for kind in PROBED:
            runs["probe", engine, kind] = Run(
                f"dimrig.experiments.engines:{kind}_probe", {"engine": engine}
            )
    return runs


def data_stem(task, engine, noise):
    """The prefix of a panel's arrays in ext4's npz: rope_mujoco_0mm_errors, ..."""
    return f"{task}_{engine}_{1000 * noise:.0f}mm"


def saved_curves(arrays):
    """{(task, engine, noise): (errors, coverage)}, each (seeds, iterations), from ext4's npz
    (or the arrays `draw_ext4` saves in it): what `claims` reads."""
    return {
        (task, engine, noise): (
            arrays[f"{data_stem(task, engine, noise)}_errors"],
            arrays[f"{data_stem(task, engine, noise)}_coverage"],
        )
        for task, noise in PANELS
        for engine in ENGINES
    }


def draw_ext4(out, quick, results):
    """rho and coverage on both engines, the claims' verdicts and the probes' numbers."""
    import matplotlib.pyplot as plt

    from ..viz.curves import median_band

    seeds = SEEDS[quick]
    histories = {
        (task, engine, noise): [results[task, engine, noise, s] for s in seeds]
        for task, noise in PANELS
        for engine in ENGINES
    }
    fig, axes = plt.subplots(1, len(PANELS), figsize=(15, 3.8))
    arrays, rows = {}, []
    titles = {("rope", 0.0): "Fig. 2: rope winding", ("cloth", 0.0): "Fig. 5: cloth spreading"}
    for ax, (task, noise) in zip(axes, PANELS, strict=True):
        quantity = "errors" if task == "rope" else "coverage"
        curves = {}
        for engine in ENGINES:
            group = histories[task, engine, noise]
            stem = data_stem(task, engine, noise)
            arrays[f"{stem}_errors"] = np.stack([h.errors for h in group])
            arrays[f"{stem}_coverage"] = np.stack([h.coverage for h in group])
            values = arrays[f"{stem}_{quantity}"]
            curves[engine] = 100 * values if quantity == "coverage" else values
            rows.append((task, engine, noise, group))
        median_band(ax, curves, lambda engine: engine, colors=["tab:blue", "tab:orange"])
        ylabel = "rho (m)" if quantity == "errors" else "table covered (%)"
        title = titles.get((task, noise), f"Fig. 7: cloth, noise {1000 * noise:.0f} mm")
        ax.set(xlabel="iteration", ylabel=ylabel, title=title)
        ax.legend(fontsize=8)
    fig.suptitle(
        f"pybullet and MuJoCo, the same controller: median and range over {len(seeds)} seeds",
        fontsize=9,
    )
    fig.tight_layout()
    png = save(fig, out / "ext4-two-engines.png", dpi=120)
    probes = {
        (engine, kind): results["probe", engine, kind] for engine in ENGINES for kind in PROBED
    }
    for (engine, kind), measured in probes.items():
        for name in PROBED[kind]:
            arrays[f"probe_{kind}_{name}_{engine}"] = np.array(measured[name])
    data = out / "ext4-two-engines.npz"
    np.savez_compressed(data, **arrays)
    table = out / "ext4-two-engines.csv"
    with open(table, "w") as file:
        file.write(
            "what,engine,noise_mm,start_rho_median_m,final_rho_median_m,final_rho_range_m,final_coverage_median\n"
        )
        for task, engine, noise, group in rows:
            final = [h.errors[-1] for h in group]
            file.write(
                f"{task},{engine},{1000 * noise:.0f},{np.median([h.errors[0] for h in group]):.2f},"
                f"{np.median(final):.2f},{np.ptp(final):.2f},"
                f"{np.median([h.coverage[-1] for h in group]):.3f}\n"
            )
        for kind, names in PROBED.items():
            for name in names:
                for engine in ENGINES:
                    file.write(
                        f"probe {kind} {name},{engine},,,{probes[engine, kind][name]:.4f},,\n"
                    )
    parts = []
    for task, engine, noise, group in rows:
        measured = (
            f"rho {median_range([h.errors[0] for h in group], 0)} -> "
            f"{median_range([h.errors[-1] for h in group])} m"
            if task == "rope"
            else f"{median_range([h.coverage[-1] for h in group], 0, 100)} % covered"
        )
        parts.append(f"{task} at {1000 * noise:.0f} mm on {engine}: {measured}")
    probe_parts = [
        f"{kind} {name} "
        + " against ".join(f"{probes[engine, kind][name]:.3g}" for engine in ENGINES)
        for kind, names in PROBED.items()
        for name in names
    ]
    shows = (
        f"median (range) over {len(seeds)} seeds, one controller and its parameters on both: "
        + "; ".join(parts)
        + "; the probes (`experiments.engines`), Bullet against MuJoCo: "
        + ", ".join(probe_parts)
    )
    verdicts = claims(saved_curves(arrays))
    sentences = []
    for claim in ("fig2", "fig5", "fig7"):
        holding = [engine for engine in ENGINES if verdicts[claim, engine][0]]
        where = (
            "on both engines"
            if len(holding) == len(ENGINES)
            else f"on {holding[0]} only"
            if holding
            else "on neither engine"
        )
        evidence = "; ".join(f"{engine}: {verdicts[claim, engine][1]}" for engine in ENGINES)
        sentences.append(f"{CLAIMS[claim]} holds {where} ({evidence})")
    differs = "not in the paper; " + "; ".join(sentences)
    return [png, data, table], shows, differs


CLAIMS = {
    "fig2": "Fig. 2's claim that the rope winds around the cylinder",
    "fig5": "Fig. 5's that the cloth covers the table at low noise",
    "fig7": "Fig. 7's that high noise makes the cloth diverge",
}

"""The runs behind the figures: the seeds, the runs' lengths, and the `dimrig.runs.Run`s of the
experiments that several figures share.

Curves are over several seeds: the sensor noise differs by seed, and so does where the
object is first laid (`JITTER`, a few millimetres), so that noise-free runs vary too.
"""

import numpy as np

from ..runs import Run

SEEDS = {False: [0, 1, 2, 3, 4], True: [0, 1]}  # full, quick: Figs. 2-5, 7 and ext1
FD_SEEDS = {False: [0, 1, 2], True: [0, 1]}  # ext2: each of its studies restarts a world 60 times
PAPER_SEEDS = {False: [0, 1, 2, 3, 4], True: [0]}  # --paper-scale: the 45 x 45 cloth
CLAMP_PAPER_SEEDS = {False: [0, 1, 2], True: [0]}  # --paper-scale's clamp counted in metres
# --paper-scale's runs go on until their coverage stops improving (`loop.Converged`), up to a
# cap: full, quick
PAPER_CAP = (2000, 120)
JITTER = 0.005  # metres: where the object is laid, drawn per seed
ITERATIONS = {"rope_winding": (800, 40), "cloth_spreading": (400, 120)}  # full, quick


def experiment_run(name, short, **kwargs):
    """A Run of dimrig.experiments.<name> at the registry's own length for it (`ITERATIONS`,
    full or `short`) unless `kwargs` give one, spelled out so that the cache key holds it."""
    if name in ITERATIONS and "iterations" not in kwargs:
        kwargs["iterations"] = ITERATIONS[name][bool(short)]
    return Run(f"dimrig.experiments:{name}", kwargs)


def rope_run(quick, k=10.0, noise=0.0, seed=0, **options):
    """A Run of experiments.rope_winding, the object laid within `JITTER` by the seed;
    `options` are the experiment's other arguments (its `model`, for ext1 and ext3)."""
    return experiment_run(
        "rope_winding", quick, k=float(k), noise=float(noise), seed=seed, jitter=JITTER, **options
    )


def spreading_run(quick, k=14.0, noise=0.0, seed=0, **options):
    """A Run of experiments.cloth_spreading, the object laid within `JITTER` by the seed;
    `options` are the experiment's other arguments (chapter 7 turns rotation off)."""
    return experiment_run(
        "cloth_spreading",
        quick,
        k=float(k),
        noise=float(noise),
        seed=seed,
        jitter=JITTER,
        **options,
    )


def every_seed(make):
    """runs(quick) for the experiment `make` at its defaults, {seed: Run} for every seed: for
    Fig. 2 the same runs as Fig. 4's 0 mm, for Fig. 5 Fig. 7's."""
    return lambda quick: {seed: make(quick, seed=seed) for seed in SEEDS[quick]}


def held(curves):
    """(runs, T) one row a run, from curves of unequal length (runs that stopped when they
    converged): each held at its last value up to the longest, as its run left it."""
    curves = [np.asarray(c, dtype=float) for c in curves]
    longest = max(len(c) for c in curves)
    return np.stack([np.pad(c, (0, longest - len(c)), mode="edge") for c in curves])


def by_value(values, results, seeds, field="errors"):
    """{value: (seeds, T) curves} of each History's `field` (rho by default) from results
    named (value, seed); runs that stopped early are `held`."""
    histories = [results[value, seed] for value in values for seed in seeds]
    curves = held([getattr(h, field) for h in histories]).reshape(len(values), len(seeds), -1)
    return dict(zip(values, curves, strict=True))

"""The runs behind the figures: the seeds, the runs' lengths, and the `dimrig.infra.runs.Run`s
of the experiments that several figures share.

Curves are over several seeds: the sensor noise differs by seed, and so does where the
object is first laid (`JITTER`, a few millimetres), so that noise-free runs vary too.
"""

import numpy as np

from ..infra.runs import Run

SEEDS = {False: [0, 1, 2, 3, 4], True: [0, 1]}  # full, quick: Figs. 2-5, 7 and ext1
FD_SEEDS = {False: [0, 1, 2], True: [0, 1]}  # ext2: each of its studies restarts a world 60 times
PAPER_SEEDS = {False: [0, 1, 2, 3, 4], True: [0]}  # --paper-scale: the 45 x 45 cloth
CLAMP_PAPER_SEEDS = {False: [0, 1, 2], True: [0]}  # --paper-scale's clamp counted in metres
# --paper-scale's runs go on until their coverage stops improving (`loop.Converged`), up to a
# cap: full, quick
PAPER_CAP = (2000, 120)
JITTER = 0.005  # metres: where the object is laid, drawn per seed
QUICK_ITERATIONS = {"rope_winding": 40, "cloth_spreading": 120}  # in full, the experiments' own


def experiment_run(name, short, **kwargs):
    """A Run of dimrig.experiments.<name>: at the experiment's own length, or when `short` at
    the registry's quick one (`QUICK_ITERATIONS`), unless `kwargs` give one."""
    if short and name in QUICK_ITERATIONS and "iterations" not in kwargs:
        kwargs["iterations"] = QUICK_ITERATIONS[name]
    return Run(f"dimrig.experiments:{name}", kwargs)


def varied(preset, **changes):
    """An experiment's arguments for its controller's parameters `preset` (a
    `params.ControllerParams`) with `changes`: none where they change nothing, so that a run
    at the preset is the same run (one cache entry) however a figure asks for it.

    >>> from dimrig.params import ROPE_WINDING
    >>> varied(ROPE_WINDING, k=10.0), varied(ROPE_WINDING, k=4.0)
    ({}, {'params': {'k': 4.0}})
    """
    changes = {name: value for name, value in changes.items() if getattr(preset, name) != value}
    preset.varied(**changes)  # unknown names refused
    return {"params": changes} if changes else {}


def rope_run(quick, noise=0.0, seed=0, **options):
    """A Run of experiments.rope_winding, the object laid within `JITTER` by the seed;
    `options` are the experiment's other arguments (its `params`, its `model`)."""
    return experiment_run(
        "rope_winding", quick, noise=float(noise), seed=seed, jitter=JITTER, **options
    )


def spreading_run(quick, noise=0.0, seed=0, **options):
    """A Run of experiments.cloth_spreading, the object laid within `JITTER` by the seed;
    `options` are the experiment's other arguments (its `params`, its `model`)."""
    return experiment_run(
        "cloth_spreading", quick, noise=float(noise), seed=seed, jitter=JITTER, **options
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

"""The runs behind the figures: the seeds, the runs' lengths, and the `sweeps.Run`s of the
experiments that several figures share.

Curves are over several seeds: the sensor noise differs by seed, and so does where the
object is first laid (`JITTER`, a few millimetres), so that noise-free runs vary too.
"""

import numpy as np

from . import sweeps

SEEDS = {False: [0, 1, 2, 3, 4], True: [0, 1]}  # full, quick: Figs. 2-5, 7 and ext1
FD_SEEDS = {False: [0, 1, 2], True: [0, 1]}  # ext2: each of its studies restarts a world 60 times
# --paper-scale: the 45 x 45 cloth costs about 18 minutes a 400-iteration run (2.6 s an
# iteration), so its figures have two seeds, not five
PAPER_SEEDS = {False: [0, 1], True: [0]}
JITTER = 0.005  # metres: where the object is laid, drawn per seed
ITERATIONS = {"rope_winding": (800, 40), "cloth_spreading": (400, 120)}  # full, quick


def experiment_run(name, short, **kwargs):
    """A Run of dimrig.experiments.<name> at the registry's own length for it (`ITERATIONS`,
    full or `short`), spelled out so that the cache key holds it."""
    if name in ITERATIONS:
        kwargs["iterations"] = ITERATIONS[name][bool(short)]
    return sweeps.Run(f"dimrig.experiments:{name}", kwargs)


def _k(k):
    return k if isinstance(k, str) else float(k)  # a tuner's name, or a fixed k


def rope_run(quick, k=10.0, noise=0.0, seed=0, **options):
    """A Run of experiments.rope_winding, the object laid within `JITTER` by the seed;
    `options` are the experiment's other arguments (its `model`, for ext3)."""
    return experiment_run(
        "rope_winding", quick, k=_k(k), noise=float(noise), seed=seed, jitter=JITTER, **options
    )


def spreading_run(quick, k=14.0, noise=0.0, seed=0, **options):
    """A Run of experiments.cloth_spreading, the object laid within `JITTER` by the seed;
    `options` are the experiment's other arguments (chapter 7 turns rotation off)."""
    return experiment_run(
        "cloth_spreading", quick, k=_k(k), noise=float(noise), seed=seed, jitter=JITTER, **options
    )


def every_seed(make):
    """runs(quick) for the experiment `make` at its defaults, every seed: for Fig. 2 the
    same runs as Fig. 4's 0 mm, for Fig. 5 Fig. 7's."""
    return lambda quick: [make(quick, seed=seed) for seed in SEEDS[quick]]


def by_value(values, results, seeds):
    """{value: (seeds, T) errors} from results listed value by value, seed by seed."""
    errors = np.array([h.errors for h in results]).reshape(len(values), len(seeds), -1)
    return dict(zip(values, errors, strict=True))

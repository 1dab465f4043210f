"""What each engine costs an iteration of the paper's experiments: the rope winding, and the
cloth spreading at 15 x 15, 30 x 30 and 45 x 45 nodes, on pybullet and on MuJoCo.

    .venv/bin/python benchmarks/engines.py [--iterations N] [--repeats R] [--sizes 15 30 45]

An iteration is the whole of one pass of `dimrig.run` (sensing, the controller's step, the
world's `move_grippers`), timed by the run's own progress callback; a row is the median over
the iterations after the first five of every repeat, the two engines run one after the other
within each repeat so that they share the machine alike. The Bullet cloth at 30 x 30 and
45 x 45 is the paper-scale world (`experiments.cloth.PAPER_SCALE`: springs 120, 1/1440 s,
8 + 4 sub-steps): with the 15 x 15 cloth's settings (springs 40, 1/240 s) the 30 x 30 one blew
up as it settled (measured 2026-12-17: its points spread over 2.66 m), its nodes too light for
the step. The rope and the 15 x 15 cloth are the experiments' defaults. MuJoCo's cloth is
`MujocoCloth`'s defaults at every size (tuned at 15 x 15 by `experiments.engines`' probes; an
equal cloth at 45 x 45 is not claimed here). The settling before control is not counted.
"""

import argparse
import platform
import time

import numpy as np

ENGINES = ("bullet", "mujoco")


def iteration_seconds(experiment, iterations, **options):
    """The wall time of each iteration of one run of `experiment`, from its progress calls."""
    stamps = []
    experiment(
        iterations=iterations,
        progress=lambda done, total: stamps.append(time.perf_counter()),
        **options,
    )
    return np.diff(stamps)


def cases(sizes):
    """(name, experiment, options by engine)."""
    from dimrig.experiments import cloth_spreading, rope_winding
    from dimrig.experiments.cloth import PAPER_SCALE

    yield "rope (50 capsules)", rope_winding, {engine: {"engine": engine} for engine in ENGINES}
    for n in sizes:
        bullet = dict(PAPER_SCALE["world_options"]) if n >= 30 else {}
        yield (
            f"cloth {n} x {n}",
            cloth_spreading,
            {
                "bullet": {"n": n, "world_options": bullet},
                "mujoco": {"n": n, "engine": "mujoco"},
            },
        )


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--iterations", type=int, default=25)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--sizes", type=int, nargs="+", default=[15, 30, 45])
    args = parser.parse_args()
    print(f"# {platform.processor() or platform.machine()}, Python {platform.python_version()}")
    print(f"# {args.iterations} iterations a run, {args.repeats} repeats, median after the first 5")
    print("| object | pybullet, s an iteration | MuJoCo, s an iteration | MuJoCo / pybullet |")
    print("| --- | --- | --- | --- |")
    for name, experiment, options in cases(args.sizes):
        times = {engine: [] for engine in ENGINES}
        for repeat in range(args.repeats):
            for engine in ENGINES:
                seconds = iteration_seconds(
                    experiment, args.iterations, seed=repeat, **options[engine]
                )
                times[engine].extend(seconds[5:])
        median = {engine: float(np.median(times[engine])) for engine in ENGINES}
        print(
            f"| {name} | {median['bullet']:.3f} | {median['mujoco']:.3f} | "
            f"{median['mujoco'] / median['bullet']:.2f} |",
            flush=True,
        )


if __name__ == "__main__":
    main()

"""What a run costs with pybullet's bodies as rigid bodies (btRigidBody, today's) and as
pybullet's default multibodies (btMultiBody, before 2026-12-17), and what each run does.

    .venv/bin/python benchmarks/rigid_bodies.py [--repeats 3] [--rope 200] [--cloth 100]

Each repeat runs the rope winding (`--rope` iterations) and the 15 x 15 cloth spreading
(`--cloth` iterations, after its settling) once each way, one after the other, so that the two
share the machine alike; a row is the median wall time of the whole run (world, settling and
loop) over the repeats, with the run's last rho and, for the cloth, its coverage. "before"
builds every body as `BulletWorld._body` did before: `createMultiBody` without
`useMaximalCoordinates`, so a btMultiBody solved by Bullet's Featherstone solver.
"""

import argparse
import time
from contextlib import contextmanager

import numpy as np
import pybullet as p

from dimrig.experiments import cloth_spreading, rope_winding


@contextmanager
def multibodies():
    """Every Bullet world made inside builds its bodies as pybullet's default multibodies:
    `createMultiBody` is called without the `useMaximalCoordinates` that `BulletWorld._body`
    gives it."""
    create = p.createMultiBody

    def multibody(*args, useMaximalCoordinates=False, **kwargs):
        return create(*args, **kwargs)

    p.createMultiBody = multibody
    try:
        yield
    finally:
        p.createMultiBody = create


def timed(experiment, **options):
    start = time.perf_counter()
    history = experiment(seed=0, jitter=0.005, **options)
    return time.perf_counter() - start, history


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--rope", type=int, default=200, help="rope winding iterations")
    parser.add_argument("--cloth", type=int, default=100, help="cloth spreading iterations")
    args = parser.parse_args()
    cases = {
        "rope winding": (rope_winding, args.rope),
        "cloth 15 x 15": (cloth_spreading, args.cloth),
    }
    seconds = {(case, way): [] for case in cases for way in ("before", "today")}
    last = {}
    for _ in range(args.repeats):
        for case, (experiment, iterations) in cases.items():
            with multibodies():
                spent, last[case, "before"] = timed(experiment, iterations=iterations)
            seconds[case, "before"].append(spent)
            spent, last[case, "today"] = timed(experiment, iterations=iterations)
            seconds[case, "today"].append(spent)
    print(
        "| run | iterations | bodies | wall time (median) | today / before | last rho | coverage |"
    )
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for case, (_, iterations) in cases.items():
        before = np.median(seconds[case, "before"])
        for way, bodies in (("before", "btMultiBody"), ("today", "btRigidBody")):
            median = np.median(seconds[case, way])
            history = last[case, way]
            coverage = history.coverage[-1]
            print(
                f"| {case} | {iterations} | {bodies} | {median:.2f} s | {median / before:.2f} "
                f"| {history.errors[-1]:.1f} m | "
                + ("-" if np.isnan(coverage) else f"{100 * coverage:.1f} %")
                + " |"
            )


if __name__ == "__main__":
    main()

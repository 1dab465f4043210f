"""What the stretching limits, a Controller and a History hold at the paper's scale and beyond.

    .venv/bin/python benchmarks/memory.py [--sizes 45 100]

For an n x n cloth laid flat (its geodesic distances are then the Euclidean ones, made with
scipy's cdist), each size runs in a process of its own and reports: the bytes of D, of the
StretchLimits' arrays, the peak resident memory after building a Controller and after one
`Controller.step` with every pair stretched (the cloth grown by a fifth), that step's time,
and the bytes a 400-iteration History of two grippers would hold.
"""

import argparse
import json
import resource
import subprocess
import sys
import time

import numpy as np


def one(n):
    from scipy.spatial.distance import cdist

    import dimrig
    from dimrig.params import ControllerParams
    from dimrig.scenes import flat_grid

    rest = flat_grid(n, 0.5)
    D = cdist(rest, rest)
    grasped = [np.array([0, 1, n, n + 1]), np.array([n - 1, n - 2, 2 * n - 1, 2 * n - 2])]
    params = ControllerParams(k=14.0, lam=0.005, beta=2000.0, alpha=0.005, rotation_scale=50.0)
    controller = dimrig.Controller(D, grasped, params)
    built = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    limits = controller.stretch_limits
    held = sum(a.nbytes for a in vars(limits).values() if isinstance(a, np.ndarray))
    points = rest.mean(axis=0) + 1.2 * (rest - rest.mean(axis=0))
    poses = np.stack([dimrig.pose_from([0, 0, 0], points[g].mean(0)) for g in grasped])
    desired = np.zeros_like(points)
    start = time.perf_counter()
    controller.step(points, poses, desired)
    seconds = time.perf_counter() - start
    stepped = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    P, T, G = n * n, 400, 2
    history = 8 * (
        T * (P * 3 + G * 16 + G + G * 6 + 4)
    )  # points, poses, clearance, commands, scalars
    return dict(
        n=n,
        P=P,
        D=D.nbytes,
        limits=held,
        built=built,
        stepped=stepped,
        step=seconds,
        history=history,
    )


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[45, 100])
    parser.add_argument("--one", type=int, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.one:
        print(json.dumps(one(args.one)))
        return
    print(
        "| cloth | P | D | StretchLimits | peak after Controller() | peak after a step | step "
        "| History of 400 |"
    )
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for n in args.sizes:
        out = subprocess.run(
            [sys.executable, __file__, "--one", str(n)], capture_output=True, text=True, check=True
        )
        r = json.loads(out.stdout.strip().splitlines()[-1])
        mb = lambda b: f"{b / 2**20:,.0f} MB"  # noqa: E731
        print(
            f"| {n} x {n} | {r['P']} | {mb(r['D'])} | {mb(r['limits'])} | {mb(r['built'])} | "
            f"{mb(r['stepped'])} | {1e3 * r['step']:.0f} ms | {mb(r['history'])} |"
        )


if __name__ == "__main__":
    main()

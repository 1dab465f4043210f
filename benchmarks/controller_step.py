"""Median time of one Controller.step beside the literal transcription (dimrig.reference).

    make bench        or        .venv/bin/python benchmarks/controller_step.py [--repeats N]

The states are what the controller sees mid-task: a rope bent into an arc, and a cloth
rolled part-way onto a cylinder, every length kept ("slack"), with one gripper pulled
2 cm too far, so that many pairs are stretched past lambda ("pulled"), or grown by a fifth
about its centre, so that every pair is ("every pair stretched", the paper's 45 x 45 cloth
as pybullet lets it sag). Each gripper has an obstacle point 5 cm away, so every part of
Algorithm 3 runs. Beside each step, scipy's pdist on the same points, the all-pairs floor.
"""

import argparse
import platform
import time

import numpy as np
from scipy.spatial.distance import pdist, squareform

import dimrig
from dimrig import reference
from dimrig.params import ControllerParams


def cloth_case(n, pull, grow=1.0):
    x, y = np.meshgrid(np.linspace(0, 0.5, n), np.linspace(0, 0.5, n))
    rest = np.c_[x.ravel(), y.ravel(), np.zeros(n * n)]
    bend = rest[:, 0] / 0.4
    points = np.c_[0.4 * np.sin(bend), rest[:, 1], 0.4 * (1 - np.cos(bend))]
    # Each gripper pinches the 2 x 2 nodes at its corner (three or more off one line: full rank).
    grasped = [np.array([0, 1, n, n + 1]), np.array([n - 1, n - 2, 2 * n - 1, 2 * n - 2])]
    points[grasped[0]] += [-pull, 0.0, 0.0]
    points = points.mean(axis=0) + grow * (points - points.mean(axis=0))
    poses = np.stack([dimrig.pose_from([0, 0.3, 0.1], points[g].mean(0)) for g in grasped])
    params = dict(k=14.0, lam=0.005, beta=2000.0, alpha=0.005, rotation_scale=50.0)
    return rest, grasped, points, poses, params, True


def rope_case(n):
    rest = np.c_[np.linspace(0, 1.25, n), np.zeros(n), np.zeros(n)]
    arc = rest[:, 0] / 0.6
    points = np.c_[0.6 * np.sin(arc), 0.6 * (1 - np.cos(arc)), np.zeros(n)]
    grasped = [np.array([0])]
    poses = dimrig.pose_from([0, 0, 0], points[0])[None]
    params = dict(k=10.0, lam=0.005, beta=200.0, alpha=0.005, rotation_scale=1.0)
    return rest, grasped, points, poses, params, False


def median_seconds(call, repeats):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        call()
        times.append(time.perf_counter() - start)
    return float(np.median(times))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=300, help="repeats of the fast step")
    parser.add_argument("--literal-repeats", type=int, default=3)
    args = parser.parse_args()
    rng = np.random.default_rng(0)
    cases = [("rope, G=1, translation only", 50, rope_case(50))]
    for n in (20, 25, 45, 50):
        for state, pull, grow in (
            ("slack", 0.0, 1.0),
            ("pulled", 0.02, 1.0),
            ("every pair stretched", 0.0, 1.2),
        ):
            if state.startswith("every") and n == 20:
                continue
            cases.append(
                (f"cloth {n} x {n}, G=2, rotation on, {state}", n * n, cloth_case(n, pull, grow))
            )
    print(f"# Controller.step, median of {args.repeats} (literal: {args.literal_repeats})")
    print(
        f"# {platform.processor() or platform.machine()}, numpy {np.__version__}, "
        f"python {platform.python_version()}"
    )
    print(
        "| case | P | fast step | pdist | step / pdist | literal step | speed-up | "
        "pairs stretched |"
    )
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for name, P, case in cases:
        print(measure(name, P, case, args.repeats, args.literal_repeats, rng))


def measure(name, P, case, repeats, literal_repeats, rng):
    rest, grasped, points, poses, params, rotation = case
    D = dimrig.geodesic_distances(rest)
    desired = rng.normal(scale=0.01, size=points.shape)
    closest = [(pose[:3, 3], pose[:3, 3] - [0.0, 0.0, 0.05]) for pose in poses]
    controller = dimrig.Controller(D, grasped, ControllerParams(**params, rotation=rotation))

    def fast():
        return controller.step(points, poses, desired, closest)

    def literal():
        return reference.controller_step(
            points,
            poses,
            desired,
            D,
            grasped,
            params["k"],
            params["lam"],
            params["beta"],
            params["alpha"],
            closest,
            rotation,
            params["rotation_scale"],
            push="speed",  # the controller's default, so that the two compute the same thing
        )

    fast_time = median_seconds(fast, repeats)
    floor = median_seconds(lambda: pdist(points), repeats)
    literal_time = median_seconds(literal, literal_repeats)
    disagreement = np.abs(fast() - literal()).max()
    assert disagreement < 1e-9, f"fast and literal disagree by {disagreement}"
    stretched = int(np.count_nonzero(pdist(points) - squareform(D, checks=False) > params["lam"]))
    return (
        f"| {name} | {P} | {fast_time * 1e3:.3f} ms | {floor * 1e3:.3f} ms | "
        f"{fast_time / floor:.1f} | {literal_time * 1e3:.0f} ms | "
        f"{literal_time / fast_time:.0f}x | {stretched} of {P * (P - 1) // 2} |"
    )


if __name__ == "__main__":
    main()

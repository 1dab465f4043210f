"""What each Jacobian model (dimrig.models) costs a controller step, beside the paper's.

    .venv/bin/python benchmarks/models.py [--repeats N]

For the rope (P = 50, one gripper, translation only) and cloths of 15 x 15 and 45 x 45 nodes
(two grippers, rotation on), the states of benchmarks/controller_step.py ("slack"): the median
time of one `Controller.step` with each model, and of its `observe` after a move, in the same
run. The learning models are warmed up first with random moves, so that the least-squares
window is full (its fit is what it costs from then on).
"""

import argparse
import platform
from functools import partial

import numpy as np
from controller_step import cloth_case, median_seconds, rope_case

import dimrig
from dimrig.experiments.control import model_from_spec, model_name
from dimrig.params import ControllerParams

SPECS = [
    "rigidity",
    {"kind": "rigidity", "k_rotation": 28.0},
    {"kind": "adaptive", "learning_rate": 0.1},
    {"kind": "least_squares", "window": 10},
    {"kind": "least_squares", "window": 40},
]


def time_case(name, case, repeats, rng):
    """The table's rows for one state: each model's step and observe, the paper's beside."""
    rest, grasped, points, poses, params, rotation = case
    D = dimrig.geodesic_distances(rest)
    desired = 0.01 * np.tile([0.0, 0.0, 1.0], (len(points), 1))
    closest = [(pose[:3, 3], pose[:3, 3] + [0.05, 0, 0]) for pose in poses]
    paper = dimrig.Controller(D, grasped, ControllerParams(**params, rotation=rotation))
    baseline = median_seconds(partial(paper.step, points, poses, desired, closest), repeats)
    rows = []
    for spec in SPECS:
        model = model_from_spec(spec, paper.model)
        # the rotation columns' scale is the model's own (a Controller refuses a second one)
        shaping = paper.params.varied(rotation_scale=1.0)
        controller = dimrig.Controller(D, grasped, shaping, model=model)
        moves = [
            (
                rng.normal(0.0, 0.003, (len(grasped), 6)),
                points + rng.normal(0.0, 0.001, points.shape),
            )
            for _ in range(50)
        ]
        for twists, after in moves:  # warm up: the window full, J learned
            model.observe(points, poses, twists, after)
        step = median_seconds(partial(controller.step, points, poses, desired, closest), repeats)
        observe = median_seconds(partial(model.observe, points, poses, *moves[-1]), repeats)
        rows.append(
            f"| {name} | {len(points)} | {model_name(spec)} | {1000 * step:.3f} ms | "
            f"{step / baseline:.2f} | {1000 * observe:.3f} ms |"
        )
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=200)
    args = parser.parse_args()
    print(f"numpy {np.__version__}, {platform.processor() or platform.machine()}")
    print("| case | P | model | step | step / paper's | observe |")
    print("| --- | --- | --- | --- | --- | --- |")
    rng = np.random.default_rng(0)
    cases = {
        "rope": rope_case(50),
        "cloth 15 x 15": cloth_case(15, 0.0),
        "cloth 45 x 45": cloth_case(45, 0.0),
    }
    for name, case in cases.items():
        print("\n".join(time_case(name, case, args.repeats, rng)), flush=True)


if __name__ == "__main__":
    main()

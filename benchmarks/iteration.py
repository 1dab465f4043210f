"""Where one iteration of the main loop spends its time, per scale: the simulator, sensing,
the controller, and the loop's own bookkeeping.

    .venv/bin/python benchmarks/iteration.py [--iterations 20]

Each case is the experiment's own world, task and controller (rope winding; cloth spreading
at 15 x 15 and 30 x 30 nodes, and the paper's 45 x 45 as `--paper-scale` runs it,
`experiments.cloth.PAPER_SCALE`, beside the paper's scale as it ran before 2026-12-17: the
old settings, its bodies pybullet's default multibodies), run by `dimrig.run` for a few
iterations after the world has settled. The world and the controller are wrapped by timers:
"simulator" is `move_grippers` (pybullet stepping the scene), "sensing" is `sense_points`,
`gripper_poses` and `closest`, "controller" is `Controller.step` (Algorithm 3, lines
7-18), and "bookkeeping" is the rest of the iteration (the task's targets and rho, the
History's strain and coverage). Medians over the iterations, in milliseconds.
"""

import argparse
import time
from collections import defaultdict
from contextlib import nullcontext

import numpy as np
from rigid_bodies import multibodies  # benchmarks/rigid_bodies.py: run this as a script

from dimrig import Controller, run
from dimrig.experiments.cloth import (
    CLOTH_SIZE,
    COVERED,
    PAPER_SCALE,
    corner_patch,
    settle,
    settle_commands,
)
from dimrig.params import CLOTH_SPREADING, ROPE_WINDING
from dimrig.scenes import CYLINDER, ROPE_START, TABLE, TABLE_TOP, cylinder_targets, table_targets
from dimrig.tasks import Coverage
from dimrig.worlds import BulletCloth, BulletRope, open_world


class Timed:
    """`target` with the named methods timed into `spent[name]`, per iteration."""

    def __init__(self, target, spent, kinds):
        self._target, self._spent, self._kinds = target, spent, kinds

    def __getattr__(self, name):
        attribute = getattr(self._target, name)
        if name not in self._kinds:
            return attribute

        def timed(*args, **kwargs):
            start = time.perf_counter()
            try:
                return attribute(*args, **kwargs)
            finally:
                self._spent[self._kinds[name]] += time.perf_counter() - start

        return timed


# --paper-scale's settings before the study of benchmarks/cloth_settings.py: springs 120, time
# step 1/720 s, 12 + 18 sub-steps a command, face contact
PAPER_SCALE_BEFORE = dict(
    PAPER_SCALE,
    world_options=dict(stiffness=120.0, dt=1 / 720, steps_per_command=12, settle_steps=18),
)

WORLD = {
    "move_grippers": "simulator",
    "sense_points": "sensing",
    "gripper_poses": "sensing",
    "closest": "sensing",
}


def cloth(n, covered=COVERED, world_options=None):
    """The spreading cloth of n x n nodes; `world_options`, the world's options, go to
    BulletCloth (PAPER_SCALE's)."""
    grasp = [corner_patch(n, corner, 2) for corner in (n * (n - 1), n * n - 1)]
    world = open_world(
        BulletCloth,
        world_options,
        n=n,
        size=CLOTH_SIZE,
        grasp=grasp,
        table=TABLE,
        corner=(-CLOTH_SIZE / 2, -0.6),
        height=TABLE_TOP + 0.03,
    )
    settle(world, settle_commands(world))
    controller = Controller.for_world(world, CLOTH_SPREADING)
    return world, Coverage(table_targets(), covered=covered), controller


def rope():
    world = BulletRope(cylinder=CYLINDER, start=ROPE_START)
    controller = Controller.for_world(world, ROPE_WINDING)
    return world, Coverage(cylinder_targets(), covered=0.01), controller


def measure(make, iterations):
    world, task, controller = make()
    with world:
        run(world, task, controller, 2)  # warm up the caches
        totals = []
        parts = defaultdict(list)
        for _ in range(iterations):
            spent = defaultdict(float)
            timed_world = Timed(world, spent, WORLD)
            timed_controller = Timed(controller, spent, {"step": "controller"})
            start = time.perf_counter()
            run(timed_world, task, timed_controller, 1)
            total = time.perf_counter() - start
            totals.append(total)
            for name in ("simulator", "sensing", "controller"):
                parts[name].append(spent[name])
            parts["bookkeeping"].append(total - sum(spent.values()))
        return (
            len(world.rest_points),
            np.median(totals),
            {k: np.median(v) for k, v in parts.items()},
        )


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--iterations", type=int, default=20)
    parser.add_argument("--sizes", type=int, nargs="*", default=[15, 30])
    args = parser.parse_args()
    print(
        "| case | P | iteration | simulator | sensing | controller | bookkeeping "
        "| controller share |"
    )
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    cases = [("rope winding", rope)] + [
        (f"cloth {n} x {n}", lambda n=n: cloth(n)) for n in args.sizes
    ]
    # the paper's scale as it was before the settings study (benchmarks/cloth_settings.py) and
    # before pybullet's bodies became rigid bodies, beside today's PAPER_SCALE, in the same run
    cases.append(("cloth 45 x 45, before", lambda: cloth(**PAPER_SCALE_BEFORE)))
    cases.append(("cloth 45 x 45, PAPER_SCALE", lambda: cloth(**PAPER_SCALE)))
    for name, make in cases:
        with multibodies() if name.endswith("before") else nullcontext():
            P, total, parts = measure(make, args.iterations)
        ms = {k: f"{1e3 * v:.1f} ms" for k, v in parts.items()}
        print(
            f"| {name} | {P} | {1e3 * total:.1f} ms | {ms['simulator']} | {ms['sensing']} | "
            f"{ms['controller']} | {ms['bookkeeping']} | "
            f"{100 * parts['controller'] / total:.1f} % |"
        )


if __name__ == "__main__":
    main()

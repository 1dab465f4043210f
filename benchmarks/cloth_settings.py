"""pybullet's cloth at the paper's 45 x 45 nodes under several settings: what each costs and
whether it keeps the cloth whole.

    .venv/bin/python benchmarks/cloth_settings.py [--iterations 400] [--only NAME ...]

Each setting is `experiments.cloth_spreading` at the paper's scale (`PAPER_SCALE`) with some
of the cloth's or the world's options changed, run in a process of its own for `iterations`
(seed 0, the figures' jitter). A row: the median wall time of one command (`move_grippers`)
over the run, the largest strain of any pair once the cloth has settled (before control) and
how many pairs are then past lambda, the iterations whose largest strain is above 100 % (a
torn cloth), the largest strain during control, and the coverage at the end. The settings of
one invocation run one after another; invocations run side by side share the cores, and their
times then compare only roughly (benchmarks/README.md says how its table was run).
"""

import argparse
import json
import subprocess
import sys
import time

import numpy as np

BEFORE = dict(stiffness=120.0, dt=1 / 720, steps_per_command=12, settle_steps=18)
SETTINGS = {
    # what `--paper-scale` ran before this study: springs 120, dt 1/720 s, 12 + 18 sub-steps,
    # face contact, margin 5 mm, the clamp over metres and radians
    "before": dict(BEFORE, radian_length=1.0),
    "12 + 6": dict(BEFORE, settle_steps=6, radian_length=1.0),
    "dt 1/480, 8 + 4": dict(
        BEFORE, dt=1 / 480, steps_per_command=8, settle_steps=4, radian_length=1.0
    ),
    "margin 2 mm": dict(BEFORE, margin=0.002, radian_length=1.0),
    "margin 1 cm": dict(BEFORE, margin=0.01, radian_length=1.0),
    "damping 1": dict(BEFORE, damping=1.0, radian_length=1.0),
    "12 + 0": dict(BEFORE, settle_steps=0, radian_length=1.0),
    "dt 1/600, 10 + 5": dict(
        BEFORE, dt=1 / 600, steps_per_command=10, settle_steps=5, radian_length=1.0
    ),
    "solver 10, 12 + 6": dict(BEFORE, settle_steps=6, solver_iterations=10, radian_length=1.0),
    "friction 0.2": dict(BEFORE, friction=0.2, radian_length=1.0),
    "dt 1/1440, 24 + 12": dict(
        BEFORE, dt=1 / 1440, steps_per_command=24, settle_steps=12, radian_length=1.0
    ),
    "springs 300": dict(BEFORE, stiffness=300.0, radian_length=1.0),
    "dt 1/1440, 8 + 4 (PAPER_SCALE)": dict(
        BEFORE, dt=1 / 1440, steps_per_command=8, settle_steps=4, radian_length=1.0
    ),
    "sdf 1 cm": dict(BEFORE, sdf_voxel=0.01, radian_length=1.0),
}


def measure(name, iterations, settle=None):
    """One setting's row, computed in this process; `settle` still commands before control
    (default: the experiment's own, `SETTLE_SECONDS` of simulated time)."""
    from scipy.spatial.distance import pdist, squareform

    import dimrig.experiments.cloth as experiment
    from dimrig.experiments.cloth import PAPER_SCALE, cloth_spreading
    from dimrig.figures.figure_runs import JITTER
    from dimrig.params import CLOTH_SPREADING
    from dimrig.worlds import SimulationError
    from dimrig.worlds.bullet.base import BulletWorld

    spent = []
    move = BulletWorld.move_grippers

    def timed(world, qdot):
        start = time.perf_counter()
        move(world, qdot)
        spent.append(time.perf_counter() - start)

    BulletWorld.move_grippers = timed
    settling = []
    own = experiment.settle_commands

    def settle_commands(world):
        settling.append(own(world) if settle is None else settle)
        return settling[-1]

    experiment.settle_commands = settle_commands
    world = dict(SETTINGS[name])  # the world's options, and perhaps the clamp's radian
    clamp = {"radian_length": world.pop("radian_length")} if "radian_length" in world else {}
    options = dict(
        PAPER_SCALE, world_options={**PAPER_SCALE["world_options"], **world}, params=clamp
    )
    start = time.perf_counter()
    try:
        history = cloth_spreading(iterations=iterations, seed=0, jitter=JITTER, **options)
    except SimulationError as error:
        return {"setting": name, "error": str(error), "commands": len(spent), "settle": settling}
    wall = time.perf_counter() - start
    n = options["n"]
    from dimrig.scenes import flat_grid

    rest = pdist(flat_grid(n, 0.5))
    settled = pdist(history.points[0])
    during = history.stretch[1:]
    from dimrig.stretching import StretchLimits

    limits = StretchLimits(squareform(rest), CLOTH_SPREADING.lam)
    tears = []
    for t in np.flatnonzero(history.stretch > 1.0)[:20]:
        i, j, worst = limits.most_stretched(history.points[t])
        tears.append(
            [int(t), int(i % n), int(i // n), int(j % n), int(j // n), round(worst, 2)]
            + np.round(history.points[t][[i, j]], 3).ravel().tolist()
        )
    return {
        "tears": tears,
        "setting": name,
        "command_s": float(np.median(spent[settling[0] :])),  # after the cloth has settled
        "rest_strain": float(history.stretch[0]),
        "rest_pairs_past_lambda": int(np.sum(settled - rest > CLOTH_SPREADING.lam)),
        "torn_iterations": int(np.sum(during > 1.0)),
        "peak_strain": float(during.max()),
        "coverage_end": float(history.coverage[-1]),
        "coverage": [float(c) for c in history.coverage[:: max(1, iterations // 8)]],
        "iterations": iterations,
        "radian_length": clamp.get("radian_length", "default"),
        "wall_s": wall,
    }


def row(result):
    """A line of benchmarks/README.md's settings table."""
    if "error" in result:
        return (
            f"| {result['setting']} | - | - | - | blew up after {result['commands']} commands | - |"
        )
    return (
        f"| {result['setting']} | {result['command_s']:.2f} s | "
        f"{100 * result['rest_strain']:.1f} %, {result['rest_pairs_past_lambda']} pairs | "
        f"{result['torn_iterations']} of {result['iterations']} (peak "
        f"{100 * result['peak_strain']:.0f} %) | {100 * result['coverage_end']:.0f} % |"
    )


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--iterations", type=int, default=400)
    parser.add_argument("--only", nargs="*", default=list(SETTINGS))
    parser.add_argument("--json", help="also append each setting's measurements to this file")
    parser.add_argument(
        "--settle-commands", type=int, help="still commands before control (default: 2.08 s)"
    )
    parser.add_argument("--one", help=argparse.SUPPRESS)  # a worker: measure this one
    args = parser.parse_args()
    if args.one:
        print(json.dumps(measure(args.one, args.iterations, args.settle_commands)))
        return
    unknown = [name for name in args.only if name not in SETTINGS]
    if unknown:
        raise SystemExit(f"--only: no setting {unknown[0]!r}; there are {list(SETTINGS)}")
    print(
        "| setting | a command | settled: largest strain, pairs past lambda "
        "| iterations above 100 % strain | coverage at the end |"
    )
    print("| --- | --- | --- | --- | --- |")
    for name in args.only:
        settle = (
            [] if args.settle_commands is None else ["--settle-commands", str(args.settle_commands)]
        )
        out = subprocess.run(
            [sys.executable, __file__, "--one", name, "--iterations", str(args.iterations)]
            + settle,
            check=True,
            capture_output=True,
            text=True,
        ).stdout
        result = json.loads(out.strip().splitlines()[-1])
        if args.json:
            with open(args.json, "a") as file:
                file.write(json.dumps(result) + "\n")
        print(row(result), flush=True)


if __name__ == "__main__":
    main()

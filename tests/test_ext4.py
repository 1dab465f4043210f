"""ext4, the two engines: its verdicts follow the data, and it draws from real runs of both."""

import numpy as np
import pytest
from helpers import needs_bullet

from dimrig.analysis import claims
from dimrig.figures.engines import ENGINES, NOISE, PANELS, draw_ext4


def _seeds(*runs):
    """claims' input for one panel, (errors, coverage) each (seeds, iterations), from one
    (errors, coverage) pair of curves a seed."""
    errors, coverage = zip(*runs, strict=True)
    return np.array(errors, dtype=float), np.array(coverage, dtype=float)


def test_the_verdicts_say_on_which_engine_each_claim_holds():
    good = {
        ("rope", "bullet", 0.0): _seeds(([9, 5], [0, 0.1]), ([9, 5], [0, 0.1])),
        ("cloth", "bullet", 0.0): _seeds(([9, 2], [0.3, 0.95]), ([9, 2], [0.3, 0.95])),
        ("cloth", "bullet", NOISE): _seeds(([9, 2], [0.3, 0.9]), ([9, 10], [0.3, 0.2])),
        ("rope", "mujoco", 0.0): _seeds(([9, 5], [0, 0.1]), ([9, 9.5], [0, 0.0])),
        ("cloth", "mujoco", 0.0): _seeds(([9, 2], [0.3, 0.95]), ([9, 4], [0.3, 0.6])),
        ("cloth", "mujoco", NOISE): _seeds(([9, 2], [0.3, 0.9]), ([9, 2], [0.3, 0.9])),
    }
    verdicts = claims(good)
    assert verdicts["fig2", "bullet"][0] and not verdicts["fig2", "mujoco"][0]
    assert verdicts["fig5", "bullet"][0] and not verdicts["fig5", "mujoco"][0]
    assert verdicts["fig7", "bullet"][0] and not verdicts["fig7", "mujoco"][0]
    assert verdicts["fig2", "mujoco"][1] == "rho fell in 1 of 2 seeds"


@needs_bullet
def test_ext4_draws_both_engines_from_their_runs(tmp_path, monkeypatch):
    pytest.importorskip("mujoco")  # the optional extra, which `make` installs
    from dimrig.experiments import cloth_spreading, rope_winding
    from dimrig.experiments.engines import cloth_probe, rope_probe
    from dimrig.figures import engines

    monkeypatch.setitem(engines.SEEDS, True, [0, 1])
    results = {}
    for engine in ENGINES:
        for seed in (0, 1):
            for task, noise in PANELS:
                run = rope_winding if task == "rope" else cloth_spreading
                options = {} if task == "rope" else {"n": 5}
                results[task, engine, noise, seed] = run(
                    iterations=3, noise=noise, seed=seed, engine=engine, jitter=0.005, **options
                )
        results["probe", engine, "rope"] = rope_probe(engine, world_options=dict(n=10, length=0.25))
        results["probe", engine, "cloth"] = cloth_probe(engine, n=4)
    paths, shows, differs = draw_ext4(tmp_path, True, results)
    assert all(path.exists() for path in paths)
    with np.load(tmp_path / "ext4-two-engines.npz") as data:
        assert data["rope_mujoco_0mm_errors"].shape == (2, 3)
        assert (
            data["probe_cloth_hang_strain_bullet"]
            == results["probe", "bullet", "cloth"]["hang_strain"]
        )
    assert "rope at 0 mm on mujoco" in shows and "Fig. 2's claim" in differs

"""The committed figures/README.md says what the committed data shows: its numbers are
recomputed here from the .npz files beside it, so that an index and data from different runs
(or a sentence written by hand) fail."""

import re
from pathlib import Path

import numpy as np
import pytest

from dimrig.figures import winding_speed

FIGURES = Path(__file__).resolve().parents[1] / "figures"


def _row(name):
    index = (FIGURES / "README.md").read_text()
    if "--quick" in index.splitlines()[2]:
        pytest.skip("figures/ holds the --quick versions")
    return next(line for line in index.splitlines() if line.startswith(f"| {name} |"))


def _medians(row, unit):
    """{level: median} from "<level> mm: <median> (<low>-<high>) <unit>" in a row."""
    found = re.findall(rf"(\d+) mm: ([\d.]+) \([\d.]+-[\d.]+\) {unit}", row)
    return {int(level): float(median) for level, median in found}


def test_fig3_names_the_k_that_its_data_says_is_fastest():
    row = _row("fig3")
    with np.load(FIGURES / "fig3-rope-winding-k.npz") as data:
        curves = dict(zip(data["values"].tolist(), data["errors"], strict=True))
    assert min(len(values) for values in curves.values()) >= 5  # seeds behind every curve
    speed = winding_speed(curves)
    T = next(iter(curves.values())).shape[1]
    every = [k for k in curves if all(n is not None for n in speed[k])]
    fastest = min(every, key=lambda k: np.median([T if n is None else n for n in speed[k]]))
    assert f"fastest k = {fastest:g} /m" in row


def test_fig4_and_fig7_state_their_data_s_medians():
    for name, file, key, unit, scale in (
        ("fig4", "fig4-rope-winding-noise.npz", "errors", "m", 1.0),
        ("fig7", "fig7-cloth-spreading-noise.npz", "extra", "%", 1.0),
    ):
        stated = _medians(_row(name), unit)
        with np.load(FIGURES / file) as data:
            assert data[key].shape[1] >= 5, name  # seeds behind every curve
            for sigma, values in zip(data["values"], data[key], strict=True):
                median = np.median(scale * values[:, -1])
                assert stated[round(1000 * sigma)] == pytest.approx(median, abs=0.51), name

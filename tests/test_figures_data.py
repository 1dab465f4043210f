"""The committed figures/README.md says what the committed data shows: its numbers are
recomputed here from the .npz files beside it, so that an index and data from different runs
(or a sentence written by hand) fail."""

import re
from pathlib import Path

import numpy as np
import pytest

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


def test_fig3_names_the_k_that_its_data_says_converges_fastest():
    """Converged: 90 % of the way from a run's start to the lowest median rho of any k; the
    fastest is the k with the lowest median over the seeds, among those that converge in
    every seed (computed here without the library's helpers)."""
    row = _row("fig3")
    with np.load(FIGURES / "fig3-rope-winding-k.npz") as data:
        ks, errors = data["values"], data["errors"]  # (K,), (K, seeds, T)
    assert errors.shape[1] >= 5  # seeds behind every curve
    floor = np.median(errors, axis=1).min()
    mark = errors[:, :, :1] - 0.9 * (errors[:, :, :1] - floor)
    below = errors <= mark
    first = np.where(below.any(axis=2), below.argmax(axis=2), -1)  # (K, seeds), -1: never
    converging = np.all(first >= 0, axis=1)
    fastest = ks[converging][np.argmin(np.median(first[converging], axis=1))]
    assert f"converged): fastest k = {fastest:g} /m" in row


def test_fig4_and_fig7_state_their_data_s_medians():
    for name, file, key, unit, digits in (
        ("fig4", "fig4-rope-winding-noise.npz", "errors", "m", 1),
        ("fig7", "fig7-cloth-spreading-noise.npz", "extra", "%", 0),
    ):
        stated = _medians(_row(name), unit)
        with np.load(FIGURES / file) as data:
            assert data[key].shape[1] >= 5, name  # seeds behind every curve
            for sigma, values in zip(data["values"], data[key], strict=True):
                median = np.median(values[:, -1])
                assert stated[round(1000 * sigma)] == round(median, digits), name


def test_ext1_states_the_cloth_coverage_its_data_holds():
    differs = next(
        line
        for line in (FIGURES / "README.md").read_text().splitlines()
        if line.startswith("- **ext1**")
    )
    best, coverage = re.search(
        r"best fixed k is ([\d.]+) /m \(final coverage (\d+) ", differs
    ).groups()
    with np.load(FIGURES / "ext1-k-tuning.npz") as data:
        covered = data[f"cloth_{float(best)}_coverage"]
    assert len(covered) >= 5
    assert int(coverage) == round(100 * np.median(covered))


def test_fig5_at_the_paper_s_scale_holds_whole_converged_runs_over_five_seeds():
    """Fig. 5 at 45 x 45: at least 5 seeds, each run either stopped by the book's rule
    (`Converged`, recomputed here by hand) or at its cap, the cloth never torn (strain at most
    1.0 in any iteration), and the index stating where each run stopped."""
    row = _row("fig5-paper-scale")
    with np.load(FIGURES / "fig5-cloth-spreading-paper-scale.npz") as data:
        coverage, stretch, lengths = data["coverage"], data["stretch"], data["lengths"]
    assert len(lengths) >= 5

    def stops(curve):  # the rule, by hand: improved on its start, then no new best
        before = curve[:-100].max()
        return before >= curve[0] + 0.01 and curve[-100:].max() - before < 0.01

    for curve, strain, length in zip(coverage, stretch, lengths, strict=True):
        assert strain[:length].max() <= 1.0
        curve = curve[:length]
        assert stops(curve) or length == 2000
        assert not any(stops(curve[:t]) for t in range(101, length))  # not any earlier
    assert ", ".join(str(n) for n in lengths) in row
    assert "tore in none of its" in row


def test_fig7_at_the_paper_s_scale_holds_whole_converged_runs_at_two_noise_levels():
    """Fig. 7 at 45 x 45: at least 5 seeds at 0 and at 20 mm, each run stopped by the rule or
    its cap, the cloth never torn, and the index's medians and diverged counts those of the
    data (recomputed here)."""
    row = _row("fig7-paper-scale")
    with np.load(FIGURES / "fig7-cloth-spreading-noise-paper-scale.npz") as data:
        sigmas, errors, coverage = data["values"], data["errors"], data["extra"]
        stretch, lengths = data["stretch"], data["lengths"]
    assert [round(1000 * s) for s in sigmas] == [0, 20] and errors.shape[1] >= 5
    seeds = errors.shape[1]
    assert len(lengths) == len(stretch) == len(sigmas) * seeds
    for strain, length in zip(stretch, lengths, strict=True):
        assert strain[:length].max() <= 1.0 and 100 < length <= 2000
    for sigma, curves, covered in zip(sigmas, errors, coverage, strict=True):
        median = round(np.median(covered[:, -1]))
        assert f"{round(1000 * sigma)} mm: {median} (" in row
        diverged = int(np.sum(curves[:, -1] > curves[:, 0]))
        assert f"{round(1000 * sigma)} mm: {diverged}" in row.split("rho above its start: ")[1]
    assert ", ".join(str(n) for n in lengths) in row
    assert "tore in none of its" in row

"""The results a chapter states in its prose are the book's figures' data: each sentence's
numbers are computed here from figures/*.npz and looked for in the chapter's markdown, so
remaking the figures with numbers that moved fails here, naming the sentence to rewrite."""

import json
import re
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from dimrig.analysis import table_clearance
from dimrig.scenes import TABLE_TOP

ROOT = Path(__file__).resolve().parents[1]


def prose(chapter):
    """The chapter's markdown, its line breaks and runs of spaces made one space."""
    (path,) = (ROOT / "book").glob(f"{chapter:02d}-*.ipynb")
    cells = json.loads(path.read_text())["cells"]
    text = " ".join("".join(c["source"]) for c in cells if c["cell_type"] == "markdown")
    return re.sub(r"\s+", " ", text)


def data(name):
    with np.load(ROOT / "figures" / f"{name}.npz") as saved:
        return {key: saved[key] for key in saved.files}


def states(chapter, *sentences):
    text = prose(chapter)
    missing = [s for s in sentences if s not in text]
    assert not missing, f"chapter {chapter} no longer says what its data say: {missing}"


def test_chapter_6_states_fig_3():
    fig3 = data("fig3-rope-winding-k")
    ks, at_clamp = fig3["values"], np.median(fig3["at_clamp"], axis=1)
    iterations = fig3["errors"].shape[2]
    part_way = np.median(fig3["errors"][:, :, 200], axis=1)
    seldom = np.max(fig3["at_clamp"], axis=1) * iterations <= 1  # at most one step in the run
    never, always = ks[seldom], ks[at_clamp == 1]
    assert np.all(np.diff(never) > 0) and never.max() == ks.max()  # a run of the highest k
    states(
        6,
        f"from $k$ = {never.min():.0f} per metre on the step reaches the clamp at most once in "
        f"{iterations}",
        f"still above {np.floor(part_way[seldom].min()):.0f} m at iteration 200",
        f"(it starts at {np.median(fig3['errors'][:, :, 0]):.0f} m)",
        f"every $k$ from {always.min():.0f} to {always.max():.0f} per metre is at the clamp",
        f"lies between {np.floor(part_way[at_clamp == 1].min()):.0f} and "
        f"{np.ceil(part_way[at_clamp == 1].max()):.0f} m",
    )


def test_chapter_7_states_fig_5():
    fig5 = data("fig5-cloth-spreading")
    poses = np.zeros((*fig5["gripper_positions"].shape[:3], 4, 4))
    poses[..., :3, 3] = fig5["gripper_positions"]
    clearance = min(table_clearance(SimpleNamespace(gripper_poses=run)).min() for run in poses)
    ends = fig5["final_poses"][:, :, :3, 3]
    states(
        7,
        f"coverage climbs from {100 * np.median(fig5['coverage'][:, 0]):.0f} % of the table to "
        f"{100 * np.median(fig5['coverage'][:, -1]):.0f} %",
        f"at least {1000 * np.floor(10000 * clearance) / 10000:.1f} mm from it",
        f"at $y$ = {np.median(ends[..., 1]):.2f} m, "
        f"{1000 * (np.median(ends[..., 2]) - TABLE_TOP):.0f} mm above its top",
        f"ends covering {100 * np.median(fig5['coverage'][:, -1]):.0f} % of the table's targets",
    )


def test_chapter_7_states_the_paper_scale_coverage():
    paper = data("fig5-cloth-spreading-paper-scale")
    final = [
        curve[length - 1] for curve, length in zip(paper["coverage"], paper["lengths"], strict=True)
    ]
    states(7, f"the 45 x 45 one {100 * np.median(final):.0f} % within 1 cm")


def test_chapter_9_states_fig_8():
    fig8 = data("fig8-stretching-compensation")
    without, with_correction = fig8["without"].max(), fig8["with_correction"].max()
    assert without > 1.0 > with_correction  # torn (twice the natural distance) only without
    rho = fig8["errors_with_correction"]
    states(
        9,
        f"the largest strain reaches {100 * without:.0f} %",
        f"With the correction the largest strain stays at {100 * with_correction:.0f} %",
        f"grows from {rho[0]:.2f} m to {np.floor(10 * rho.max()) / 10:.1f} m at its peak",
    )


def test_chapter_11_states_ext2():
    ext2 = data("ext2-finite-difference")
    sizes = ext2["sizes"]
    rope, cloth = np.median(ext2["rope_fd"], axis=0), np.median(ext2["cloth_fd"], axis=0)
    states(
        11,
        f"a relative error of {rope.min():.2f} on the rope (at $h$ = "
        f"{1000 * sizes[np.argmin(rope)]:.0f} mm) and {cloth.min():.2f} on the cloth",
        f"against {np.median(ext2['rope_rigidity']):.2f} and "
        f"{np.median(ext2['cloth_rigidity']):.2f}, but {rope.max():.2f} and {cloth.max():.2f}",
    )


@pytest.mark.parametrize("engine", ["bullet", "mujoco"])
def test_chapter_14_states_ext4(engine):
    ext4 = data("ext4-two-engines")
    rope = np.median(ext4[f"rope_{engine}_0mm_errors"], axis=0)
    covered = 100 * np.median(ext4[f"cloth_{engine}_0mm_coverage"][:, -1])
    text = {
        "bullet": [
            f"pybullet's rope winds to a median $\\rho$ of {rope[-1]:.1f} m",
            f"where pybullet's covers {covered:.0f} %",
        ],
        "mujoco": [
            f"MuJoCo's reaches {rope.min():.1f} m at iteration {np.argmin(rope)}",
            f"to {rope[-1]:.1f} m at the end",
            f"ends below its start of {rope[0]:.0f} m",
            f"MuJoCo's cloth covers {covered:.0f} % of the table",
        ],
    }[engine]
    if engine == "bullet":
        assert rope[-1] - rope.min() < 1.0  # it stays wound: "and stays there"
    else:
        assert rope[-1] - rope.min() > 10 and rope[-1] < rope[0]  # climbs back, below its start
    states(14, *text)


def test_chapter_1_states_fig_1():
    from scipy.optimize import curve_fit

    table = np.loadtxt(
        ROOT / "figures" / "fig1-diminishing-rigidity.csv", delimiter=",", skiprows=1
    )
    distance, sideways, towed = table.T
    (k,), _ = curve_fit(lambda d, k: np.exp(-k * d), distance, sideways, p0=[10.0])
    (k_towed,), _ = curve_fit(lambda d, k: np.exp(-k * d), distance, towed, p0=[10.0])
    plateau = sideways[-1]
    off = np.flatnonzero(np.abs(sideways - plateau) > 0.01)  # as the chapter finds it
    assert abs(k_towed) < 0.05 and towed.min() >= 1.0 - 1e-9  # towed: every node all the way
    states(
        1,
        f"the fit gives k = {k:.1f} per metre",
        f"beyond {distance[off[-1] + 1]:.2f} m along the rope",
        f"the same share of the gripper's motion, {100 * plateau:.0f} %",
        f"with k = {k:.1f} per metre (the paper used 10)",
    )


def test_chapter_13_states_ext3():
    ext3 = data("ext3-jacobian-models")
    final = {}
    for task, count in (("rope", 6), ("cloth", 7)):
        labels = [str(x).split(": ", 1)[1] for x in ext3["labels"] if str(x).startswith(task)]
        assert len(labels) == count
        final[task] = {
            label: np.median(ext3[f"{task}_{i}_errors"][:, -1]) for i, label in enumerate(labels)
        }
    rope, cloth = final["rope"], final["cloth"]
    paper, bandit = "diminishing rigidity (the paper's)", "bandit over the models (KF-MANB)"
    learned = {m: v for m, v in rope.items() if m.startswith(("adaptive", "least squares"))}
    best_learned = min(learned, key=learned.get)
    best_cloth = min(cloth, key=cloth.get)
    assert min(rope, key=rope.get) == paper  # "the paper's model ends lowest"
    states(
        13,
        f"paper's model ends lowest, at a median final $\\rho$ of {rope[paper]:.1f} m",
        f"the bandit over the models ends at {rope[bandit]:.1f} m",
        f"the best of the learned models, {best_learned}, at {rope[best_learned]:.1f} m",
        f"{best_cloth} lowest at {cloth[best_cloth]:.1f} m, the paper's model at "
        f"{cloth[paper]:.1f} m",
    )


def test_chapter_10_states_ext1():
    ext1 = data("ext1-k-tuning")
    tuners = ("fit", "ucb1", "kalman")

    def rho(task, key, t):
        return np.median(ext1[f"{task}_{key}_errors"][:, t])

    def fixed(task):
        keys = {name.split("_")[1] for name in ext1 if name.startswith(task + "_")}
        return sorted(keys - set(tuners), key=float)

    end = ext1["rope_fit_errors"].shape[1] - 1
    rope_best = min(fixed("rope"), key=lambda k: rho("rope", k, end))
    assert rope_best == "10.0" == min(fixed("rope"), key=lambda k: rho("rope", k, 300))
    behind = {n: rho("rope", n, 300) / rho("rope", "10.0", 300) - 1 for n in ("kalman", "ucb1")}
    at_end = {n: rho("rope", n, end) / rho("rope", "10.0", end) - 1 for n in ("kalman", "ucb1")}
    assert max(at_end.values()) < 0.02  # "within 2 %"
    cloth_end = ext1["cloth_fit_errors"].shape[1] - 1
    cloth_best = min(fixed("cloth"), key=lambda k: rho("cloth", k, cloth_end))
    tuned = [rho("cloth", n, cloth_end) for n in tuners]
    short = [t / rho("cloth", cloth_best, cloth_end) - 1 for t in tuned]
    states(
        10,
        f"part-way ($\\rho$ {rho('rope', '10.0', 300):.1f} m after 300 commands) and at the end "
        f"({rho('rope', '10.0', end):.1f} m)",
        f"Kalman by {100 * behind['kalman']:.0f} % and UCB1 by {100 * behind['ucb1']:.0f} %",
        f"({rho('rope', 'kalman', end):.1f} and {rho('rope', 'ucb1', end):.1f} m)",
        f"the fit never winds the rope ({rho('rope', 'fit', end):.1f} m at the end)",
        f"the best fixed $k$ is {float(cloth_best):g} per m, not the paper's 14",
        f"it ends at {rho('cloth', cloth_best, cloth_end):.1f} m against the paper's "
        f"{rho('cloth', '14.0', cloth_end):.1f} m",
        f"the tuners end between {min(tuned):.1f} and {max(tuned):.1f} m, "
        f"{100 * min(short):.0f} % to {100 * max(short):.0f} % behind it",
    )
    assert rho("rope", "fit", end) > 0.9 * rho("rope", "fit", 0)  # "never winds"


def test_chapter_7_states_fig_7():
    fig7 = data("fig7-cloth-spreading-noise")
    rho, coverage, sigmas = fig7["errors"], fig7["extra"], fig7["values"]
    diverged = int(np.sum(rho[:, :, -1] > rho[:, :, 0]))
    assert diverged == 0 and sigmas[0] == 0 and np.isclose(sigmas[-1], 0.02)
    states(
        7,
        f"none of the {rho.shape[0] * rho.shape[1]} runs of the book's Fig. 7",
        f"falls only from {np.median(coverage[0, :, -1]):.0f} % without noise to "
        f"{np.median(coverage[-1, :, -1]):.0f} % at 20 mm",
    )


def test_chapter_8_states_fig_6():
    fig6 = data("fig6-collaborative-folding")
    pauses = fig6["frames"][
        2:-1
    ]  # the snapshots: the start, half the first pause, each pause's end
    rho = fig6["errors"][pauses]
    pairs = 98  # the 14 x 14 cloth's matched pairs, one per node of the user's half
    states(
        8,
        f"$\\rho$ over the {pairs} matched pairs is "
        + ", ".join(f"{r:.2f}" for r in rho[:-1])
        + f" and {rho[-1]:.2f} m at the ends of the user's three pauses",
        "a mean gap of "
        + ", ".join(f"{1000 * r / pairs:.0f}" for r in rho[:-1])
        + f" and {1000 * rho[-1] / pairs:.0f} mm a pair",
    )

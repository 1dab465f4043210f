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

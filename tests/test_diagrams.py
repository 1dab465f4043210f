"""The pictures of the book's ideas: each chapter draws its own, before the code, and each
picture shows what the library computes (a wrong lever arm, a flipped push, a clamp that
does not clamp would show, and fail here)."""

import json
import re
from pathlib import Path

import matplotlib
import numpy as np
import pytest

from dimrig import interfaces
from dimrig.viz import diagrams

matplotlib.use("Agg")
BOOK = Path(__file__).resolve().parents[1] / "book"


def drawn(chapter):
    figure = diagrams.CHAPTERS[chapter]()
    matplotlib.pyplot.close(figure)
    return figure.axes[0]


@pytest.mark.parametrize("chapter", sorted(diagrams.CHAPTERS))
def test_each_chapter_draws_its_picture_before_its_first_exercise(chapter):
    (path,) = BOOK.glob(f"{chapter:02d}-*.ipynb")
    cells = ["".join(c["source"]) for c in json.loads(path.read_text())["cells"]]
    call = f"diagrams.{diagrams.CHAPTERS[chapter].__name__}()"
    drawing = [i for i, text in enumerate(cells) if call in text]
    exercises = [i for i, text in enumerate(cells) if text.startswith("## Exercises")]
    assert drawing and drawing[0] < exercises[0], path.name
    assert drawn(chapter).get_title() or drawn(chapter).figure.texts  # a titled picture


def test_rigidity_follows_the_rope_not_the_air():
    w = drawn(1).rigidity
    assert w[0] == 1 and np.all(np.diff(w) < 0)  # falls all the way along the U
    assert w[-1] < 1e-3  # the far tip, 0.13 m from the gripper through the air


def test_the_turn_column_uses_the_grasped_point_s_lever():
    columns = drawn(2).columns
    r = np.array([0.05, 0.03, 0.0])  # the grasped point, from the gripper at the origin
    w = columns["translation"][0]
    assert 0 < w < 1 and np.allclose(columns["translation"], [w, 0, 0])
    assert np.allclose(columns["rotation"], w * np.cross([0, 0, 1.0], r))


def test_algorithm_1_pulls_the_stretched_end_back_and_moves_nothing_on_the_whole():
    correction = drawn(3).correction
    assert np.allclose(correction.sum(axis=0), 0)  # each pair's two halves cancel
    assert correction[3, 0] < 0 and correction[3, 1] < 0  # the pulled end comes back


def test_eq_13_keeps_the_task_far_away_and_pushes_away_near_the_wall():
    far, middle, near = drawn(4).commands
    assert np.allclose(far[:2], [0.012, -0.02], atol=5e-4)  # gamma ~ 0: the task's own
    assert 0 <= middle[1] < 0.3 * np.linalg.norm(middle)  # at d*: no longer approaching
    assert near[1] > 0.9 * np.linalg.norm(near)  # near contact: away from the wall


def test_the_clamp_shortens_the_long_command_only():
    figure = diagrams.the_loop(alpha=1.0)
    long, short = figure.axes[1].clamped
    assert np.isclose(np.linalg.norm(long), 1.0) and np.allclose(long[:2] / long[0], [1, 0.9 / 1.7])
    assert np.allclose(short[:2], [-0.4, 0.5])


def test_the_winding_picture_s_rho_is_the_task_s():
    assert 0 < drawn(6).rho < 10


def test_a_one_node_grasp_cannot_turn_the_cloth_and_a_patch_can():
    one_node, patch = drawn(7).turns
    assert one_node == 0 and patch > 0.01


def test_the_targets_are_the_user_s_side_mirrored():
    axes = drawn(8)
    user = axes.lines[1].get_xydata()  # the user's side, as drawn
    assert np.allclose(axes.mirrored[:, 0], -user[:, 0]) and np.allclose(
        axes.mirrored[:, 1], user[:, 1]
    )


def test_the_task_asks_the_robot_out_and_algorithm_1_asks_it_in():
    parts = drawn(9).parts
    assert parts["task"] < 0 < parts["correction"]


def test_the_bandit_plays_the_highest_index():
    axes = drawn(10)
    chosen = next(t for t in axes.texts if t.get_text() == "played next")
    assert chosen.xy[0] == int(np.argmax(axes.index))


def test_the_central_difference_is_nearer_the_tangent():
    slopes = drawn(11).slopes
    assert abs(slopes["central"] - slopes["tangent"]) < abs(slopes["forward"] - slopes["tangent"])


def test_broyden_s_update_explains_the_move_and_changes_nothing_across_it():
    before, after = drawn(13).jacobians
    dq = np.array([0.01, 0.004])
    across = np.array([-0.004, 0.01])
    assert np.allclose(after @ dq, [0.004, 0.006])
    assert np.allclose(after @ across, before @ across)


def test_the_interface_picture_and_chapter_14_count_the_world_s_members():
    methods = drawn(14).methods
    assert "move_grippers" in methods and "sense_points" in methods
    attributes = list(interfaces.World.__annotations__)
    words = {4: "four", 5: "five", 6: "six", 7: "seven", 8: "eight", 9: "nine", 10: "ten"}
    (path,) = BOOK.glob("14-*.ipynb")
    cells = json.loads(path.read_text())["cells"]
    text = " ".join("".join(c["source"]) for c in cells if c["cell_type"] == "markdown")
    stated = re.search(r"(\w+) attributes and\s+(\w+) methods", text)
    assert stated, "chapter 14 no longer counts the interface's attributes and methods"
    assert list(stated.groups()) == [words[len(attributes)], words[len(methods)]]

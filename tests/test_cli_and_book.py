import json
import subprocess
import sys
from pathlib import Path

import numpy as np

from dimrig import notebook
from dimrig.figures import FIGURES, main

ROOT = Path(__file__).resolve().parents[1]


def test_figures_says_what_it_made_and_what_is_missing(tmp_path, capsys):
    assert main(["--out", str(tmp_path), "--only", "fig3,fig7"]) == 0
    index = (tmp_path / "README.md").read_text()
    for figure in FIGURES:
        assert f"| {figure.name} |" in index
    out = capsys.readouterr().out
    assert "fig3" in out and "fig7" in out and "fig1:" not in out


def test_a_bad_figure_name_is_one_line_of_error_and_a_nonzero_exit(tmp_path):
    result = subprocess.run(
        [sys.executable, "-m", "dimrig", "figures", "--only", "fig9", "--out", str(tmp_path)],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    assert result.returncode == 2
    assert "unknown figure fig9" in result.stderr and "Traceback" not in result.stderr


def test_the_tests_run_the_book_in_test_mode():
    assert notebook.test_mode()
    assert notebook.choose(500, 20) == 20


def test_committed_notebooks_hold_no_outputs():
    for path in sorted((ROOT / "book").glob("**/*.ipynb")):
        cells = json.loads(path.read_text())["cells"]
        for cell in cells:
            if cell["cell_type"] == "code":
                assert not cell.get("outputs") and not cell.get("execution_count"), (
                    f"{path.name} holds outputs: clear them before committing"
                )


def test_fig1_is_made_from_the_planar_rope(tmp_path):
    assert main(["--out", str(tmp_path), "--only", "fig1", "--quick"]) == 0
    assert (tmp_path / "fig1-diminishing-rigidity.png").stat().st_size > 10_000
    data = np.loadtxt(tmp_path / "fig1-diminishing-rigidity.csv", delimiter=",", skiprows=1)
    distance, sideways, towed = data.T
    assert np.all(np.diff(distance) > 0)
    assert sideways[0] == 1.0 and sideways[-1] < 0.5  # diminishing when dragged sideways
    assert np.all(towed > 0.9)  # towed lengthwise, the rope moves as one piece
    assert "fig1-diminishing-rigidity.png" in (tmp_path / "README.md").read_text()


def test_a_partial_run_keeps_the_other_rows_of_the_index(tmp_path):
    assert main(["--out", str(tmp_path), "--only", "fig1", "--quick"]) == 0
    assert main(["--out", str(tmp_path), "--only", "fig5"]) == 0
    index = (tmp_path / "README.md").read_text()
    assert "fig1-diminishing-rigidity.png" in index  # kept from the first run
    assert (
        "| fig5 | Snapshots of the cloth spreading across a table | not made yet | needs" in index
    )

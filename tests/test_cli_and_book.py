import json
from pathlib import Path

import numpy as np

from dimrig.figures import FIGURES, main
from dimrig.infra import notebook

ROOT = Path(__file__).resolve().parents[1]


def _quick(tmp_path, only):
    return ["--quick", "--only", only, "--out", str(tmp_path), "--cache", str(tmp_path / "c")]


def test_figures_says_what_it_made(tmp_path, capsys):
    assert main(_quick(tmp_path, "fig3,fig4")) == 0
    index = (tmp_path / "README.md").read_text()
    for figure in FIGURES:
        assert f"| {figure.name} |" in index
    out = capsys.readouterr().out
    assert "fig3: wrote" in out and "fig4: wrote" in out and "fig1:" not in out
    data = np.load(tmp_path / "fig3-rope-winding-k.npz")
    assert data["errors"].shape[:2] == (3, 2)  # three values of k, two seeds each
    assert "Where ours differ from the paper's" in index


def test_the_tests_run_the_book_in_test_mode():
    assert notebook.test_mode()
    assert notebook.full_or_short(500, 20) == 20


def test_committed_notebooks_hold_no_outputs():
    for path in sorted((ROOT / "book").glob("**/*.ipynb")):
        cells = json.loads(path.read_text())["cells"]
        for cell in cells:
            if cell["cell_type"] == "code":
                assert not cell.get("outputs") and not cell.get("execution_count"), (
                    f"{path.name} holds outputs: clear them before committing"
                )


def test_fig1_is_made_from_the_planar_rope(tmp_path):
    assert main(_quick(tmp_path, "fig1")) == 0
    assert (tmp_path / "fig1-diminishing-rigidity.png").stat().st_size > 10_000
    data = np.loadtxt(tmp_path / "fig1-diminishing-rigidity.csv", delimiter=",", skiprows=1)
    distance, sideways, towed = data.T
    assert np.all(np.diff(distance) > 0)
    assert sideways[0] == 1.0 and sideways[-1] < 0.5  # diminishing when dragged sideways
    assert np.all(towed > 0.9)  # towed lengthwise, the rope moves as one piece
    assert "fig1-diminishing-rigidity.png" in (tmp_path / "README.md").read_text()


def test_a_partial_run_keeps_the_other_rows_of_the_index(tmp_path):
    assert main(_quick(tmp_path, "fig1")) == 0
    assert main(_quick(tmp_path, "fig4")) == 0
    index = (tmp_path / "README.md").read_text()
    assert "fig1-diminishing-rigidity.png" in index  # kept from the first run
    assert "fig4-rope-winding-noise.png" in index
    assert "| fig5 | Snapshots of the cloth spreading across a table | not made yet |" in index
    assert index.count("## Where ours differ") == 1
    # each made figure's comparison with the paper, computed from its runs, is kept too
    assert index.count("- **fig1**: ") == 1 and index.count("- **fig4**: ") == 1
    assert "- **fig5**" not in index


def test_a_figure_of_any_name_keeps_its_row(monkeypatch):
    """The index keeps an earlier row by the figure's registered name, whatever it is (a
    new figure need not be called fig... or ext...)."""
    from dimrig.figures import Figure, cli

    extra = Figure("rope-curve", "a new figure", "a test", lambda quick: [], None)
    monkeypatch.setattr(cli, "FIGURES", [*cli.FIGURES, extra])
    made = {"rope-curve": (["rope-curve.png"], "it shows this", "and differs", "numpy 2")}
    first = cli._index(made, True)
    assert "| rope-curve | a new figure | `rope-curve.png` | it shows this | numpy 2 |" in first
    again = cli._index({}, True, previous=first)
    assert "`rope-curve.png` | it shows this" in again and "- **rope-curve**: and differs" in again


def test_paper_scale_figures_are_made_only_when_asked():
    from dimrig.figures.cli import _parse

    scaled = [
        "fig5-paper-scale",
        "fig7-paper-scale",
        "fig5-clamp-paper-scale",
        "fig5-lambda-paper-scale",
    ]
    assert _parse(["--paper-scale"])[1].only == scaled
    assert not set(scaled) & set(_parse([])[1].only)
    assert _parse(["--paper-scale", "--only", "fig7"])[1].only == ["fig7-paper-scale"]


def test_paper_scale_runs_are_the_paper_s_cloth_and_share_fig5_with_fig7():
    from dimrig.experiments.cloth import PAPER_SCALE
    from dimrig.figures.cloth import fig5_paper_runs, fig7_paper_runs

    runs = list(fig7_paper_runs(False).values())
    assert len(runs) == 10  # two noise levels, five seeds
    assert all(run.kwargs["n"] == 45 and run.kwargs["covered"] == 0.01 for run in runs)
    # on until converged, up to 2000 iterations
    assert all(run.kwargs["converge"] and run.kwargs["iterations"] == 2000 for run in runs)
    assert all(run.kwargs[key] == value for run in runs for key, value in PAPER_SCALE.items())
    noise_free = {run.key() for run in runs if run.kwargs["noise"] == 0.0}
    assert {run.key() for run in fig5_paper_runs(False).values()} == noise_free  # computed once


def test_paper_scale_figures_go_to_their_own_files_and_say_their_scale(tmp_path):
    """Drawn from two short runs of a 5 x 5 cloth: the drawing reads the scale and the
    coverage radius from the runs and its options, not from the 15 x 15 defaults."""
    from dimrig.experiments import cloth_spreading
    from dimrig.figures.cloth import draw_fig5_paper, draw_fig7_paper

    results = {
        (noise, 0): cloth_spreading(n=5, iterations=4, noise=noise, covered=0.01, seed=0)
        for noise in (0.0, 0.02)
    }  # named as fig7_paper_runs(quick=True) names its runs; Fig. 5's by seed alone
    paths, shows, differs = draw_fig5_paper(tmp_path, True, {0: results[0.0, 0]})
    assert [p.name for p in paths] == [
        "fig5-cloth-spreading-paper-scale.png",
        "fig5-cloth-spreading-paper-scale.npz",
        "fig5-cloth-spreading-paper-scale-replay.html",
    ]
    assert "5 x 5 nodes" in shows and "within 1 cm" in shows and "within 1 cm" in differs
    paths, shows, differs = draw_fig7_paper(tmp_path, True, results)
    assert [p.name for p in paths] == [
        "fig7-cloth-spreading-noise-paper-scale.png",
        "fig7-cloth-spreading-noise-paper-scale.npz",
    ]
    assert "20 mm" in shows and "5 x 5 nodes" in differs

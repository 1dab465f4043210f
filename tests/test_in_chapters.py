"""A chapter's figure: the committed one on a fresh clone (said so), drawn anew from the run
cache once its runs are there, and always the committed one in the tests."""

import shutil
from pathlib import Path

import pytest

from dimrig.figures import in_chapters
from dimrig.infra import runs

ROOT = Path(__file__).resolve().parents[1]
STEM = "fig1-diminishing-rigidity"  # Fig. 1: two short runs of the planar rope


@pytest.fixture
def clone(tmp_path, monkeypatch):
    """A project folder holding only Fig. 1's committed files, and an empty run cache."""
    (tmp_path / "figures").mkdir()
    for suffix in (".png", ".csv"):
        shutil.copy(ROOT / "figures" / f"{STEM}{suffix}", tmp_path / "figures")
    monkeypatch.setattr(in_chapters, "PROJECT", tmp_path)
    monkeypatch.setattr(runs, "PROJECT_CACHE", tmp_path / ".cache" / "runs")
    return tmp_path


def test_the_tests_read_the_committed_figure_and_say_nothing(clone, monkeypatch, capsys):
    monkeypatch.setenv("DIMRIG_TEST", "1")
    files = in_chapters.figure_for_chapter("fig1", STEM, recompute=True)  # tests never compute
    assert files.picture == clone / "figures" / f"{STEM}.png"
    assert files.table == clone / "figures" / f"{STEM}.csv" and files.data is None
    assert files.shows is None and capsys.readouterr().out == ""
    assert not (clone / ".cache").exists()


def test_a_fresh_clone_shows_the_committed_figure_then_the_cache_draws_it_anew(
    clone, monkeypatch, capsys
):
    monkeypatch.delenv("DIMRIG_TEST", raising=False)
    committed = in_chapters.figure_for_chapter("fig1", STEM)
    told = capsys.readouterr().out
    assert committed.picture.parent == clone / "figures" and committed.shows is None
    assert "not all in this machine's cache" in told and "recompute = True" in told

    computed = in_chapters.figure_for_chapter("fig1", STEM, recompute=True)
    drawn = clone / ".cache" / "chapter-figures" / "fig1"
    assert computed.picture == drawn / f"{STEM}.png" and computed.picture.exists()
    assert computed.shows and computed.shows in capsys.readouterr().out
    # the committed files are left as they were; the runs are now cached, so that the next
    # reading draws anew without being asked to
    assert sorted(p.name for p in (clone / "figures").iterdir()) == [f"{STEM}.csv", f"{STEM}.png"]
    again = in_chapters.figure_for_chapter("fig1", STEM)
    assert again.picture == computed.picture and again.shows == computed.shows


def test_a_figure_without_its_files_or_its_name_is_refused(clone, monkeypatch):
    monkeypatch.setenv("DIMRIG_TEST", "1")
    with pytest.raises(FileNotFoundError, match="python -m dimrig figures --only fig3"):
        in_chapters.figure_for_chapter("fig3", "fig3-rope-winding-k")
    with pytest.raises(ValueError, match="name must be one of"):
        in_chapters.figure_for_chapter("Fig. 3", "fig3-rope-winding-k")

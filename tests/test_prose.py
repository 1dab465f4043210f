"""The chapters' prose speaks to a student: what running the book takes (the engine, reading
mode, the run cache) is said once, on book/how-to-run.md, and in code comments where a cell
needs it; no chapter's markdown speaks of the project's machinery or history."""

import json
import re
from pathlib import Path

import pytest

BOOK = Path(__file__).resolve().parents[1] / "book"
CHAPTERS = sorted(BOOK.glob("[0-9][0-9]-*.ipynb"))

MACHINERY = re.compile(
    r"(?<!authors' )\btests?\b|\btested\b|\bcach(?:e|ed|es|ing)\b|\brecompute\w*|\bcommitted\b"
    r"|\bdefects?\b|\bbugs?\b|DIMRIG_\w+"
    r"|\bmake (?:figures|test|book|site|check|lint|bench|pybullet)"
    r"|\w+/\w+\.(?:py|md|npz)\b|\bfigures/|\bclone\b|\bnbmake\b|\bpytest\b|\bsession\b"
    r"|\bfigures' index\b",
    re.I,
)


def markdown_cells(chapter):
    cells = json.loads(chapter.read_text())["cells"]
    return ["".join(c["source"]) for c in cells if c["cell_type"] == "markdown"]


def test_no_chapter_speaks_of_tests_caches_or_the_project_s_files():
    found = [
        f"{chapter.name}, markdown cell {number}: {match.group(0)!r}"
        for chapter in CHAPTERS
        for number, text in enumerate(markdown_cells(chapter))
        for match in MACHINERY.finditer(text)
    ]
    assert not found, "say it on book/how-to-run.md (or in a code comment) instead:\n" + "\n".join(
        found
    )


def test_the_words_checked_for_are_found_where_they_are():
    for text in [
        "40 in the tests",
        "from the cache after `make figures`",
        "as `make figures` committed it",
        "One thing was a defect",
        "`tests/test_tuning.py` checks it",
        "DIMRIG_ENGINE=mujoco",
        "the figures in `figures/`",
    ]:
        assert MACHINERY.search(text), text
    for text in ["the authors' tests", "to make the cloth", "the index of the UCB1 bandit"]:
        assert not MACHINERY.search(text), text


def test_the_book_s_first_page_leads_to_the_students_teachers_and_running_pages():
    first = (BOOK / "README.md").read_text()
    for page in ("students.md", "teachers.md", "how-to-run.md"):
        assert f"]({page})" in first and (BOOK / page).exists(), page
    links = re.findall(
        r"\]\(([\w-]+\.md)(?:#[\w-]+)?\)",
        "".join(
            (BOOK / page).read_text() for page in ("students.md", "teachers.md", "how-to-run.md")
        ),
    )
    assert links and all((BOOK / link).exists() for link in links), links


def test_every_chapter_opens_with_its_goals_and_what_to_know_first():
    for chapter in CHAPTERS:
        first = markdown_cells(chapter)[0]
        assert first.startswith(f"# Chapter {int(chapter.name[:2])} · "), chapter.name
        assert "**Learning goals.**" in first and "**What to know first:**" in first, chapter.name


def test_a_stated_number_is_checked_in_reading_mode_only(monkeypatch):
    from dimrig.infra.notebook import as_stated

    monkeypatch.setenv("DIMRIG_TEST", "0")  # a reader's run
    with pytest.raises(AssertionError, match="says the best k is 10, and this run measured 8"):
        as_stated("the best k", 8.0, 10)
    assert as_stated("rho", 10.04, 10, within=0.05) == 10.04
    monkeypatch.setenv("DIMRIG_TEST", "1")  # the tests' short run: its numbers are its own
    assert as_stated("the best k", 8.0, 10) == 8.0


def test_every_chapter_states_its_measured_running_time():
    from dimrig.course import running_times

    record = running_times.recorded()
    for chapter in CHAPTERS:
        entry = record["chapters"].get(chapter.name)
        assert entry, f"{chapter.name} is not measured: benchmarks/chapter_times.py --write"
        said = running_times.sentence(entry, record["machine"], record["measured"])
        assert running_times.stated(chapter) == said, chapter.name
    cold = {
        (name, engine): times["cold"]
        for name, engines in record["chapters"].items()
        for engine, times in engines.items()
    }
    (name, engine), longest = max(cold.items(), key=lambda item: item[1])
    title = running_times.ENGINE_TITLES[engine]
    page = re.sub(r"\s+", " ", (BOOK / "how-to-run.md").read_text())
    assert f"the longest, chapter {int(name[:2])} on {title}, {longest:.0f} s" in page
    assert longest < 90 and "under a minute and a half" in page


def test_a_running_time_is_written_into_the_first_cell_and_replaced_there(tmp_path):
    from dimrig.course import running_times

    chapter = tmp_path / "00-a-chapter.ipynb"
    cells = [{"cell_type": "markdown", "id": "c0", "metadata": {}, "source": ["# Chapter 0"]}]
    chapter.write_text(json.dumps({"cells": cells, "metadata": {}, "nbformat": 4}))
    running_times.stamp(chapter, running_times.MARK + " 5 s.")
    running_times.stamp(chapter, running_times.MARK + " 6 s.")
    first = "".join(json.loads(chapter.read_text())["cells"][0]["source"])
    assert first == "# Chapter 0\n\n**Running time:** 6 s."
    assert running_times.stated(chapter) == "**Running time:** 6 s."

"""The chapters' prose speaks to a student: what running the book takes (the engine, reading
mode, the run cache) is said once, on book/how-to-run.md, and in code comments where a cell
needs it; no chapter's markdown speaks of the project's machinery or history."""

import json
import re
from pathlib import Path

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

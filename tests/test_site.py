"""`make site`'s smallest useful check: a one-chapter book built with the same configuration,
with no network, then read in headless Chromium: math typeset, a plot, an embedded replay."""

import json
import os
import re
import subprocess

import pytest
from helpers import CHROMIUM, needs_chromium

from dimrig.course import site

pytest.importorskip("jupyter_book")

CHAPTER = {
    "cells": [
        {
            "cell_type": "markdown",
            "metadata": {},
            "source": "# Chapter 0 · A test\n\n$$w = e^{-k d}$$",
        },
        {
            "cell_type": "code",
            "metadata": {},
            "execution_count": None,
            "outputs": [],
            "source": (
                "import matplotlib.pyplot as plt\n"
                "from dimrig.experiments import rope_winding\n"
                "from dimrig.infra.notebook import replay_path, test_mode\n"
                "from dimrig.scenes import CYLINDER\n"
                "from dimrig.viz.replay import show_replay\n"
                "print('reading mode' if not test_mode() else 'test mode')\n"
                "history = rope_winding(iterations=3)\n"
                "plt.plot(history.errors)\n"
                "plt.show()\n"
                "show_replay(replay_path('replay.html'), history, cylinders=[CYLINDER])"
            ),
        },
    ],
    "metadata": {
        "kernelspec": {"name": "python3", "display_name": "Python 3", "language": "python"}
    },
    "nbformat": 4,
    "nbformat_minor": 5,
}


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    root = tmp_path_factory.mktemp("site")
    chapter = root / "00-a-test.ipynb"
    chapter.write_text(json.dumps(CHAPTER))
    # no network while building: any fetch would fail through a dead proxy
    dead = "http://127.0.0.1:9"
    os.environ.update(http_proxy=dead, https_proxy=dead, HTTP_PROXY=dead, HTTPS_PROXY=dead)
    try:
        times = site.build(root / "site", work=root / "work", notebooks=[chapter], log=None)
        again = site.build(root / "site", work=root / "work", notebooks=[chapter], log=None)
        assert again == {}  # the second build executes nothing: its outputs come from the cache
    finally:
        for name in ("http_proxy", "https_proxy", "HTTP_PROXY", "HTTPS_PROXY"):
            os.environ.pop(name)
    return root / "site", times


def test_the_site_has_its_pages_and_loads_nothing_from_the_network(built):
    out, times = built
    pages = [f"{page}.html" for page in site.PAGES]
    for page in ("index.html", "00-a-test.html", "figures/index.html", *pages):
        assert (out / page).exists(), page
    first = (out / "intro.html").read_text()  # index.html sends the reader there
    assert all(f'href="{page}"' in first for page in ("students.html", "teachers.html")), first
    assert (out / "searchindex.js").exists() and (out / "_static/mathjax/tex-chtml.js").exists()
    assert set(times) == {"00-a-test.ipynb"} and times["00-a-test.ipynb"] > 0
    assert site.external_loads(out) == []
    (out / "bad.html").write_text('<script src="https://cdn.example/x.js"></script>')
    assert site.external_loads(out) == [("bad.html", "https://cdn.example/x.js")]
    (out / "bad.html").unlink()
    chapter = (out / "00-a-test.html").read_text()
    assert "reading mode" in chapter  # executed as a reader runs it, not short
    assert "make book" in chapter and "You can open the visualizer" not in chapter


@needs_chromium
def test_a_browser_offline_finds_math_a_plot_and_a_replay(built, tmp_path):
    out, _ = built
    dom = subprocess.run(
        [
            CHROMIUM or "chromium",
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--host-resolver-rules=MAP * ~NOTFOUND",
            f"--user-data-dir={tmp_path / 'profile'}",
            "--virtual-time-budget=10000",
            "--dump-dom",
            f"file://{out / '00-a-test.html'}",
        ],
        capture_output=True,
        text=True,
        check=True,
        timeout=90,
    ).stdout
    assert "<mjx-container" in dom  # MathJax ran, from the bundled copy
    assert re.search(r'<img[^>]+src="_images/[^"]+\.png"', dom)  # the plot
    assert re.search(r"<iframe[^>]+srcdoc=\"[^\"]*meshcat", dom, re.S)  # the replay, inline


def test_the_sources_are_the_chapters_as_they_are_and_the_book_s_pages(tmp_path):
    book = tmp_path / "book"
    book.mkdir()
    chapter = book / "00-a-test.ipynb"
    chapter.write_text(json.dumps(CHAPTER))
    for page in site.PAGES:
        (book / f"{page}.md").write_text(f"# {page}")
    (book / "README.md").write_text("# The book")
    src = site.stage(tmp_path / "src", [chapter], book=book)
    assert (src / chapter.name).read_bytes() == chapter.read_bytes()
    assert all((src / f"{page}.md").read_text() == f"# {page}" for page in site.PAGES)
    toc = (src / "_toc.yml").read_text()
    assert [line.split()[-1] for line in toc.splitlines() if "file:" in line] == [
        "00-a-test",
        "figures/index",
        *site.PAGES,
    ]
    assert (src / "intro.md").read_text().startswith("# dimrig, the book")

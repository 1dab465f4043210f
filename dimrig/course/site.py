"""`python -m dimrig site [OUT]` (`make site`): the book rendered to HTML, to read offline.

The chapters are copied, with the book's pages (`PAGES`: the students', the teachers', how to
run it, the notes, the bibliography) and the figures page, into a
source folder under `.cache/site/` with a table of contents and a configuration, and built
there with Jupyter Book 1 (Sphinx and MyST-NB). Every chapter is executed in reading mode;
MyST-NB's cache (`.cache/site/jupyter_cache`) keeps each chapter's outputs until its code
changes, so a second build only renders; building the site leaves `book/` as it was. Each
chapter states its own running time, as measured (`dimrig.course.running_times`). The page
loads nothing from the network: MathJax comes from `sphinx-mathjax-offline`, the theme's fonts
and scripts from the theme itself.
"""

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
BOOK = ROOT / "book"
FIGURES = ROOT / "figures"
# the book's pages beside the chapters, in the order of the site's table of contents
PAGES = ("students", "teachers", "how-to-run", "notes", "bibliography")
HOW_TO_RUN = (
    "Every page here was executed in reading mode when the site was built. To run a chapter "
    "yourself: <code>make book</code> in a clone of dimrig opens the chapters in JupyterLab."
)
CONFIG = """\
title: "dimrig: manipulating rope and cloth without a model"
author: the dimrig authors
copyright: "2026"
only_build_toc_files: true
execute:
  execute_notebooks: cache
  cache: {cache}
  timeout: 3600
  allow_errors: false
  run_in_temp: false
  stderr_output: remove-warn
html:
  use_repository_button: false
  use_issues_button: false
  use_edit_page_button: false
  announcement: "{how_to_run}"
  home_page_in_navbar: true
sphinx:
  extra_extensions:
    - sphinx-mathjax-offline
  config:
    nb_execution_raise_on_error: true
    nb_merge_streams: true
    nb_ipywidgets_js: {{}}
    html_show_sourcelink: false
    html_last_updated_fmt: ""
    suppress_warnings:
      - mystnb.unknown_mime_type
      - misc.highlighting_failure
"""


def chapters(book=BOOK):
    return sorted(Path(book).glob("[0-9][0-9]-*.ipynb"))


def _copy_if_changed(path, target):
    if not target.exists() or target.read_bytes() != Path(path).read_bytes():
        shutil.copy2(path, target)


def _title(path):
    first = json.loads(Path(path).read_text())["cells"][0]
    return "".join(first["source"]).split("\n")[0].lstrip("# ").strip()


def _figures_page(into):
    """The figures' index (`figures/README.md`) with each figure's image below it."""
    folder = into / "figures"
    folder.mkdir(exist_ok=True)
    images = sorted(FIGURES.glob("*.png"))
    for image in images:
        _copy_if_changed(image, folder / image.name)
    gallery = ["", "## The figures", ""]
    for image in images:
        gallery += [f"### {image.stem}", "", f"![{image.stem}]({image.name})", ""]
    text = (FIGURES / "README.md").read_text().rstrip("\n")
    (folder / "index.md").write_text(text + "\n" + "\n".join(gallery))


def stage(src, notebooks=None, book=BOOK, cache=None):
    """Fill the folder `src` with the sources: the `notebooks` (the chapters by default), the
    book's introduction and pages, the figures page, a table of contents and the
    configuration. Files are copied only when they changed, so the cache stays warm."""
    src = Path(src)
    src.mkdir(parents=True, exist_ok=True)
    notebooks = chapters(book) if notebooks is None else [Path(p) for p in notebooks]
    for path in notebooks:
        _copy_if_changed(path, src / path.name)
    for path in [book / f"{page}.md" for page in PAGES]:
        _copy_if_changed(path, src / path.name)
    intro = (book / "README.md").read_text().replace("# The book", "# dimrig, the book", 1)
    listing = "\n".join(f"- [{_title(path)}]({path.name})" for path in notebooks)
    (src / "intro.md").write_text(intro + "\n## Chapters\n\n" + listing + "\n")
    _figures_page(src)
    toc = ["format: jb-book", "root: intro", "parts:", "  - caption: Chapters", "    chapters:"]
    toc += [f"      - file: {path.stem}" for path in notebooks]
    toc += ["  - caption: Beside the chapters", "    chapters:"]
    toc += ["      - file: figures/index", *(f"      - file: {page}" for page in PAGES)]
    (src / "_toc.yml").write_text("\n".join(toc) + "\n")
    cache = Path(cache or src.parent / "jupyter_cache").resolve()
    (src / "_config.yml").write_text(CONFIG.format(cache=cache, how_to_run=HOW_TO_RUN))
    return src


def build(out="site", work=ROOT / ".cache" / "site", notebooks=None, log=print):
    """Stage the sources in `work`/src, build them with Jupyter Book, copy the HTML to `out`.
    Returns {notebook name: seconds its execution took} for the notebooks this build executed
    (the others came from MyST-NB's cache)."""
    work = Path(work)
    src = stage(work / "src", notebooks)
    before = execution_times(work / "jupyter_cache")
    start = time.perf_counter()
    env = {**os.environ, "MPLBACKEND": "module://matplotlib_inline.backend_inline"}
    env.pop("DIMRIG_TEST", None)  # the site shows the reading mode, with nobody at the keys
    env["DIMRIG_UNATTENDED"] = "1"
    command = [
        str(Path(sys.executable).parent / "jupyter-book"),
        "build",
        str(src),
        "--builder",
        "html",
    ]
    result = subprocess.run(command, env=env, capture_output=True, text=True)
    if result.returncode != 0:
        tail = "\n".join((result.stdout + result.stderr).splitlines()[-30:])
        raise RuntimeError(f"jupyter-book build failed:\n{tail}")
    out = Path(out)
    if out.exists():
        shutil.rmtree(out)
    shutil.copytree(src / "_build" / "html", out)
    loads = external_loads(out)
    if loads:
        raise RuntimeError(f"pages load from the network: {loads[:5]}")
    if log:
        log(f"built {out / 'index.html'} in {time.perf_counter() - start:.0f} s")
    after = execution_times(work / "jupyter_cache")
    executed = {
        name: seconds for name, (pk, seconds) in after.items() if before.get(name) != (pk, seconds)
    }
    return executed


EXTERNAL = re.compile(r'<(?:script|link|img|iframe)\b[^>]*(?:src|href)="(https?:[^"]*)"')


def external_loads(site):
    """[(page, URL)] of what the pages in `site` would load from the network (nothing, we
    check: a link the reader follows is fine, a script, style, image or frame is not)."""
    return [
        (str(page.relative_to(site)), url)
        for page in sorted(Path(site).rglob("*.html"))
        for url in EXTERNAL.findall(page.read_text(errors="replace"))
    ]


def execution_times(cache):
    """{notebook name: (record id, seconds)} of each notebook's last execution in the MyST-NB
    cache (empty when there is no cache yet)."""
    if not Path(cache).exists():
        return {}
    from jupyter_cache import get_cache

    records = sorted(get_cache(str(cache)).list_cache_records(), key=lambda r: r.created)
    return {Path(r.uri).name: (r.pk, r.data.get("execution_seconds")) for r in records}


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m dimrig site", description=__doc__)
    parser.add_argument("out", nargs="?", default="site", help="where the HTML goes (site)")
    args = parser.parse_args(argv)
    for name, seconds in build(args.out, ROOT / ".cache" / "site").items():
        print(f"{name}: executed in {seconds:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""A figure of `make figures` as a chapter shows it: drawn anew from this machine's run cache,
or, on a fresh clone, the files that `make figures` committed in figures/, so that a chapter
never spends minutes on a sweep that its reader did not ask for."""

from dataclasses import dataclass
from pathlib import Path

from ..notebook import PROJECT, test_mode
from ..runs import cached, for_chapter


@dataclass(frozen=True)
class FigureFiles:
    """Where a chapter finds a figure's picture, data (npz) and table (csv; None for a
    figure without one), and the index's sentence on what it shows (None when read from
    figures/, whose index already says it)."""

    picture: Path
    data: Path | None
    table: Path | None
    shows: str | None


def figure_for_chapter(name, stem, recompute=False):
    """Figure `name` of `dimrig.figures.FIGURES` (its files named `stem`.png, .npz, .csv).

    When every one of its runs is in this machine's cache (`make figures` fills it), or
    `recompute` is True, the figure is drawn anew from them into .cache/chapter-figures/,
    the missing runs computed on every core. Otherwise, and always in the tests, it is the
    committed figure in figures/, and the chapter says so: a reader's first run takes seconds.

    >>> figure_for_chapter("fig99", "fig99-nothing")
    Traceback (most recent call last):
    ...
    ValueError: name must be one of the figures' names (fig1, ...), not 'fig99'
    """
    from . import FIGURES

    figure = next((figure for figure in FIGURES if figure.name == name), None)
    if figure is None:
        names = ", ".join(figure.name for figure in FIGURES)
        raise ValueError(f"name must be one of the figures' names ({names}), not {name!r}")
    named = figure.runs(False)
    runs = list(named.values())
    shows = None
    if test_mode() or not (recompute or cached(runs)):
        folder = PROJECT / "figures"
        if not test_mode():
            print(
                f"{name} as `make figures` committed it ({folder.name}/{stem}.*): its "
                f"{len(runs)} runs are not all in this machine's cache. Set recompute = True to "
                "compute them here (minutes, on every core), or run `make figures`."
            )
    else:
        folder = PROJECT / ".cache" / "chapter-figures" / name
        folder.mkdir(parents=True, exist_ok=True)
        results = dict(zip(named, for_chapter(runs, name, None), strict=True))
        _, shows, _ = figure.draw(folder, False, results)
        print(f"{name}, drawn anew from its {len(runs)} runs: {shows}")
    files = {suffix: folder / f"{stem}{suffix}" for suffix in (".png", ".npz", ".csv")}
    if not files[".png"].exists():
        raise FileNotFoundError(
            f"{files['.png']} is missing: run `python -m dimrig figures --only {name}`"
        )
    return FigureFiles(
        files[".png"],
        files[".npz"] if files[".npz"].exists() else None,
        files[".csv"] if files[".csv"].exists() else None,
        shows,
    )

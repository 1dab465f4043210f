"""A figure of `make figures` as a chapter shows it: drawn anew from this machine's run cache,
or, on a fresh clone, the files that `make figures` committed in figures/, so that a chapter
never spends minutes on a sweep that its reader did not ask for."""

from dataclasses import dataclass
from pathlib import Path

from ..infra.notebook import PROJECT, test_mode
from ..infra.runs import cached, for_chapter
from ..worlds import ENGINES, book_engine


@dataclass(frozen=True)
class FigureFiles:
    """Where a chapter finds a figure's picture, data (npz) and table (csv; None for a
    figure without one), the index's sentence on what it shows (None when read from
    figures/, whose index already says it), and the engine whose runs made it."""

    picture: Path
    data: Path | None
    table: Path | None
    shows: str | None
    engine: str = "bullet"


def figure_for_chapter(name, stem, recompute=False):
    """Figure `name` of `dimrig.figures.FIGURES` (its files named `stem`.png, .npz, .csv).

    When every one of its runs is in this machine's cache (`make figures` fills it), or
    `recompute` is True, the figure is drawn anew from them into .cache/chapter-figures/,
    the missing runs computed on every core. Otherwise, and always in the tests, it is the
    committed figure in figures/, and the chapter says so: a reader's first run takes seconds.
    The committed figures are pybullet's; for a chapter on another engine, the figure that
    `make figures` wrote for that engine (figures/<engine>/) when there is one, and otherwise
    pybullet's, saying so.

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
    engine = book_engine() if figure.engines is None else "bullet"
    if test_mode() or not (recompute or cached(runs)):
        own = PROJECT / "figures" / engine
        made_on = engine if (own / f"{stem}.png").exists() else "bullet"
        folder = PROJECT / "figures" / ("" if made_on == "bullet" else engine)
        title = ENGINES[made_on].title
        if not test_mode():
            print(
                f"{name} as `make figures` made it on {title} "
                f"({folder.relative_to(PROJECT)}/{stem}.*): its {len(runs)} runs are not all "
                f"in this machine's cache. Set recompute = True to compute them here (minutes, "
                "on every core), or run `make figures`."
            )
        if made_on != engine:
            print(
                f"This figure was made on {title}, not on {ENGINES[engine].title}, this "
                f"chapter's engine: its numbers are {title}'s."
            )
        engine = made_on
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
        engine,
    )

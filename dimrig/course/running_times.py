"""How long each chapter takes to run in reading mode, as its first cell states it.

`benchmarks/chapter_times.py --write` measures the chapters (every cell, full length, nobody
at the keys) on each engine, from a fresh copy (`--cold`: nothing in the run cache) and once
the book's figures have filled it, and keeps the seconds in `book/running-times.json`:

    {"machine": "...", "measured": "2026-12-25",
     "chapters": {"01-diminishing-rigidity.ipynb": {"bullet": {"cold": 4.1, "warm": 3.9}, ...}}}

It then writes `sentence(...)` into each chapter's first cell (`stamp`), so that the time a
chapter states is the time measured; a test holds every chapter to the file.
"""

import json
import math
from pathlib import Path

BOOK = Path(__file__).resolve().parents[2] / "book"
TIMES = BOOK / "running-times.json"
MARK = "**Running time:**"
HELPED = 0.8  # a chapter is said to run faster once the figures are made below this share
ENGINE_TITLES = {"bullet": "pybullet", "mujoco": "MuJoCo"}


def duration(seconds):
    """A reader's rounding of `seconds`: "under 10 s", "35 s", "2.5 min".

    >>> duration(4.2), duration(33.0), duration(151.0)
    ('under 10 s', '35 s', '2.5 min')
    """
    if seconds < 10:
        return "under 10 s"
    if seconds < 90:
        return f"{5 * round(seconds / 5):.0f} s"
    return f"{seconds / 60:.1f} min"


def sentence(entry, machine, measured):
    """The running-time sentence of a chapter whose measurements are `entry` ({engine:
    {"cold": seconds, "warm": seconds}}), measured on `machine` on the date `measured`.

    >>> print(sentence({"bullet": {"cold": 31, "warm": 12}, "mujoco": {"cold": 66, "warm": 20}},
    ...                "a 2-core machine", "2026-12-25"))  # doctest: +NORMALIZE_WHITESPACE
    **Running time:** from a fresh copy of the book, 30 s on pybullet and 65 s on MuJoCo;
    once the book's figures have been made on this machine, 10 s and 20 s (measured on a
    2-core machine, 2026-12-25).
    >>> print(sentence({"bullet": {"cold": 11, "warm": 15}}, "a 2-core machine", "2026-12-25"))
    **Running time:** 10 s from a fresh copy of the book (measured on a 2-core machine, 2026-12-25).
    """
    engines = [e for e in ENGINE_TITLES if e in entry]
    if not engines:
        raise ValueError(f"entry must hold an engine's times ({', '.join(ENGINE_TITLES)})")
    cold = [duration(entry[e]["cold"]) for e in engines]
    warm = [duration(entry[e]["warm"]) for e in engines if "warm" in entry[e]]
    if not all(entry[e].get("warm", math.inf) < HELPED * entry[e]["cold"] for e in engines):
        warm = []  # a chapter that reads no runs: the figures make no difference to it
    if len(set(cold)) == 1 and len(set(warm)) <= 1:  # the engine makes no difference
        text = f"{MARK} {cold[0]} from a fresh copy of the book"
        text += (
            f", {warm[0]} once the book's figures have been made on this machine" if warm else ""
        )
    else:
        on = " and ".join(f"{c} on {ENGINE_TITLES[e]}" for c, e in zip(cold, engines, strict=True))
        text = f"{MARK} from a fresh copy of the book, {on}"
        if len(warm) == len(engines):
            both = f"{warm[0]} on both" if len(set(warm)) == 1 else " and ".join(warm)
            text += f"; once the book's figures have been made on this machine, {both}"
    return f"{text} (measured on {machine}, {measured})."


def recorded(path=TIMES):
    """The measurements kept in `path` (book/running-times.json), or an empty record."""
    path = Path(path)
    if not path.exists():
        return {"machine": None, "measured": None, "chapters": {}}
    return json.loads(path.read_text())


def stated(chapter):
    """The running-time sentence the chapter notebook at `chapter` states, or None."""
    first = "".join(json.loads(Path(chapter).read_text())["cells"][0]["source"])
    lines = [line for line in first.split("\n") if line.startswith(MARK)]
    return lines[0] if lines else None


def stamp(chapter, line):
    """Write `line` at the end of the first cell of the chapter notebook at `chapter`,
    replacing the running-time sentence there; the rest of the notebook is left as it was."""
    chapter = Path(chapter)
    notebook = json.loads(chapter.read_text())
    cell = notebook["cells"][0]
    lines = [x for x in "".join(cell["source"]).split("\n") if not x.startswith(MARK)]
    while lines and not lines[-1].strip():
        lines.pop()
    lines += ["", line]
    cell["source"] = [x + "\n" for x in lines[:-1]] + lines[-1:]
    chapter.write_text(json.dumps(notebook, indent=1, ensure_ascii=False) + "\n")

"""Whether two runs of `python -m dimrig figures` computed the same: every array of every npz
in folder BEFORE against the one of the same name and key in AFTER (NaN equal to NaN), and the
csv files byte for byte. Arrays and files only AFTER has are listed, not counted as different.

    .venv/bin/python benchmarks/compare_figures.py BEFORE AFTER

Used for "behaviour unchanged" across a refactor: `python -m dimrig figures --quick --out
BEFORE` in a worktree of the old commit, the same at the new one (each with an empty
`--cache`), then this. Exits 1 when anything differs.
"""

import sys
from pathlib import Path

import numpy as np


def compare(before, after):
    """(identical arrays, lines saying what differs or is new)."""
    same, said = 0, []
    for path in sorted(before.glob("*.npz")):
        other = after / path.name
        if not other.exists():
            said.append(f"missing after: {path.name}")
            continue
        with np.load(path) as a, np.load(other) as b:
            for key in a.files:
                if key not in b.files:
                    said.append(f"missing after: {path.name} {key}")
                    continue
                x, y = a[key], b[key]
                if x.shape == y.shape and np.array_equal(x, y, equal_nan=x.dtype.kind == "f"):
                    same += 1
                else:
                    said.append(f"differs: {path.name} {key} {x.shape} -> {y.shape}")
            said += [f"new after: {path.name} {key}" for key in sorted(set(b.files) - set(a.files))]
    for path in sorted(before.glob("*.csv")):
        other = after / path.name
        if not other.exists() or other.read_bytes() != path.read_bytes():
            said.append(f"differs: {path.name}")
    return same, said


def main():
    before, after = (Path(arg) for arg in sys.argv[1:3])
    same, said = compare(before, after)
    print("\n".join(said))
    differ = [line for line in said if not line.startswith("new after")]
    print(f"{same} arrays identical, {len(differ)} differences")
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())

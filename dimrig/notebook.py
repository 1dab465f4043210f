"""The one switch between a chapter's reading mode and its short test mode: the one place
that reads DIMRIG_TEST. The library's experiments default to the paper's full lengths; only
the chapters shorten them, through `full_or_short`."""

import os
import tempfile
from pathlib import Path


def test_mode():
    """True when DIMRIG_TEST is set (to anything but "" or "0"): the tests are running."""
    return os.environ.get("DIMRIG_TEST", "") not in ("", "0")


def full_or_short(full, short):
    """`full` when a person is reading, `short` when the tests run the chapter:
    `full_or_short(800, 40)` iterations."""
    return short if test_mode() else full


def replay_path(name):
    """Where a chapter writes its replay page `name`: beside the notebook when a person reads
    it (to open again later), in a fresh scratch folder when the tests run it."""
    return Path(tempfile.mkdtemp()) / name if test_mode() else Path(name)

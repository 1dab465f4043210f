"""The one switch between a chapter's reading mode and its short test mode."""

import os


def test_mode():
    """True when DIMRIG_TEST is set (to anything but "" or "0"): the tests are running."""
    return os.environ.get("DIMRIG_TEST", "") not in ("", "0")


def choose(full, quick):
    """`quick` in test mode, `full` when a person is reading: `choose(500, 20)` iterations."""
    return quick if test_mode() else full

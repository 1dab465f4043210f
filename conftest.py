"""Set before any test or notebook kernel starts: the chapters read it to run short."""

import os


def pytest_configure(config):
    os.environ["DIMRIG_TEST"] = "1"

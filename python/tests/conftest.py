"""Shared fixtures. ctest runs these with Debian's /usr/bin/python3 and PYTHONPATH at the
build tree's python/ folder; FLATFLIGHT_CLI names the command-line tool built beside it."""
import os
import pathlib

import numpy as np
import pytest

import flatflight as ff

SOURCE_DIR = pathlib.Path(
    os.environ.get("FLATFLIGHT_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))


def pytest_configure(config):
    config.addinivalue_line("markers", "install: builds and installs the package with pip (slow)")


@pytest.fixture
def source_dir():
    return SOURCE_DIR


@pytest.fixture
def cli():
    path = os.environ.get("FLATFLIGHT_CLI")
    if not path:
        pytest.skip("FLATFLIGHT_CLI not set (the CLI is not built)")
    return path


@pytest.fixture
def crazyflie():
    return ff.vehicle("crazyflie")


@pytest.fixture
def three_waypoints():
    traj, _ = ff.plan(np.array([[0, 0, 1], [1, 2, 1.5], [3, 1, 1]], float), [1.5, 2.0])
    return traj

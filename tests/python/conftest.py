# SPDX-License-Identifier: GPL-3.0-or-later
"""Paths the Python tests need, from the environment ctest gives them (tests/CMakeLists.txt)."""

import os
import pathlib

import pytest


def _path(name):
    value = os.environ.get(name)
    if not value:
        pytest.fail("%s is not set: run these tests through ctest (tests/CMakeLists.txt)" % name)
    return pathlib.Path(value)


@pytest.fixture(scope="session")
def source_dir():
    return _path("BALLMESH_SOURCE_DIR")


@pytest.fixture(scope="session")
def shared_data():
    return _path("BALLMESH_SHARED_DATA")


@pytest.fixture(scope="session")
def cli():
    return _path("BALLMESH_CLI")


@pytest.fixture(scope="session")
def dump_mesh():
    return _path("BALLMESH_DUMP_MESH")


@pytest.fixture(scope="session")
def build_dir():
    return _path("BALLMESH_BUILD_DIR")


@pytest.fixture(scope="session")
def ubiquitin(source_dir):
    return source_dir / "samples" / "data" / "ubiquitin.xyzr"

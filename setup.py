# SPDX-License-Identifier: GPL-3.0-or-later
"""Builds the compiled part of the ballmesh package with the project's CMake.

pip install --no-build-isolation .      (the metadata is in pyproject.toml)

The module is built for the Python running pip (a virtual environment's too), in
build-python/ beside this file, with only the library and the module (no tools, tests or
benchmarks). Environment:
  BALLMESH_CMAKE_BUILD_DIR  an already configured build tree of this checkout to build the
                            module in instead (its ballmesh_python target; nothing is
                            reconfigured): the normal build/ when it has the module on.
  BALLMESH_CMAKE_ARGS       more arguments for the configure step (space separated).
  CMAKE_BUILD_PARALLEL_LEVEL  build jobs (default: the machine's cores).
"""

import os
import shlex
import subprocess
import sys
import sysconfig

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

HERE = os.path.dirname(os.path.abspath(__file__))


class CMakeExtension(Extension):
    def __init__(self, name):
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        target = os.path.abspath(self.get_ext_fullpath(ext.name))
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL", str(os.cpu_count() or 1))
        tree = os.environ.get("BALLMESH_CMAKE_BUILD_DIR")
        if tree:
            tree = os.path.abspath(tree)
            if not os.path.isfile(os.path.join(tree, "CMakeCache.txt")):
                sys.exit("setup.py: BALLMESH_CMAKE_BUILD_DIR=%s is not a configured build tree" % tree)
        else:
            tree = os.path.join(HERE, "build-python")
            configure = ["cmake", "-S", HERE, "-B", tree, "-DCMAKE_BUILD_TYPE=Release",
                         "-DBALLMESH_BUILD_SAMPLES=OFF", "-DBALLMESH_BUILD_TESTS=OFF",
                         "-DBALLMESH_BUILD_BENCH=OFF", "-DBALLMESH_BUILD_PYTHON=ON",
                         "-DPython3_EXECUTABLE=" + sys.executable]
            configure += shlex.split(os.environ.get("BALLMESH_CMAKE_ARGS", ""))
            subprocess.check_call(configure)
        subprocess.check_call(["cmake", "--build", tree, "--target", "ballmesh_python", "-j", jobs])
        suffix = sysconfig.get_config_var("EXT_SUFFIX")
        built = os.path.join(tree, "python", "ballmesh", "_ballmesh" + suffix)
        if not os.path.isfile(built):
            sys.exit("setup.py: the build made no %s (was the tree built for another Python?)" % built)
        os.makedirs(os.path.dirname(target), exist_ok=True)
        self.copy_file(built, target)


# setuptools' own build folder away from the CMake build/ of this checkout.
setup(ext_modules=[CMakeExtension("ballmesh._ballmesh")], cmdclass={"build_ext": CMakeBuild},
      options={"build": {"build_base": os.path.join("build-python", "setuptools")}})

# SPDX-License-Identifier: GPL-3.0-or-later
"""`pip install --no-build-isolation .` into a virtual environment, and the package from it.

The module is built in the configured build tree (BALLMESH_CMAKE_BUILD_DIR, already built, so
this only packages it); a build from scratch, without it, runs the same setup.py.
"""

import json
import os
import subprocess
import sys

import ballmesh


def test_pip_installs_a_package_that_works_outside_the_tree(source_dir, build_dir, ubiquitin, tmp_path):
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", str(venv)], check=True)
    python = str(venv / "bin" / "python")
    env = dict(os.environ, BALLMESH_CMAKE_BUILD_DIR=str(build_dir), PIP_NO_INDEX="1", PIP_NO_CACHE_DIR="1")
    env.pop("PYTHONPATH", None)
    subprocess.run([python, "-m", "pip", "install", "--no-build-isolation", "--quiet", str(source_dir)],
                   check=True, env=env, cwd=str(tmp_path))
    script = ("import ballmesh, json, sys; b = ballmesh.import_balls(sys.argv[1]); m = ballmesh.build_mesh(b, mode='paper');"
              "print(json.dumps([ballmesh.__file__, ballmesh.__version__, m.triangle_count]))")
    out = subprocess.run([python, "-c", script, str(ubiquitin)], check=True, env=env, cwd=str(tmp_path),
                         capture_output=True, text=True).stdout
    where, version, triangles = json.loads(out)
    assert where.startswith(str(venv)) and version == ballmesh.__version__
    assert triangles == ballmesh.build_mesh(ballmesh.import_balls(ubiquitin), mode="paper").triangle_count
    package = os.path.dirname(where)
    assert {"_ballmesh.pyi", "py.typed", "errors.py"} <= set(os.listdir(package))

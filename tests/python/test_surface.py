# SPDX-License-Identifier: GPL-3.0-or-later
"""ballmesh.polar_balls and ballmesh.from_surface: balls from meshes and oriented points."""

import numpy as np
import pytest

import ballmesh


def test_polar_balls_of_a_real_mesh(shared_data):
    balls, report = ballmesh.polar_balls(shared_data / "meshes" / "spot.obj", samples=2000, report=True)
    assert balls.shape == (report["balls"], 4) and len(balls) > 100
    assert np.all(np.isfinite(balls)) and np.all(balls[:, 3] > 0)
    assert report["inside"] == "mesh" and report["samples"] > 0
    again = ballmesh.polar_balls(shared_data / "meshes" / "spot.obj", samples=2000)
    assert np.array_equal(balls, again)  # the same seed, the same balls


def test_polar_balls_from_arrays_equal_those_from_the_file(source_dir):
    path = source_dir / "tests" / "data" / "meshes" / "two-balls.obj"
    vertices, faces = [], []
    for line in path.read_text().splitlines():
        parts = line.split()
        if parts and parts[0] == "v":
            vertices.append([float(x) for x in parts[1:4]])
        elif parts and parts[0] == "f":
            faces.append([int(p.split("/")[0]) - 1 for p in parts[1:4]])
    from_file = ballmesh.polar_balls(path, samples=500)
    from_arrays = ballmesh.polar_balls(positions=np.array(vertices), triangles=np.array(faces), samples=500)
    assert np.array_equal(from_file, from_arrays)


def test_from_surface_meets_its_bound_and_the_union_builds(source_dir):
    path = source_dir / "tests" / "data" / "meshes" / "two-balls.obj"
    balls, report = ballmesh.from_surface(path, report=True)
    assert report["converged"] and report["within_tolerance"] and report["distance"] <= report["tolerance"]
    assert report["union_topology"] == {"components": 2, "tunnels": 0, "voids": 0} or report["topology_matches"]
    mesh = ballmesh.build_mesh(balls)
    assert ballmesh.validate(balls, mesh, max_error=mesh.stats["tolerance_used"])["passed"]


def test_surface_errors(tmp_path):
    with pytest.raises(ballmesh.IoError):
        ballmesh.polar_balls(tmp_path / "none.obj")
    with pytest.raises(ballmesh.InvalidArgumentError, match="inside"):
        ballmesh.polar_balls(positions=np.zeros((4, 3)), normals=np.ones((4, 3)), inside="guess")
    with pytest.raises(ballmesh.InvalidArgumentError, match="either"):
        ballmesh.from_surface()

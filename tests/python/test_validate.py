# SPDX-License-Identifier: GPL-3.0-or-later
"""ballmesh.validate: validate_mesh's report, for built meshes and meshes from arrays."""

import numpy as np
import pytest

import ballmesh


@pytest.fixture(scope="module")
def built(ubiquitin):
    balls = ballmesh.import_balls(ubiquitin)
    return balls, ballmesh.build_mesh(balls, relative_tolerance=1e-2)


def test_arrays_and_the_mesh_object_give_the_same_report(built):
    balls, mesh = built
    tolerance = mesh.stats["tolerance_used"]
    from_mesh = ballmesh.validate(balls, mesh, rays=4000, max_error=tolerance)
    from_arrays = ballmesh.validate(balls, np.array(mesh.vertices), np.array(mesh.triangles, dtype=np.int64),
                                    rays=4000, max_error=tolerance)
    assert from_mesh == from_arrays
    assert from_mesh["passed"] and from_mesh["failures"] == ""
    assert [from_mesh["union_" + k] for k in ("components", "tunnels", "voids")] == \
        [mesh.stats["topology"][k] for k in ("components", "tunnels", "voids")]
    assert from_mesh["mesh_shells"] == mesh.stats["topology"]["components"] + mesh.stats["topology"]["voids"]


def test_a_mesh_with_a_hole_fails(built):
    balls, mesh = built
    kept = np.array(mesh.triangles)[np.arange(mesh.triangle_count) % 10 != 0]
    report = ballmesh.validate(balls, np.array(mesh.vertices), kept, rays=4000, max_error=mesh.stats["tolerance_used"])
    assert not report["passed"] and report["failures"]
    assert not report["closed_manifold"]


def test_a_mesh_moved_by_twice_the_threshold_fails(built):
    balls, mesh = built
    threshold = mesh.stats["tolerance_used"]
    assert ballmesh.validate(balls, mesh, rays=4000, max_error=threshold)["passed"]
    shifted = np.array(mesh.vertices) + [2 * threshold, 0, 0]
    report = ballmesh.validate(balls, shifted, np.array(mesh.triangles), rays=4000, max_error=threshold)
    assert not report["passed"]
    assert report["deviation_max"] > threshold


def test_per_triangle_deviation_is_one_float_per_triangle(built):
    balls, mesh = built
    report = ballmesh.validate(balls, mesh, rays=1000, per_triangle=True)
    deviation = report["triangle_deviation"]
    assert deviation.dtype == np.float32 and deviation.shape == (mesh.triangle_count,)
    assert np.all(np.isfinite(deviation)) and deviation.max() <= mesh.stats["tolerance_used"] * 1.01


def test_bad_meshes_are_invalid_arguments(built):
    balls, mesh = built
    with pytest.raises(ballmesh.InvalidArgumentError, match="vertex index"):
        ballmesh.validate(balls, np.array(mesh.vertices), np.array([[0, 1, mesh.vertex_count]]))
    with pytest.raises(ballmesh.InvalidArgumentError, match="triangles"):
        ballmesh.validate(balls, np.array(mesh.vertices), np.array([[0.0, 1.0, 2.0]]))
    with pytest.raises(ballmesh.InvalidArgumentError, match="a mesh"):
        ballmesh.validate(balls, np.array(mesh.vertices))

# SPDX-License-Identifier: GPL-3.0-or-later
"""ballmesh.build_mesh: the C++ library's meshes, from NumPy arrays of any layout."""

import gc
import subprocess

import numpy as np
import pytest

import ballmesh

# Real proxies of ../shared/data and the bundled molecule, in both modes.
CASES = [
    ("samples/data/ubiquitin.xyzr", "tolerance", 1e-3),
    ("shared:sph/bunny-1500.sph", "paper", None),
    ("shared:sph/bunny-1500.sph", "tolerance", 1e-3),
    ("shared:ma/camilaceles-hand-qmat-500.ma", "tolerance", 1e-2),
]


def resolve(name, source_dir, shared_data):
    return shared_data / name[len("shared:"):] if name.startswith("shared:") else source_dir / name


def cpp_mesh(dump_mesh, path, mode, relative, out):
    args = [str(dump_mesh), str(path), mode] + ([repr(relative)] if mode == "tolerance" else []) + [str(out)]
    subprocess.run(args, check=True)
    return {name: np.fromfile(str(out) + "." + name, dtype=dtype)
            for name, dtype in (("positions", np.float64), ("triangles", np.uint32),
                                ("vertex_balls", np.uint32), ("triangle_ball", np.uint32))}


def build(balls, mode, relative, **kwargs):
    if mode == "paper":
        return ballmesh.build_mesh(balls, mode="paper", **kwargs)
    return ballmesh.build_mesh(balls, relative_tolerance=relative, **kwargs)


def same_arrays(a, b):
    return all(np.array_equal(getattr(a, k), getattr(b, k)) and getattr(a, k).dtype == getattr(b, k).dtype
               for k in ("vertices", "triangles", "vertex_balls", "triangle_ball"))


@pytest.mark.parametrize("name,mode,relative", CASES)
def test_meshes_equal_the_cpp_api_bit_for_bit(name, mode, relative, source_dir, shared_data, dump_mesh, tmp_path):
    path = resolve(name, source_dir, shared_data)
    mesh = build(ballmesh.import_balls(path), mode, relative)
    cpp = cpp_mesh(dump_mesh, path, mode, relative, tmp_path / "mesh")
    assert mesh.vertices.tobytes() == cpp["positions"].tobytes()
    assert mesh.triangles.tobytes() == cpp["triangles"].tobytes()
    assert mesh.vertex_balls.tobytes() == cpp["vertex_balls"].tobytes()
    assert mesh.triangle_ball.tobytes() == cpp["triangle_ball"].tobytes()
    assert mesh.vertices.shape == (mesh.vertex_count, 3) and mesh.triangles.shape == (mesh.triangle_count, 3)


def euler_characteristic(mesh):
    t = mesh.triangles.astype(np.int64)
    edges = np.sort(np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]]), axis=1)
    return mesh.vertex_count - len(np.unique(edges, axis=0)) + mesh.triangle_count


@pytest.mark.parametrize("name,mode,relative", [c for c in CASES if c[1] == "tolerance"])
def test_meshes_pass_the_validator_with_the_unions_topology(name, mode, relative, source_dir, shared_data):
    balls = ballmesh.import_balls(resolve(name, source_dir, shared_data))
    mesh = build(balls, mode, relative)
    topology = ballmesh.union_topology(balls)
    stats = mesh.stats
    assert stats["topology"] == {k: topology[k] for k in ("components", "tunnels", "voids")}
    assert stats["hidden_balls"] == topology["hidden_balls"]
    shells = topology["components"] + topology["voids"] - stats["filled_voids"]
    assert euler_characteristic(mesh) == 2 * shells - 2 * topology["tunnels"]
    # At the build's own tolerance, as `ballmesh convert --validate` (the default, 1e-3 of
    # the diagonal, for the 1e-3 builds; paper mode has no bound to check).
    report = ballmesh.validate(balls, mesh, max_error=stats["tolerance_used"])
    assert report["passed"], report["failures"]
    assert report["closed_manifold"]


def test_float32_records_with_a_row_stride_are_read_in_place(ubiquitin):
    balls = ballmesh.import_balls(ubiquitin)
    records = np.zeros((len(balls), 7), dtype=np.float32)  # an id, x, y, z, r, two more fields
    records[:, 1:5] = balls
    view = records[:, 1:5]
    assert view.strides == (28, 4) and not view.flags.c_contiguous
    layout = ballmesh._ballmesh._ball_layout(view)
    assert layout == {"copied": False, "scalar": "float32", "stride_bytes": 28}
    mesh = ballmesh.build_mesh(view)
    # The same values as doubles, copied: the same mesh, so the floats were read as they are.
    assert same_arrays(mesh, ballmesh.build_mesh(view.astype(np.float64)))


def test_float64_slices_are_read_in_place_and_other_layouts_copied(ubiquitin):
    balls = ballmesh.import_balls(ubiquitin)
    wide = np.hstack([balls, np.ones((len(balls), 2))])
    assert ballmesh._ballmesh._ball_layout(wide[:, :4]) == {"copied": False, "scalar": "float64", "stride_bytes": 48}
    assert ballmesh._ballmesh._ball_layout(wide[::2, :4])["copied"] is False
    for copied in (np.asfortranarray(balls), balls.astype(np.float16), (balls * 1000).astype(np.int64),
                   balls.astype(">f8")):
        assert ballmesh._ballmesh._ball_layout(copied)["copied"] is True
    reference = ballmesh.build_mesh(balls, mode="paper")
    assert same_arrays(reference, ballmesh.build_mesh(np.asfortranarray(balls), mode="paper"))
    assert same_arrays(reference, ballmesh.build_mesh(balls.tolist(), mode="paper"))
    assert same_arrays(reference, ballmesh.build_mesh(balls.astype(">f8"), mode="paper"))
    every_other = ballmesh.build_mesh(wide[::2, :4], mode="paper")
    assert same_arrays(every_other, ballmesh.build_mesh(np.ascontiguousarray(balls[::2]), mode="paper"))


def test_centers_and_radii_apart_give_the_same_mesh(ubiquitin):
    balls = ballmesh.import_balls(ubiquitin)
    together = ballmesh.build_mesh(balls, relative_tolerance=1e-2)
    apart = ballmesh.build_mesh(centers=balls[:, :3], radii=balls[:, 3], relative_tolerance=1e-2)
    assert same_arrays(together, apart)


def test_one_thread_and_all_cores_give_the_same_bytes(ubiquitin):
    balls = ballmesh.import_balls(ubiquitin)
    assert same_arrays(ballmesh.build_mesh(balls, threads=1), ballmesh.build_mesh(balls, threads=0))
    assert same_arrays(ballmesh.build_mesh(balls, threads=1), ballmesh.build_mesh(balls, threads=2))


def test_an_absolute_tolerance_is_the_one_used(ubiquitin):
    mesh = ballmesh.build_mesh(ballmesh.import_balls(ubiquitin), tolerance=0.05)
    assert mesh.stats["tolerance_used"] == 0.05
    assert ballmesh.build_mesh(ballmesh.import_balls(ubiquitin), mode="paper").stats["tolerance_used"] == 0


def test_mesh_arrays_are_read_only_and_outlive_the_mesh(ubiquitin):
    mesh = ballmesh.build_mesh(ballmesh.import_balls(ubiquitin), mode="paper")
    vertices, triangles, expected = mesh.vertices, mesh.triangles, mesh.vertices.copy()
    assert not vertices.flags.writeable and not triangles.flags.writeable
    with pytest.raises(ValueError):
        vertices[0, 0] = 1.0
    del mesh
    gc.collect()
    assert np.array_equal(vertices, expected) and triangles.max() < len(vertices)


def test_bad_balls_raise_invalid_argument_naming_the_first():
    balls = np.tile([0.0, 0.0, 0.0, 1.0], (10, 1))
    balls[:, 0] = np.arange(10)
    bad = balls.copy()
    bad[7, 1] = np.nan
    with pytest.raises(ballmesh.InvalidArgumentError) as caught:
        ballmesh.build_mesh(bad)
    assert "7" in str(caught.value) and caught.value.code == "InvalidArgument"
    assert isinstance(caught.value, ValueError) and isinstance(caught.value, ballmesh.Error)
    bad = balls.copy()
    bad[3, 3] = 0.0
    with pytest.raises(ballmesh.InvalidArgumentError, match="3"):
        ballmesh.build_mesh(bad)
    for wrong, says in ((balls[:, :3], r"shape \(n, 4\)"), (balls.astype(complex), "real numbers"),
                        (np.zeros((0, 4)), "ball"), ("balls", "real numbers")):
        with pytest.raises(ballmesh.InvalidArgumentError, match=says):
            ballmesh.build_mesh(wrong)
    with pytest.raises(ballmesh.InvalidArgumentError, match="not both"):
        ballmesh.build_mesh(balls, centers=balls[:, :3], radii=balls[:, 3])
    with pytest.raises(ballmesh.InvalidArgumentError, match="differ in length"):
        ballmesh.build_mesh(centers=balls[:, :3], radii=balls[:5, 3])
    with pytest.raises(ballmesh.InvalidArgumentError, match="mode"):
        ballmesh.build_mesh(balls, mode="fast")
    with pytest.raises(ballmesh.InvalidArgumentError, match="threads"):
        ballmesh.build_mesh(balls, threads=-1)


def test_too_many_triangles_fail_instead_of_exhausting_memory(ubiquitin):
    with pytest.raises(ballmesh.InvalidArgumentError):
        ballmesh.build_mesh(ballmesh.import_balls(ubiquitin), max_triangles=1000)

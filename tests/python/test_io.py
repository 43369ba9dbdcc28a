# SPDX-License-Identifier: GPL-3.0-or-later
"""ballmesh.import_balls and ballmesh.write_gltf: the importers' and the exporter's own results."""

import os
import subprocess

import numpy as np
import pytest

import ballmesh


def test_a_bad_line_raises_parse_error_with_file_and_line(tmp_path):
    path = tmp_path / "bad.xyzr"
    path.write_text("0 0 0 1\n1 0 0 1\n2 0 0 -1\n")
    with pytest.raises(ballmesh.ParseError) as caught:
        ballmesh.import_balls(path)
    error = caught.value
    assert error.path == str(path) and error.line == 3 and error.code == "ParseError" and error.code_value == 2
    assert "radius" in error.message and isinstance(error, ValueError)


def test_a_missing_file_raises_io_error(tmp_path):
    with pytest.raises(ballmesh.IoError) as caught:
        ballmesh.import_balls(tmp_path / "missing.sph")
    assert isinstance(caught.value, OSError) and "missing.sph" in str(caught.value)


def test_an_unknown_format_is_an_invalid_argument(ubiquitin):
    with pytest.raises(ballmesh.InvalidArgumentError, match="format"):
        ballmesh.import_balls(ubiquitin, format="stl")


def test_formats_and_reports(shared_data):
    balls, report = ballmesh.import_balls(shared_data / "molecules" / "apbs-1UBQ.pdb", report=True)
    assert report["format"] == "pdb" and report["balls"] == len(balls) and report["skipped"] >= 0
    assert balls.dtype == np.float64 and balls.shape[1] == 4 and np.all(balls[:, 3] > 0)
    with_water, _ = ballmesh.import_balls(shared_data / "molecules" / "apbs-1UBQ.pdb", drop_waters=False, report=True)
    assert len(with_water) > len(balls)
    root = ballmesh.import_balls(shared_data / "sph" / "bunny-1500.sph", level=0)
    deepest = ballmesh.import_balls(shared_data / "sph" / "bunny-1500.sph")
    assert len(root) == 1 and len(deepest) > 100


@pytest.mark.parametrize("encoding,flag", [("float", None), ("quantized", "--quantize"), ("draco", "--draco"),
                                           ("meshopt", "--meshopt")])
def test_gltf_files_are_the_command_lines_byte_for_byte(encoding, flag, ubiquitin, cli, tmp_path):
    balls = ballmesh.import_balls(ubiquitin)
    mesh = ballmesh.build_mesh(balls)
    report = ballmesh.write_gltf(tmp_path / "py.glb", mesh, balls, encoding=encoding)
    subprocess.run([str(cli), "convert", str(ubiquitin), str(tmp_path / "cli.glb")] + ([flag] if flag else []),
                   check=True, stdout=subprocess.DEVNULL)
    written = (tmp_path / "py.glb").read_bytes()
    assert written == (tmp_path / "cli.glb").read_bytes()
    assert report["bytes"] == len(written) and report["triangles"] == mesh.triangle_count


def test_gltf_with_bin_and_paper_mode_match_the_command_line(ubiquitin, cli, tmp_path):
    balls = ballmesh.import_balls(ubiquitin)
    ballmesh.write_gltf(tmp_path / "py.gltf", ballmesh.build_mesh(balls, mode="paper"), balls, normals="smooth")
    subprocess.run([str(cli), "convert", str(ubiquitin), str(tmp_path / "cli.gltf"), "--paper", "--normals", "smooth"],
                   check=True, stdout=subprocess.DEVNULL)
    for ext in ("gltf", "bin"):
        assert (tmp_path / ("py." + ext)).read_bytes().replace(b"py.bin", b"cli.bin") == \
            (tmp_path / ("cli." + ext)).read_bytes()


def test_a_failed_write_leaves_no_file(ubiquitin, tmp_path):
    balls = ballmesh.import_balls(ubiquitin)
    mesh = ballmesh.build_mesh(balls, mode="paper")
    with pytest.raises(ballmesh.IoError):
        ballmesh.write_gltf(tmp_path / "no" / "such" / "folder.glb", mesh, balls)
    with pytest.raises(ballmesh.InvalidArgumentError, match=".glb or .gltf"):
        ballmesh.write_gltf(tmp_path / "mesh.stl", mesh, balls)
    with pytest.raises(ballmesh.InvalidArgumentError, match="build_mesh"):
        ballmesh.write_gltf(tmp_path / "arrays.glb", ballmesh.Mesh(mesh.vertices, mesh.triangles), balls)
    with pytest.raises(ballmesh.InvalidArgumentError, match="built from"):
        ballmesh.write_gltf(tmp_path / "fewer.glb", mesh, balls[:10])
    with pytest.raises(ballmesh.InvalidArgumentError, match="encoding"):
        ballmesh.write_gltf(tmp_path / "x.glb", mesh, balls, encoding="zip")
    assert os.listdir(tmp_path) == []

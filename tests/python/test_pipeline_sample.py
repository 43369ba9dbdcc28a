# SPDX-License-Identifier: GPL-3.0-or-later
"""samples/python/convert_folder.py: a folder of proxies, the command line's files byte for byte."""

import shutil
import subprocess
import sys


def test_a_folder_converts_to_the_command_lines_files(source_dir, shared_data, cli, tmp_path):
    inputs = tmp_path / "proxies"
    inputs.mkdir()
    shutil.copy(source_dir / "samples" / "data" / "ubiquitin.xyzr", inputs)
    shutil.copy(shared_data / "sph" / "bunny-1500.sph", inputs)
    shutil.copy(shared_data / "ma" / "camilaceles-hand-qmat-200.ma", inputs)
    (inputs / "broken.xyzr").write_text("0 0 0 1\n1 2\n")
    (inputs / "notes.txt").write_text("not a proxy\n")
    out = tmp_path / "meshes"
    run = subprocess.run([sys.executable, str(source_dir / "samples" / "python" / "convert_folder.py"), str(inputs),
                          str(out), "--encoding", "draco", "--validate"], capture_output=True, text=True)
    assert run.returncode == 1, run.stderr  # broken.xyzr failed, and said so
    assert "broken.xyzr" in run.stdout and "failed: " in run.stdout and ":2:" in run.stdout
    assert "3 of 4 converted" in run.stdout
    assert sorted(p.name for p in out.iterdir()) == ["bunny-1500.glb", "camilaceles-hand-qmat-200.glb", "ubiquitin.glb"]
    for made in out.iterdir():
        source = next(p for p in inputs.iterdir() if p.stem == made.stem)
        expected = tmp_path / ("cli-" + made.name)
        subprocess.run([str(cli), "convert", str(source), str(expected), "--draco", "--validate"], check=True,
                       stdout=subprocess.DEVNULL)
        assert made.read_bytes() == expected.read_bytes(), made.name

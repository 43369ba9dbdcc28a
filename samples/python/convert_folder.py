#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Converts a folder of ball proxies to glTF meshes, as an asset pipeline step would.

    python3 samples/python/convert_folder.py proxies/ meshes/ [--paper | --tolerance REL]
        [--encoding float|quantized|draco|meshopt] [--validate] [--threads N]

Every ball file in INPUT (.xyzr .csv .pqr .pdb .sph .ma .json .gltf .glb) becomes
OUTPUT/<name>.glb, byte for byte what `ballmesh convert` writes with the same options
(--validate: the validator at the build's tolerance, as `ballmesh convert --validate`, and
a file that fails is not written). A progress bar (tqdm when installed, else a line per
file) and then a table: balls, triangles, topology, measured error, bytes, seconds.
Exit status: 0 when every file converted, 1 otherwise (the table says which and why).
Balls on a skeleton are converted as static balls (`ballmesh convert --static`).
"""

import argparse
import os
import pathlib
import sys
import time

import ballmesh

class ValidationFailed(Exception):
    """The mesh was built but the validator failed it (the file is not written)."""


EXTENSIONS = {".xyzr", ".csv", ".pqr", ".pdb", ".sph", ".ma", ".json", ".gltf", ".glb"}


def progress_bar(items):
    """tqdm's bar when it is installed; otherwise one line per item on stderr."""
    try:
        from tqdm import tqdm
        return tqdm(items, unit="file")
    except ImportError:
        def plain():
            for k, item in enumerate(items, 1):
                print("[%d/%d] %s" % (k, len(items), item.name), file=sys.stderr, flush=True)
                yield item
        return plain()


def convert(path, output, args):
    """One file: a row of the summary table (raises ballmesh.Error or ValidationFailed)."""
    start = time.perf_counter()
    balls = ballmesh.import_balls(path)
    if args.paper:
        mesh = ballmesh.build_mesh(balls, mode="paper", threads=args.threads)
    else:
        mesh = ballmesh.build_mesh(balls, relative_tolerance=args.tolerance, threads=args.threads)
    stats = mesh.stats
    measured = None
    if args.validate:
        # The threshold `ballmesh convert --validate` applies: the build's tolerance (paper
        # mode: the validator's default, 1e-3 of the diagonal).
        report = ballmesh.validate(balls, mesh, max_error=stats["tolerance_used"], threads=args.threads)
        if not report["passed"]:
            raise ValidationFailed(report["failures"])
        measured = report["deviation_max"]
    written = ballmesh.write_gltf(output, mesh, balls, encoding=args.encoding, measured_error=measured)
    topology = stats["topology"]
    return [path.name, str(len(balls)), str(mesh.triangle_count),
            "%d/%d/%d" % (topology["components"], topology["tunnels"], topology["voids"]),
            "%.3g" % measured if measured is not None else "-", str(written["bytes"]),
            "%.2f" % (time.perf_counter() - start), "ok"]


def print_table(rows):
    header = ["file", "balls", "triangles", "b0/b1/b2", "error", "bytes", "seconds", "status"]
    widths = [max(len(r[k]) for r in [header] + rows) for k in range(len(header))]
    for r in [header] + rows:
        print("  ".join(cell.ljust(w) if k in (0, 7) else cell.rjust(w) for k, (cell, w) in enumerate(zip(r, widths))))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("input", type=pathlib.Path, help="folder of ball proxy files")
    parser.add_argument("output", type=pathlib.Path, help="folder for the .glb files (made if missing)")
    mode = parser.add_mutually_exclusive_group()
    mode.add_argument("--tolerance", type=float, default=1e-3,
                      help="tolerance as a fraction of each union's bounding-box diagonal (default 1e-3)")
    mode.add_argument("--paper", action="store_true", help="the seed paper's coarse surface")
    parser.add_argument("--encoding", choices=["float", "quantized", "draco", "meshopt"], default="float")
    parser.add_argument("--validate", action="store_true", help="check each mesh with the Embree validator")
    parser.add_argument("--threads", type=int, default=0, help="0: all cores (default)")
    args = parser.parse_args(argv)
    if not args.input.is_dir():
        parser.error("%s is not a folder" % args.input)
    files = sorted(p for p in args.input.iterdir() if p.is_file() and p.suffix.lower() in EXTENSIONS)
    if not files:
        parser.error("%s holds no ball files (%s)" % (args.input, " ".join(sorted(EXTENSIONS))))
    args.output.mkdir(parents=True, exist_ok=True)
    rows, failed = [], 0
    for path in progress_bar(files):
        try:
            rows.append(convert(path, args.output / (path.stem + ".glb"), args))
        except ballmesh.Error as error:
            failed += 1
            rows.append([path.name] + ["-"] * 6 + ["failed: %s (%s)" % (error.message, error.code)])
        except ValidationFailed as failure:
            failed += 1
            rows.append([path.name] + ["-"] * 6 + ["failed validation: %s" % failure])
    print_table(rows)
    print("%d of %d converted" % (len(files) - failed, len(files)))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

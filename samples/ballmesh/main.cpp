// SPDX-License-Identifier: GPL-3.0-or-later
// The ballmesh command line tool: argument parsing only, over cli::convert().
#include <iostream>

#include <CLI/CLI.hpp>

#include <ballmesh/version.h>

#include "convert.h"

int main(int argc, char** argv) {
  using namespace ballmesh;
  CLI::App app{"ballmesh: the boundary of a union of balls as a closed triangle mesh"};
  app.set_version_flag("--version", std::string(version_string()));
  app.require_subcommand(1);

  cli::ConvertSettings settings;
  double tolerance = 0, relative = 0;
  bool paper = false;
  CLI::App* convert = app.add_subcommand("convert", "Mesh a ball file");
  convert->footer(
      "Input: xyzr, csv, pqr, pdb, sph (sphere tree), sofa-sph, ma (medial axis), gltf/glb\n"
      "(sphere colliders) or json; detected from content and extension (--format overrides).\n"
      "Output: .glb, .gltf (+ .bin), .ply (binary; --ascii for text) or .obj.\n\n"
      "Examples:\n"
      "  ballmesh convert balls.xyzr mesh.glb\n"
      "  ballmesh convert balls.xyzr small.glb --draco --ball-attribute\n"
      "  ballmesh convert balls.xyzr collision.glb --normals none --quantize\n"
      "  ballmesh convert balls.xyzr mesh.ply\n"
      "  ballmesh convert balls.xyzr mesh.obj --relative-tolerance 1e-4\n"
      "  ballmesh convert balls.xyzr coarse.ply --paper\n\n"
      "Exit codes: 0 ok, 1 usage, 2 input unreadable, 3 build failed, 4 output not written.");
  convert->add_option("input", settings.input, "balls file")->required();
  std::string format = "auto";
  convert->add_option("--format", format, "input format (auto, xyzr, csv, pqr, pdb, sph, sofa-sph, ma, gltf, json)")
      ->check([](const std::string& v) {
        ballmesh::importers::Format f;
        return ballmesh::importers::parse_format_name(v, f) ? std::string() : "unknown format '" + v + "'";
      });
  convert->add_option("--sph-level", settings.import.sphere_tree.level,
                      "sphere-tree level to read (0 = root; default the deepest)");
  convert->add_flag("--sph-inner", settings.import.sphere_tree.inner_nodes,
                    "also read the sphere tree's levels above --sph-level");
  convert->add_flag("--pdb-no-hydrogens", settings.import.pdb.drop_hydrogens, "PDB: drop hydrogens");
  bool keep_waters = false;
  convert->add_flag("--pdb-keep-waters", keep_waters, "PDB: keep water molecules");
  convert->add_option("--ma-spacing", settings.import.medial_axis.spacing,
                      "medial axis: also interpolate balls along edges and faces this far apart")
      ->check(CLI::NonNegativeNumber);
  convert->add_option("output", settings.output, "mesh file (.glb, .gltf, .ply or .obj)")->required();
  auto* tol = convert->add_option("--tolerance", tolerance,
                                  "largest distance between mesh and union, in input units")
                  ->check(CLI::PositiveNumber);
  auto* rel = convert->add_option("--relative-tolerance", relative,
                                  "tolerance as a fraction of the bounding-box diagonal "
                                  "(default 1e-3)")
                  ->check(CLI::PositiveNumber);
  auto* pap = convert->add_flag("--paper", paper,
                                "the seed paper's coarse surface: boundary vertices only");
  tol->excludes(rel);
  pap->excludes(tol);
  pap->excludes(rel);
  convert->add_flag("--ascii", settings.ascii_ply, "write ASCII PLY instead of binary");
  std::string normals = "exact";
  convert->add_option("--normals", normals,
                      "glTF normals: exact (sphere normals, sharp creases; default), smooth, none")
      ->check(CLI::IsMember({"exact", "smooth", "none"}));
  bool quantize = false, draco = false;
  auto* q = convert->add_flag("--quantize", quantize, "glTF with KHR_mesh_quantization (int16 positions)");
  auto* d = convert->add_flag("--draco", draco, "glTF with KHR_draco_mesh_compression");
  q->excludes(d);
  convert->add_flag("--ball-attribute", settings.gltf.ball_attribute,
                    "glTF per-vertex _BALL: the index of the ball each vertex lies on");
  convert->add_option("--draco-bits", settings.gltf.draco_position_bits,
                      "Draco position quantization bits (default: from the tolerance)")
      ->check(CLI::Range(1, 30));
  convert->add_option("--draco-speed", settings.gltf.draco_speed,
                      "Draco encoder speed, 0 smallest .. 10 fastest (default 5)")
      ->check(CLI::Range(0, 10));
  convert->add_flag("-q,--quiet", settings.quiet, "print nothing on success");

  std::string render_in, render_out;
  bool render_paper = false;
  CLI::App* render = app.add_subcommand("render", "Mesh a ball file and draw balls, mesh and deviation to a PNG");
  render->footer("Example:\n  ballmesh render balls.xyzr preview.png\n\n"
                 "Three panels: the balls, the mesh, the mesh coloured by its distance to the union.");
  render->add_option("input", render_in, "balls file")->required();
  render->add_option("output", render_out, "PNG file")->required();
  render->add_flag("--paper", render_paper, "mesh in paper mode");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? cli::kExitOk : cli::kExitUsage;
  }
  if (tolerance > 0) settings.build.tolerance = tolerance;
  if (relative > 0) settings.build.relative_tolerance = relative;
  if (paper) settings.build.mode = MeshMode::Paper;
  importers::parse_format_name(format, settings.import.format);
  settings.import.pdb.drop_waters = !keep_waters;
  settings.gltf.normals = normals == "smooth" ? exporters::NormalMode::Smooth
                          : normals == "none" ? exporters::NormalMode::None
                                              : exporters::NormalMode::Exact;
  settings.gltf.encoding = draco      ? exporters::Encoding::Draco
                           : quantize ? exporters::Encoding::Quantized
                                      : exporters::Encoding::Float;
  if (render->parsed()) {
    cli::RenderSettings r;
    r.input = render_in;
    r.output = render_out;
    if (render_paper) r.build.mode = MeshMode::Paper;
    return cli::render(r, std::cout, std::cerr);
  }
  return cli::convert(settings, std::cout, std::cerr);
}

// SPDX-License-Identifier: GPL-3.0-or-later
// `ballmesh convert`: balls file in, mesh file out. The command's logic, callable from tests.
#pragma once

#include <iosfwd>
#include <string>

#include <ballmesh/build.h>
#include <ballmesh/exporters/gltf.h>
#include <ballmesh/importers/import.h>

namespace ballmesh::cli {

// Exit codes of the ballmesh tool.
enum ExitCode : int {
  kExitOk = 0,
  kExitUsage = 1,    // bad command line
  kExitInput = 2,    // the input could not be read or parsed
  kExitBuild = 3,    // the mesh could not be built
  kExitOutput = 4,   // the output could not be written
};

struct ConvertSettings {
  std::string input;   // any format importers::import_balls_file reads
  importers::ImportOptions import;
  std::string output;  // .glb, .gltf (+ .bin), .ply or .obj
  BuildOptions build;
  exporters::GltfOptions gltf;  // for .glb / .gltf; `binary` follows the extension
  bool ascii_ply = false;
  bool quiet = false;
};

// Runs the conversion. Prints a summary to `out` unless quiet, and one-line diagnostics
// "ballmesh: error: ..." to `err`. Returns an ExitCode.
int convert(const ConvertSettings& settings, std::ostream& out, std::ostream& err);

struct RenderSettings {
  std::string input, output;  // balls file, PNG
  BuildOptions build;
};

// `ballmesh render`: builds the mesh and writes the three-panel preview.
int render(const RenderSettings& settings, std::ostream& out, std::ostream& err);

}  // namespace ballmesh::cli

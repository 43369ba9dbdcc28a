// SPDX-License-Identifier: GPL-3.0-or-later
// `ballmesh convert`: balls file in, mesh file out. The command's logic, callable from tests.
#pragma once

#include <iosfwd>
#include <string>

#include <ballmesh/build.h>
#include <ballmesh/exporters/gltf.h>
#include <ballmesh/importers/import.h>
#include <ballmesh/importers/polar_balls.h>
#include <ballmesh/importers/surface_balls.h>
#include <ballmesh/skinning.h>

namespace ballmesh::cli {

// Exit codes of the ballmesh tool.
enum ExitCode : int {
  kExitOk = 0,
  kExitUsage = 1,    // bad command line
  kExitInput = 2,    // the input could not be read or parsed
  kExitBuild = 3,    // the mesh could not be built
  kExitOutput = 4,   // the output could not be written
  kExitInvalid = 5,  // the mesh failed validation
};
// A batch conversion exits with the number of files that failed (at most 100); 0 when all
// succeeded.

struct ConvertSettings {
  std::string input;   // any format importers::import_balls_file reads
  importers::ImportOptions import;
  // INPUT is a surface (a mesh or a point set, importers::import_surface_file): the balls are
  // its inner polar balls, sampled adaptively until the union keeps the surface's topology
  // within a distance bound, optionally fewer (importers/surface_balls.h). After adaptive
  // sampling (or with surface.expect_genus) a union that misses the topology or the bound fails
  // with kExitBuild and writes nothing, saying what differs and where; a single round
  // (adaptive off, or an inside test other than the mesh's) only warns.
  bool from_surface = false;
  importers::SurfaceBallOptions surface;
  // Also write the balls meshed here: .xyzr, or .glb / .gltf (KHR_implicit_shapes sphere
  // colliders on nodes of their own, no mesh).
  std::string balls_out;
  std::string output;  // .glb, .gltf (+ .bin), .ply or .obj
  BuildOptions build;
  exporters::GltfOptions gltf;  // for .glb / .gltf; `binary` follows the extension
  bool ascii_ply = false;
  bool quiet = false;
  bool json = false;          // machine-readable summary on stdout
  bool progress = false;      // a progress bar on stderr
  std::string up = "y";       // the input's up axis: "z" turns Z-up data into glTF's Y-up
  double scale = 1;           // multiplies coordinates and radii (e.g. to metres)
  bool validate = false;      // run the validator; fail above max_error
  double max_error = 0;       // 0: the tolerance the mesh was built with (paper: 1e-3 diagonal)
  std::string report;         // write a JSON report here
  std::string output_format = "glb";  // for a batch (OUTPUT is a folder)
  int jobs = 1;               // batch: files converted at once
  int threads = 0;            // threads per build and validation; 0: all cores, 1: this one
  // Balls on a skeleton (a glTF with skins or animations, a JSON or CSV rig) and a glTF
  // output give a skinned file, unless static_mesh: the bind-pose mesh alone.
  bool static_mesh = false;
  SkinWeightOptions skin;
  bool keep_colliders = false;  // skinned: the balls also as sphere colliders on their joints
  // An enclosing proxy (ballmesh/enclose.h): the mesh of the balls grown by twice the
  // tolerance, checked to contain the union with every mesh point outside it by at most the
  // margin plus the encoding's error; a check that fails exits kExitInvalid.
  bool enclose = false;
  // Levels of detail (glTF output, static balls): per level "paper" or a tolerance relative
  // to the diagonal, finest first; the first replaces the build's own mode and tolerance.
  // Every level is a mesh of the union at its own tolerance, measured by the validator.
  std::vector<std::string> lod;
  bool lod_files = false;  // one file per level (OUTPUT's stem + "-lodN") instead of MSFT_lod
  // The levels after the first mesh the balls grown by this much, closing tunnels and voids
  // narrower than twice it; their error bound grows by it. 0: off.
  double lod_close = 0;
  // The levels after the first (tolerance levels) are meshes at half their tolerance
  // simplified against the union down to it (ballmesh/simplify.h); false keeps each level
  // the mesh at its own tolerance, every triangle on one sphere.
  bool lod_simplify = true;
};

// Runs the conversion. Prints a summary to `out` unless quiet, and one-line diagnostics
// "ballmesh: error: ..." to `err`. Returns an ExitCode.
int convert(const ConvertSettings& settings, std::ostream& out, std::ostream& err);

struct RenderSettings {
  std::string input, output;  // balls file, PNG
  std::string mesh;           // optional mesh file; built from the balls when empty
  BuildOptions build;
  // INPUT is a rig and MESH its skinned glTF: draw the worst frame of its animations.
  bool animations = false;
  int samples = 3;
};

// `ballmesh render`: the three-panel preview of the balls and a mesh (built when not given).
int render(const RenderSettings& settings, std::ostream& out, std::ostream& err);

struct ValidateSettings {
  std::string balls, mesh;
  importers::ImportOptions import;
  double max_error = 0;  // 0: the tolerance recorded in a ballmesh glTF, else 1e-3 diagonal
  bool json = false;
  int threads = 0;       // 0: all cores, 1: this thread only
  // BALLS is a rig and MESH a skinned glTF: pose both at every key time of every animation
  // and `samples` times between keys, and validate each frame (a report: the exit code is
  // kExitInvalid only when fail_above > 0 and a frame deviates more).
  bool animations = false;
  int samples = 3;
  double fail_above = 0;
};
// `ballmesh validate`: exits kExitInvalid when the mesh fails.
int validate(const ValidateSettings& settings, std::ostream& out, std::ostream& err);

struct InfoSettings {
  std::string balls;
  importers::ImportOptions import;
  bool json = false;
};
// `ballmesh info`: count, bounds, radii and the union's topology.
int info(const InfoSettings& settings, std::ostream& out, std::ostream& err);

}  // namespace ballmesh::cli

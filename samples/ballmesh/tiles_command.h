// SPDX-License-Identifier: GPL-3.0-or-later
// `ballmesh tiles plan | build | join | slurm`: the out-of-core tiled build (ballmesh/tiles.h)
// as commands, one process per tile.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>

#include <ballmesh/build.h>
#include <ballmesh/exporters/gltf.h>
#include <ballmesh/importers/import.h>

namespace ballmesh::cli {

struct TilesPlanSettings {
  std::string input;  // any ball file the importers read
  importers::ImportOptions import;
  std::string plan;   // the folder written
  BuildOptions build;             // mode and tolerance; build.tiles is the tile count, or
  std::uint32_t tile_balls = 0;   // this many balls per tile (owned), rounded up to a count
  std::uint64_t memory_mib = 1024;  // the plan's memory: balls that need more stream
  bool stream = false;              // stream the balls to the plan even when they would fit
  int threads = 0;
  bool json = false, quiet = false;
};
int tiles_plan(const TilesPlanSettings& settings, std::ostream& out, std::ostream& err);

struct TilesBuildSettings {
  std::string plan;
  std::int64_t tile = -1;  // -1: every tile, one after the other, in this process
  int threads = 0;
  bool json = false, quiet = false;
};
int tiles_build(const TilesBuildSettings& settings, std::ostream& out, std::ostream& err);

struct TilesJoinSettings {
  std::string plan;
  std::string output;  // .ply, .obj: the whole mesh; .glb, .gltf: a node per tile; .json: a 3D Tiles tileset
  exporters::GltfOptions gltf;
  bool single_mesh = false;  // .glb, .gltf: one mesh and node, the bytes `convert` writes
  bool ascii_ply = false;
  bool validate = false;  // the Embree validator on the joined mesh; exit 5 when it fails
  double max_error = 0;   // 0: the plan's tolerance (paper: 1e-3 of the diagonal)
  int threads = 0;
  bool json = false, quiet = false;
};
int tiles_join(const TilesJoinSettings& settings, std::ostream& out, std::ostream& err);

struct TilesSlurmSettings {
  std::string plan;
  std::string script;      // where the job script goes (default PLAN/tiles.sbatch)
  std::string output;      // what the join writes (default PLAN/mesh.ply)
  std::string ballmesh;    // the ballmesh executable the jobs run (default: this one)
  std::string partition;   // empty: the cluster's default
  std::string time = "01:00:00";  // per array task
  int cpus = 2;            // per array task (its build's threads)
  std::uint32_t max_parallel = 0;  // array throttle (%N); 0: none
  bool quiet = false;
};
int tiles_slurm(const TilesSlurmSettings& settings, std::ostream& out, std::ostream& err);

}  // namespace ballmesh::cli

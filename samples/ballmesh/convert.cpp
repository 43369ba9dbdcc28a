// SPDX-License-Identifier: GPL-3.0-or-later
// The ballmesh tool's commands: convert (one file or a folder), validate, render, info.
#include "convert.h"

#include "animation_check.h"
#include "cli_text.h"

#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <ostream>
#include <sstream>
#include <thread>
#include <vector>

#include <ballmesh/enclose.h>
#include <ballmesh/exporters/ball_colliders.h>
#include <ballmesh/exporters/file.h>
#include <ballmesh/exporters/obj.h>
#include <ballmesh/exporters/ply.h>
#include <ballmesh/exporters/png.h>
#include <ballmesh/exporters/skinned_gltf.h>
#include <ballmesh/exporters/xyzr.h>
#include <ballmesh/importers/mesh_import.h>
#include <ballmesh/importers/rig.h>
#include <ballmesh/mesh_topology.h>
#include <ballmesh/parallel.h>
#include <ballmesh/render.h>
#include <ballmesh/simplify.h>
#include <ballmesh/surface.h>
#include <ballmesh/validate.h>

namespace ballmesh::cli {
namespace {

bool is_directory(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

// A one-line progress bar on stderr (only used when stderr is a terminal).
bool progress_bar(void*, const char* stage, double fraction) {
  std::fprintf(stderr, "\r%-14s [%-30s] %3d%%", stage, std::string(std::size_t(fraction * 30), '#').c_str(),
               int(fraction * 100));
  std::fflush(stderr);
  return true;
}

// --up and --scale on one point (x, y, z); a ball's radius is scaled by the caller.
void place(double* v, const ConvertSettings& s) {
  if (s.up == "z") {  // Z-up to glTF's Y-up: (x, y, z) -> (x, z, -y)
    const double y = v[1];
    v[1] = v[2];
    v[2] = -y;
  }
  for (int k = 0; k < 3; ++k) v[k] *= s.scale;
}

// What a surface input was, and how close the mesh came back to it.
struct SurfaceResult {
  std::size_t points = 0, triangles = 0;
  importers::SurfaceBallReport balls;
  Mesh mesh;  // the input surface placed like the balls, when it has triangles
  bool measured = false;
  SurfaceDistanceReport distance;
};

// Reads the balls (or makes them from a surface) and applies --up and --scale. `rig`, when
// given, receives the balls' skeleton (empty when they have none).
int load(const std::string& input, const ConvertSettings& s, Balls& balls, importers::ImportReport& report,
         SurfaceResult& surface, std::ostream& err, importers::Rig* rig = nullptr) {
  if (s.from_surface) {
    importers::SurfaceInput in;
    if (Status st = importers::import_surface_file(input, in); !st.ok()) {
      err << "ballmesh: error: " << st.message << "\n";
      return kExitInput;
    }
    surface.points = in.positions.size() / 3;
    surface.triangles = in.triangles.size() / 3;
    ContextHooks hooks;
    TbbParallel parallel{s.threads};
    use_tbb(hooks, parallel);
    Context context(hooks);
    if (Status st = importers::surface_balls(context, in, s.surface, balls, &surface.balls); !st.ok()) {
      err << "ballmesh: error: " << input << ": balls of the surface: " << st.message << "\n";
      return kExitInput;
    }
    const importers::SurfaceBallReport& sb = surface.balls;
    report.balls = balls.size();
    // Required after adaptive sampling or --expect-genus; one round asked for (--fixed-samples,
    // another inside test) is reported and kept.
    const bool required = sb.adaptive || s.surface.expect_genus >= 0;
    if (!sb.converged && (required || (sb.has_target && !s.quiet))) {
      err << "ballmesh: " << (required ? "error: " : "warning: ") << input << ": the union of " << sb.balls << " balls ("
          << sb.samples << " samples) does not keep the surface:\n";
      for (const std::string& d : sb.differences) err << "  " << d << "\n";
      for (const std::string& note : sb.notes) err << "  (" << note << ")\n";
      if (required) return kExitBuild;
    }
    if (!in.triangles.empty()) {
      surface.mesh.positions = std::move(in.positions);
      surface.mesh.triangles = std::move(in.triangles);
      for (std::size_t i = 0; i < surface.mesh.vertex_count(); ++i) place(&surface.mesh.positions[3 * i], s);
    }
  } else if (Status st = rig ? importers::import_rigged_balls_file(input, s.import, balls, *rig, &report)
                             : importers::import_balls_file(input, s.import, balls, &report);
             !st.ok()) {
    err << "ballmesh: error: " << st.message << "\n";
    return kExitInput;
  }
  if (rig && !rig->empty() && (s.up != "y" || s.scale != 1)) {
    err << "ballmesh: error: " << input << ": --up and --scale would move the balls off their skeleton: "
        << "convert the rig in its own frame, or add --static for the bind-pose mesh\n";
    return kExitUsage;
  }
  for (std::size_t i = 0; i < balls.size(); ++i) {
    place(&balls.xyzr[4 * i], s);
    balls.xyzr[4 * i + 3] *= s.scale;
  }
  return kExitOk;
}

struct Result {
  int code = kExitOk;
  importers::ImportReport report;
  BuildStats stats;
  std::size_t vertices = 0, triangles = 0;
  exporters::GltfReport gltf;
  bool validated = false;
  ValidationReport validation;
  SurfaceResult surface;
  bool skinned = false;
  std::size_t joints = 0, animations = 0;
  SkinWeightStats weights;
  double enclose_margin = 0;  // --enclose: how much the radii grew
  EnclosureReport enclosure;
  // --lod: per level, what it was built at and what came of it.
  struct Level {
    std::string spec;          // "paper" or the relative tolerance as given
    double tolerance = 0;      // absolute, 0 in paper mode
    double grown = 0;          // --lod-close: how much the balls grew
    std::size_t built_triangles = 0;  // before simplification (0: not simplified)
    std::string note;                 // why a level meant to be simplified is not
    double error_bound = 0;    // tolerance + grown (paper: the measured error), before encoding
    std::size_t triangles = 0, bytes = 0;
    double position_error_bound = 0;
    double mesh_to_union = 0, union_to_mesh = 0;  // measured against the input's union
    std::uint32_t shells = 0, genus = 0;
    std::string file;          // --lod-files
  };
  std::vector<Level> levels;
  std::vector<double> screen_coverage;
};

// A --lod entry: "paper" or a relative tolerance in (0, 1).
bool parse_lod(const std::string& spec, BuildOptions& b) {
  if (spec == "paper") {
    b.mode = MeshMode::Paper;
    return true;
  }
  char* end = nullptr;
  const double v = std::strtod(spec.c_str(), &end);
  if (end == spec.c_str() || *end != '\0' || !(v > 0 && v < 1)) return false;
  b.mode = MeshMode::Tolerance;
  b.tolerance = 0;
  b.relative_tolerance = v;
  return true;
}

// Removes the mesh's inner shells (those enclosing negative volume: voids), which no one sees
// from outside; returns how many. Growing balls for a far level seals pockets into new voids.
std::size_t drop_inner_shells(Mesh& m) {
  const std::size_t nv = m.vertex_count(), nt = m.triangle_count();
  const MeshTopologyReport topology = analyze_mesh_topology(m);
  if (topology.triangle_shell.size() != nt) return 0;  // out of memory: keep the mesh
  auto inner = [&](std::size_t t) {
    const std::uint32_t shell = topology.triangle_shell[t];
    return shell != UINT32_MAX && topology.shell_volumes[shell] < 0;
  };
  std::size_t dropped = 0;
  for (const double v : topology.shell_volumes) dropped += v < 0;
  if (dropped == 0) return 0;
  Mesh kept;
  std::vector<std::uint32_t> index(nv, Mesh::no_ball);
  const bool per_vertex = m.vertex_balls.size() == 3 * nv, per_triangle = m.triangle_ball.size() == nt;
  for (std::size_t t = 0; t < nt; ++t) {
    if (inner(t)) continue;
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = m.triangles[3 * t + std::size_t(k)];
      if (index[v] == Mesh::no_ball) {
        index[v] = std::uint32_t(kept.vertex_count());
        kept.positions.insert(kept.positions.end(), &m.positions[3 * v], &m.positions[3 * v] + 3);
        if (per_vertex) kept.vertex_balls.insert(kept.vertex_balls.end(), &m.vertex_balls[3 * v], &m.vertex_balls[3 * v] + 3);
      }
      kept.triangles.push_back(index[v]);
    }
    if (per_triangle) kept.triangle_ball.push_back(m.triangle_ball[t]);
  }
  m = std::move(kept);
  return dropped;
}

// A simplified level starts from the mesh at its tolerance over this (more vertices on the
// union to keep from than its own mesh has; 2 rather than 4: 1 to 3% more triangles on
// ubiquitin, a quarter less time).
constexpr double kSimplifyFrom = 2;

// Builds level `spec` of `balls` (grown by `grow` when > 0, its voids then dropped), measures
// it against the input's union and fills `level`; the mesh goes to `mesh`. With `built` (the
// first level, which the conversion built already), that mesh and its stats are taken as they
// are. With `simplify` (tolerance levels), the level is the mesh at half its tolerance
// simplified against the union down to it; should that fail, the validator find it outside
// its bound, or it not have fewer triangles, the level is the mesh at its tolerance and
// `level.note` says why.
Status build_level(Context& context, const Balls& balls, const std::string& spec, double grow, bool simplify,
                   Mesh& mesh, Result::Level& level, Balls& grown, const Mesh* built = nullptr,
                   const BuildStats* built_stats = nullptr) {
  BuildOptions b;
  if (!parse_lod(spec, b)) return {StatusCode::InvalidArgument, "--lod: '" + spec + "' is neither paper nor a relative tolerance in (0, 1)"};
  const BallsView view = built || grow <= 0 ? balls.view()
                         : grow_balls(balls.view(), grow, grown).ok() ? grown.view()
                                                                      : BallsView{};
  if (view.count == 0) return {StatusCode::InvalidArgument, "--lod-close: cannot grow the balls"};
  simplify = simplify && !built && b.mode == MeshMode::Tolerance;
  BuildStats stats;
  if (built && built_stats) {
    mesh = *built;
    stats = *built_stats;
  } else {
    if (Status st = build_mesh(context, view, b, mesh, &stats); !st.ok()) return st;
    if (grow > 0) drop_inner_shells(mesh);
  }
  ValidationOptions vo;
  vo.max_error = stats.tolerance_used > 0 ? stats.tolerance_used + grow : 1e-3 * stats.diagonal;
  ValidationReport v;
  level.built_triangles = 0;
  if (simplify) {
    // The mesh at half the tolerance simplified down to it, kept when the validator finds it
    // within the bound (a grown level on the mesh's side only, see error_bound below) and it
    // has fewer triangles than the mesh at the tolerance.
    BuildOptions half = b;
    half.relative_tolerance /= kSimplifyFrom;
    Mesh finer, simplified;
    if (Status st = build_mesh(context, view, half, finer); !st.ok()) return st;
    if (grow > 0) drop_inner_shells(finer);
    SimplifyOptions so;
    so.max_error = stats.tolerance_used;
    const Status st = simplify_within_union(context, view, finer, so, simplified);
    if (st.code == StatusCode::Cancelled || st.code == StatusCode::OutOfMemory) return st;
    if (!st.ok()) {
      level.note = "not simplified (" + st.message + ")";
    } else if (simplified.triangle_count() >= mesh.triangle_count()) {
      level.note = "not simplified (no fewer triangles than the mesh at its tolerance)";
    } else {
      if (Status vs = validate_mesh(context, balls.view(), simplified, vo, v); !vs.ok()) return vs;
      if (grow > 0 ? v.mesh_to_union_max <= vo.max_error : v.passed) {
        level.built_triangles = finer.triangle_count();
        mesh = std::move(simplified);
      } else {
        level.note = "not simplified (the simplified mesh failed validation: " + v.failures + ")";
      }
    }
  }
  if (level.built_triangles == 0)
    if (Status st = validate_mesh(context, balls.view(), mesh, vo, v); !st.ok()) return st;
  level.spec = spec;
  level.tolerance = stats.tolerance_used;
  level.grown = grow;
  level.triangles = mesh.triangle_count();
  level.mesh_to_union = v.mesh_to_union_max;
  level.union_to_mesh = v.union_to_mesh_max;
  level.shells = v.mesh_shells;
  level.genus = v.mesh_genus;
  // Grown levels bound the mesh's side only: what they close (tunnels, voids, the pockets
  // between balls) is inside, where union -> mesh distances are not seen from outside.
  level.error_bound = stats.tolerance_used > 0 ? stats.tolerance_used + grow
                      : grow > 0              ? v.mesh_to_union_max
                                              : std::max(v.mesh_to_union_max, v.union_to_mesh_max);
  return Status::success();
}

// One conversion; messages go to `err`.
Result convert_one(const std::string& input, const std::string& output, const ConvertSettings& s,
                   std::ostream& err) {
  Result r;
  const std::string out_ext = lower_extension(output);
  Balls balls;
  importers::Rig rig;
  const bool may_skin = !s.static_mesh && !s.from_surface && (out_ext == "glb" || out_ext == "gltf");
  if ((r.code = load(input, s, balls, r.report, r.surface, err, may_skin ? &rig : nullptr))) return r;
  r.skinned = !rig.empty();
  if (s.keep_colliders && !r.skinned) {
    err << "ballmesh: error: " << input << ": --keep-colliders writes the balls on their joints; these balls have "
        << (may_skin ? "no skeleton" : "none in this output (it takes a skinned .glb or .gltf)") << "\n";
    r.code = kExitUsage;
    return r;
  }
  if (!s.balls_out.empty()) {
    const std::string balls_ext = lower_extension(s.balls_out);
    if (Status st = balls_ext == "glb" || balls_ext == "gltf" ? exporters::write_ball_colliders_gltf(s.balls_out, balls.view())
                                                             : exporters::write_xyzr(s.balls_out, balls.view());
        !st.ok()) {
      err << "ballmesh: error: " << st.message << "\n";
      r.code = kExitOutput;
      return r;
    }
  }
  ContextHooks hooks;
  if (s.progress) hooks.progress = progress_bar;
  TbbParallel parallel{s.threads};
  use_tbb(hooks, parallel);
  Context context(hooks);
  Mesh mesh;
  // --enclose: the mesh of the balls grown by twice the tolerance, at that tolerance.
  BuildOptions build = s.build;
  if (!s.lod.empty()) {
    if (r.skinned || s.enclose || !(out_ext == "glb" || out_ext == "gltf")) {
      err << "ballmesh: error: " << input << ": --lod writes static glTF (not with a rig, --enclose or a ."
          << out_ext << " output)\n";
      r.code = kExitUsage;
      return r;
    }
    for (std::size_t i = s.lod.size(); i-- > 0;) {
      BuildOptions level = s.build;
      if (!parse_lod(s.lod[i], level)) {
        err << "ballmesh: error: --lod: '" << s.lod[i] << "' is neither paper nor a relative tolerance in (0, 1)\n";
        r.code = kExitUsage;
        return r;
      }
      if (i == 0) build = level;
    }
  }
  Balls grown;
  if (s.enclose) {
    if (r.skinned || s.build.mode == MeshMode::Paper) {
      err << "ballmesh: error: " << input << ": --enclose takes static balls in tolerance mode (" 
          << (r.skinned ? "these are on a skeleton: add --static" : "not --paper") << ")\n";
      r.code = kExitUsage;
      return r;
    }
    double tolerance = s.build.tolerance;
    if (tolerance <= 0) {
      double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
      for (std::size_t i = 0; i < balls.size(); ++i)
        for (int k = 0; k < 3; ++k) {
          lo[k] = std::min(lo[k], balls.xyzr[4 * i + k] - balls.xyzr[4 * i + 3]);
          hi[k] = std::max(hi[k], balls.xyzr[4 * i + k] + balls.xyzr[4 * i + 3]);
        }
      tolerance = s.build.relative_tolerance * std::hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
    }
    r.enclose_margin = 2 * tolerance;
    if (Status st = grow_balls(balls.view(), r.enclose_margin, grown); !st.ok()) {
      err << "ballmesh: error: " << input << ": " << st.message << "\n";
      r.code = kExitInput;
      return r;
    }
    build.tolerance = tolerance;
  }
  const BallsView meshed = s.enclose ? grown.view() : balls.view();
  if (Status st = build_mesh(context, meshed, build, mesh, &r.stats); !st.ok()) {
    if (s.progress) std::fprintf(stderr, "\n");
    err << "ballmesh: error: " << input << ": " << st.message << "\n";
    r.code = kExitBuild;
    return r;
  }
  r.vertices = mesh.vertex_count();
  r.triangles = mesh.triangle_count();
  if (s.validate) {
    ValidationOptions vo;
    vo.max_error = s.max_error > 0 ? s.max_error
                   : r.stats.tolerance_used > 0 ? r.stats.tolerance_used
                                                : 1e-3 * r.stats.diagonal;
    if (Status st = validate_mesh(context, meshed, mesh, vo, r.validation); !st.ok()) {
      err << "ballmesh: error: " << input << ": validation: " << st.message << "\n";
      r.code = kExitBuild;
      return r;
    }
    r.validated = true;
    if (r.surface.mesh.triangle_count()) {
      if (Status st = surface_distance(context, mesh, r.surface.mesh, SurfaceDistanceOptions{}, r.surface.distance); !st.ok()) {
        err << "ballmesh: error: " << input << ": distance to the surface: " << st.message << "\n";
        r.code = kExitBuild;
        return r;
      }
      r.surface.measured = true;
    }
  }
  if (s.progress) std::fprintf(stderr, "\n");
  Status saved;
  if (out_ext == "glb" || out_ext == "gltf") {
    exporters::GltfOptions g = s.gltf;
    g.binary = out_ext == "glb";
    g.ball_count = r.stats.balls;
    g.mode = s.build.mode == MeshMode::Paper ? "paper" : "tolerance";
    g.tolerance = r.stats.tolerance_used;
    if (r.validated) g.measured_error = r.validation.deviation_max;
    // Compression may add at most a tenth of the mesh tolerance (paper mode: 1e-4 of the
    // diagonal) unless asked otherwise.
    if (g.max_position_error == 0)
      g.max_position_error = r.stats.tolerance_used > 0 ? 0.1 * r.stats.tolerance_used : 1e-4 * r.stats.diagonal;
    if (r.skinned) {
      SkinWeights weights;
      if (Status st = compute_skin_weights(context, balls.view(), mesh, s.skin, weights, &r.weights); !st.ok()) {
        err << "ballmesh: error: " << input << ": skin weights: " << st.message << "\n";
        r.code = kExitBuild;
        return r;
      }
      r.joints = rig.joints.size();
      r.animations = rig.animations.size();
      saved = exporters::write_skinned_gltf(output, mesh, balls.view(), weights, rig, g, s.keep_colliders, &r.gltf);
    } else if (s.lod.size() > 1 || s.lod_files) {
      // Level 0 is the mesh built above; the coarser levels are built here.
      std::vector<Mesh> meshes(s.lod.size());
      std::vector<Balls> grown_balls(s.lod.size());
      r.levels.assign(s.lod.size(), Result::Level{});
      for (std::size_t i = 0; i < s.lod.size(); ++i) {
        Mesh level_mesh;
        if (Status st = build_level(context, balls, s.lod[i], i == 0 ? 0 : s.lod_close, i > 0 && s.lod_simplify,
                                    level_mesh, r.levels[i],
                                    grown_balls[i], i == 0 ? &mesh : nullptr, i == 0 ? &r.stats : nullptr);
            !st.ok()) {
          err << "ballmesh: error: " << input << ": LOD " << i << " (" << s.lod[i] << "): " << st.message << "\n";
          r.code = kExitBuild;
          return r;
        }
        meshes[i] = std::move(level_mesh);
      }
      std::vector<exporters::GltfLevel> levels;
      for (std::size_t i = 0; i < s.lod.size(); ++i)
        // Each level's encoding may add a tenth of its own error (unless asked otherwise).
        levels.push_back({&meshes[i], grown_balls[i].size() ? grown_balls[i].view() : balls.view(), r.levels[i].error_bound,
                          s.gltf.max_position_error > 0 ? s.gltf.max_position_error : 0.1 * r.levels[i].error_bound});
      if (s.lod_files) {
        const auto dot = output.find_last_of('.');
        for (std::size_t i = 0; i < levels.size() && saved.ok(); ++i) {
          r.levels[i].file = output.substr(0, dot) + "-lod" + std::to_string(i) + output.substr(dot);
          exporters::GltfReport lr;
          exporters::GltfOptions lg = g;
          lg.tolerance = r.levels[i].tolerance;
          lg.mode = r.levels[i].tolerance > 0 ? "tolerance" : "paper";
          lg.max_position_error = levels[i].max_position_error;
          saved = exporters::write_gltf(r.levels[i].file, meshes[i], levels[i].balls, lg, &lr);
          r.levels[i].bytes = lr.bytes;
          r.levels[i].position_error_bound = lr.position_error_bound;
          if (i == 0) r.gltf = lr;
        }
      } else {
        exporters::GltfLodReport lod_report;
        saved = exporters::write_gltf_lods(output, levels, g, &lod_report);
        for (std::size_t i = 0; i < lod_report.levels.size(); ++i) {
          r.levels[i].bytes = lod_report.levels[i].bytes;
          r.levels[i].position_error_bound = lod_report.levels[i].position_error_bound;
        }
        if (!lod_report.levels.empty()) r.gltf = lod_report.levels[0];
        r.gltf.bytes = lod_report.bytes;
        r.screen_coverage = lod_report.screen_coverage;
      }
    } else {
      saved = exporters::write_gltf(output, mesh, meshed, g, &r.gltf);
    }
  } else if (out_ext == "obj") {
    saved = exporters::write_obj(output, mesh);
  } else {
    saved = exporters::write_ply(output, mesh, exporters::PlyOptions{!s.ascii_ply});
  }
  if (!saved.ok()) {
    err << "ballmesh: error: " << saved.message << "\n";
    r.code = kExitOutput;
    return r;
  }
  if (s.enclose) {
    // The mesh as written (an encoding moves vertices by up to its bound) must contain the
    // union and keep within the margin of it.
    Mesh stored = mesh;
    if (r.gltf.bytes)
      if (Status st = importers::import_mesh_file(output, stored); !st.ok()) {
        err << "ballmesh: error: " << output << ": reading it back: " << st.message << "\n";
        r.code = kExitOutput;
        return r;
      }
    EnclosureOptions eo;
    eo.max_gap = r.enclose_margin + r.gltf.position_error_bound;
    if (Status st = check_enclosure(context, balls.view(), stored, eo, r.enclosure); !st.ok()) {
      err << "ballmesh: error: " << input << ": enclosure check: " << st.message << "\n";
      r.code = kExitBuild;
      return r;
    }
    if (!r.enclosure.passed) {
      err << "ballmesh: error: " << input << ": the mesh does not enclose the balls: " << r.enclosure.failures << "\n";
      r.code = kExitInvalid;
      return r;
    }
  }
  if (r.validated && !r.validation.passed) {
    err << "ballmesh: error: " << input << ": the mesh fails validation: " << r.validation.failures << "\n";
    r.code = kExitInvalid;
  }
  return r;
}

// For people: four significant digits.
std::string brief(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g", v);
  return buffer;
}

std::string topology_words(const Topology& t) {
  return std::to_string(t.components) + "/" + std::to_string(t.tunnels) + "/" + std::to_string(t.voids) +
         " (components/tunnels/voids)";
}

std::string topology_json(const Topology& t) {
  return "{\"components\": " + std::to_string(t.components) + ", \"tunnels\": " + std::to_string(t.tunnels) +
         ", \"voids\": " + std::to_string(t.voids) + "}";
}

std::string surface_balls_json(const importers::SurfaceBallReport& sb) {
  std::string o = "{\"adaptive\": " + std::string(sb.adaptive ? "true" : "false") + ", \"rounds\": [";
  for (std::size_t k = 0; k < sb.rounds.size(); ++k) {
    const importers::SurfaceBallRound& rd = sb.rounds[k];
    o += (k ? ", " : "") + std::string("{\"samples\": ") + std::to_string(rd.samples) + ", \"balls\": " +
         std::to_string(rd.balls) + ", \"topology\": " + topology_json(rd.topology) + ", \"distance\": " + num(rd.distance) +
         ", \"added\": " + std::to_string(rd.added) + ", \"stray\": " + std::to_string(rd.stray) +
         ", \"touching\": " + std::to_string(rd.touching) + ", \"void_fills\": " + std::to_string(rd.void_fills) + ", \"seconds\": " +
         num(rd.seconds) + "}";
  }
  o += "], \"samples\": " + std::to_string(sb.samples) + ", \"polar_balls\": " + std::to_string(sb.polar_balls) +
       ", \"clipped_balls\": " + std::to_string(sb.clipped_balls) + ", \"pruned_balls\": " + std::to_string(sb.pruned_balls) +
       ", \"stray_balls\": " + std::to_string(sb.stray_balls) + ", \"touching_balls\": " + std::to_string(sb.touching_balls) +
       ", \"void_balls\": " + std::to_string(sb.void_balls) +
       ", \"balls\": " + std::to_string(sb.balls) + ", \"cover_balls\": " + std::to_string(sb.cover_balls) +
       ", \"bridging_balls\": " + std::to_string(sb.bridging_balls) + ", \"added_back_balls\": " +
       std::to_string(sb.added_back_balls);
  o += ", \"surface_topology\": " + (sb.has_target ? topology_json(sb.surface_topology) : std::string("null")) +
       ", \"polar_topology\": " + topology_json(sb.polar_topology) + ", \"union_topology\": " + topology_json(sb.union_topology);
  o += ", \"tolerance\": " + num(sb.tolerance) + ", \"measure_tolerance\": " + num(sb.measure_tolerance) +
       ", \"surface_to_union\": " + num(sb.surface_to_union) + ", \"union_to_surface\": " + num(sb.union_to_surface) +
       ", \"polar_distance\": " + num(sb.polar_distance) + ", \"check_points\": " + std::to_string(sb.check_points) +
       ", \"check_vertices\": " + std::to_string(sb.check_vertices);
  o += ", \"topology_matches\": " + std::string(sb.topology_matches ? "true" : "false") + ", \"within_tolerance\": " +
       std::string(sb.within_tolerance ? "true" : "false") + ", \"converged\": " + std::string(sb.converged ? "true" : "false");
  o += ", \"differences\": [";
  for (std::size_t k = 0; k < sb.differences.size(); ++k) o += (k ? ", " : "") + json_string(sb.differences[k]);
  o += "], \"notes\": [";
  for (std::size_t k = 0; k < sb.notes.size(); ++k) o += (k ? ", " : "") + json_string(sb.notes[k]);
  o += "], \"seconds\": {\"sampling\": " + num(sb.seconds_sampling) + ", \"measuring\": " + num(sb.seconds_measure) +
       ", \"fewer_balls\": " + num(sb.seconds_simplify) + ", \"total\": " + num(sb.seconds_total) + "}}";
  return o;
}

std::string result_json(const std::string& input, const std::string& output, const Result& r) {
  std::string o = "{\"input\": " + json_string(input) + ", \"output\": " + json_string(output);
  o += ", \"exit_code\": " + std::to_string(r.code);
  if (r.surface.points) {
    const importers::SurfaceBallReport& sb = r.surface.balls;
    o += ", \"format\": \"surface\", \"surface_points\": " + std::to_string(r.surface.points) +
         ", \"surface_triangles\": " + std::to_string(r.surface.triangles) + ", \"samples\": " +
         std::to_string(sb.samples) + ", \"inside_test\": " + json_string(importers::inside_test_name(sb.polar.inside)) +
         ", \"dropped_small_balls\": " + std::to_string(sb.polar.dropped_small) + ", \"surface_balls\": " +
         surface_balls_json(sb);
    if (r.surface.measured)
      o += ", \"surface_distance\": {\"mesh_to_surface_max\": " + num(r.surface.distance.a_to_b_max) +
           ", \"mesh_to_surface_mean\": " + num(r.surface.distance.a_to_b_mean) + ", \"surface_to_mesh_max\": " +
           num(r.surface.distance.b_to_a_max) + ", \"surface_to_mesh_mean\": " + num(r.surface.distance.b_to_a_mean) + "}";
  } else {
    o += ", \"format\": " + json_string(importers::format_name(r.report.format));
  }
  o += ", \"balls\": " + std::to_string(r.report.balls) + ", \"skipped\": " + std::to_string(r.report.skipped);
  o += ", \"hidden_balls\": " + std::to_string(r.stats.hidden_balls);
  // Voids too small to mesh without slivers, filled (BuildStats::filled_voids), with their boxes.
  o += ", \"filled_voids\": " + std::to_string(r.stats.filled_voids) + ", \"filled_void_boxes\": [";
  for (std::size_t k = 0; k < r.stats.filled_void_boxes.size(); ++k)
    o += (k ? (k % 6 ? ", " : "], [") : "[") + num(r.stats.filled_void_boxes[k]);
  o += r.stats.filled_void_boxes.empty() ? "]" : "]]";
  o += ", \"components\": " + std::to_string(r.stats.topology.components) + ", \"tunnels\": " +
       std::to_string(r.stats.topology.tunnels) + ", \"voids\": " + std::to_string(r.stats.topology.voids);
  o += ", \"patches\": " + std::to_string(r.stats.patches) + ", \"vertices\": " + std::to_string(r.vertices) +
       ", \"triangles\": " + std::to_string(r.triangles);
  o += ", \"tolerance\": " + num(r.stats.tolerance_used) + ", \"seconds\": " + num(r.stats.seconds_total);
  o += ", \"tiles\": " + std::to_string(r.stats.tiles);
  if (r.skinned)
    o += ", \"skin\": {\"joints\": " + std::to_string(r.joints) + ", \"animations\": " + std::to_string(r.animations) +
         ", \"blended_vertices\": " + std::to_string(r.weights.blended_vertices) + ", \"truncated_vertices\": " +
         std::to_string(r.weights.truncated_vertices) + ", \"seconds\": " + num(r.weights.seconds) + "}";
  if (r.gltf.bytes) o += ", \"bytes\": " + std::to_string(r.gltf.bytes) + ", \"position_error_bound\": " + num(r.gltf.position_error_bound);
  if (r.gltf.bytes) {
    auto stats = [&](const exporters::RenderOrderStats& x) {
      return "{\"acmr\": " + num(x.acmr) + ", \"atvr\": " + num(x.atvr) + ", \"overfetch\": " + num(x.overfetch) +
             ", \"overdraw\": " + num(x.overdraw) + "}";
    };
    const exporters::RenderOrderReport& ord = r.gltf.order;
    o += ", \"render_order\": {\"optimized\": " + std::string(ord.optimized ? "true" : "false") +
         ", \"overdraw_pass\": " + std::string(ord.overdraw_order ? "true" : "false") +
         ", \"strip_order\": " + std::string(ord.strip_order ? "true" : "false") + ", \"before\": " +
         stats(ord.before) + ", \"after\": " + stats(ord.after) + "}";
  }
  if (r.validated) o += ", \"validation\": " + validation_report_json(r.validation);
  if (!r.levels.empty()) {
    o += ", \"lod\": [";
    for (std::size_t i = 0; i < r.levels.size(); ++i) {
      const Result::Level& l = r.levels[i];
      o += std::string(i ? ", " : "") + "{\"level\": " + std::to_string(i) + ", \"spec\": \"" + l.spec +
           "\", \"tolerance\": " + num(l.tolerance) + ", \"grown\": " + num(l.grown) + ", \"error_bound\": " +
           num(l.error_bound) + ", \"position_error_bound\": " + num(l.position_error_bound) + ", \"triangles\": " +
           std::to_string(l.triangles) + ", \"simplified_from\": " + std::to_string(l.built_triangles) +
           ", \"bytes\": " + std::to_string(l.bytes) + ", \"mesh_to_union\": " +
           num(l.mesh_to_union) + ", \"union_to_mesh\": " + num(l.union_to_mesh) + ", \"shells\": " +
           std::to_string(l.shells) + ", \"genus\": " + std::to_string(l.genus) +
           (i < r.screen_coverage.size() ? ", \"screen_coverage\": " + num(r.screen_coverage[i]) : std::string()) +
           (l.file.empty() ? std::string() : ", \"file\": " + json_string(l.file)) +
           (l.note.empty() ? std::string() : ", \"note\": " + json_string(l.note)) + "}";
    }
    o += "]";
  }
  if (r.enclose_margin > 0)
    o += ", \"enclosure\": {\"margin\": " + num(r.enclose_margin) + ", \"gap_min\": " + num(r.enclosure.gap_min) +
         ", \"gap_max\": " + num(r.enclosure.gap_max) + ", \"mesh_points\": " + std::to_string(r.enclosure.mesh_points) +
         ", \"union_points\": " + std::to_string(r.enclosure.union_points) + ", \"union_points_outside\": " +
         std::to_string(r.enclosure.union_points_outside) + ", \"passed\": " + (r.enclosure.passed ? "true" : "false") + "}";
  return o + "}";
}

void print_human(const Result& r, const std::string& output, const ConvertSettings& s, std::ostream& out) {
  if (r.surface.points) {
    const importers::SurfaceBallReport& sb = r.surface.balls;
    const importers::PolarBallReport& p = sb.polar;
    out << "input:      surface, " << r.surface.points << " points"
        << (r.surface.triangles ? ", " + std::to_string(r.surface.triangles) + " triangles" : std::string()) << "\n"
        << "polar:      " << sb.samples << " samples in " << sb.rounds.size() << (sb.rounds.size() == 1 ? " round" : " rounds")
        << (sb.adaptive ? " (adaptive)" : "") << ", " << sb.polar_balls << " inner polar balls (inside test: "
        << importers::inside_test_name(p.inside) << (p.dropped_small ? ", " + std::to_string(p.dropped_small) + " small dropped" : std::string())
        << (sb.clipped_balls ? ", " + std::to_string(sb.clipped_balls) + " shrunk to the surface" : std::string())
        << (sb.pruned_balls ? ", " + std::to_string(sb.pruned_balls) + " near duplicates left out" : std::string())
        << (sb.stray_balls ? ", " + std::to_string(sb.stray_balls) + " in stray pieces left out" : std::string())
        << (sb.touching_balls ? ", " + std::to_string(sb.touching_balls) + " touching the surface where none reaches" : std::string())
        << (sb.void_balls ? ", " + std::to_string(sb.void_balls) + " over voids" : std::string()) << ")\n";
    if (sb.balls != sb.polar_balls)
      out << "fewer:      " << sb.polar_balls << " -> " << sb.balls << " balls (cover " << sb.cover_balls << ", bridges "
          << sb.bridging_balls << ", added back " << sb.added_back_balls << ")\n";
    out << "topology:   union " << topology_words(sb.union_topology);
    if (sb.has_target) out << (sb.topology_matches ? ", as the surface" : ", the surface " + topology_words(sb.surface_topology));
    else out << " (the surface's is unknown: --expect-genus sets one)";
    out << "\ndistance:   surface to union " << brief(sb.surface_to_union) << ", union to surface " << brief(sb.union_to_surface)
        << " (bound " << brief(sb.tolerance) << ", measured at " << sb.check_points << " surface points, "
        << sb.check_vertices << " surface vertices and every vertex of a union mesh within "
        << brief(sb.measure_tolerance) << ")\n"
        << "time:       sampling " << brief(sb.seconds_sampling) << " s, measuring " << brief(sb.seconds_measure) << " s"
        << (sb.seconds_simplify > 0 ? ", fewer balls " + brief(sb.seconds_simplify) + " s" : std::string()) << ", total "
        << brief(sb.seconds_total) << " s\n";
    for (const std::string& note : sb.notes) out << "            " << note << "\n";
  } else {
    out << "input:      " << importers::format_name(r.report.format) << ", " << r.report.balls << " balls";
    if (r.report.skipped) {
      out << ", " << r.report.skipped << " records skipped (";
      for (std::size_t k = 0; k < r.report.skip_reasons.size(); ++k)
        out << (k ? ", " : "") << r.report.skip_reasons[k].second << " " << r.report.skip_reasons[k].first;
      out << ")";
    }
    out << "\n";
  }
  for (const std::string& note : r.report.notes) out << "            " << note << "\n";
  out << "balls:      " << r.stats.balls << " (" << r.stats.hidden_balls << " hidden)\n"
      << "mode:       "
      << (s.build.mode == MeshMode::Paper ? std::string("paper") : "tolerance " + std::to_string(r.stats.tolerance_used))
      << "\n"
      << "topology:   " << r.stats.topology.components << " component(s), " << r.stats.topology.tunnels
      << " tunnel(s), " << r.stats.topology.voids << " void(s)"
      << (r.stats.filled_voids ? " of which " + std::to_string(r.stats.filled_voids) +
                                     " filled (below what the mesh resolves)"
                               : std::string())
      << "\n"
      << "patches:    " << r.stats.patches << "\n"
      << "vertices:   " << r.vertices << "\n"
      << "triangles:  " << r.triangles << "\n"
      << "build time: " << r.stats.seconds_total << " s\n";
  if (r.stats.tiles > 1)
    out << "tiles:      " << r.stats.tiles << " (" << r.stats.tile_reruns << " run again)\n";
  if (r.skinned)
    out << "skin:       " << r.joints << " joints, " << r.animations << " animation(s), " << r.weights.blended_vertices
        << " vertices blended" << (r.weights.truncated_vertices ? ", " + std::to_string(r.weights.truncated_vertices) +
                                                                     " cut to four joints" : std::string())
        << " (" << r.weights.seconds << " s)\n";
  if (r.gltf.bytes)
    out << "file bytes: " << r.gltf.bytes << " (" << r.gltf.vertices << " stored vertices, position error <= "
        << r.gltf.position_error_bound
        << (r.gltf.float_positions ? "; float32 positions: int16 cannot hold this mesh" : "") << ")\n";
  if (r.gltf.bytes && r.gltf.order.after.acmr > 0) {
    const exporters::RenderOrderReport& ord = r.gltf.order;
    out << "order:      ACMR " << ord.before.acmr << " -> " << ord.after.acmr << ", ATVR " << ord.before.atvr << " -> "
        << ord.after.atvr << " (cache of 16)"
        << (!ord.optimized      ? ", build order kept"
            : ord.strip_order   ? ", strip order for compression"
            : ord.overdraw_order ? ", overdraw pass kept"
                                 : "")
        << "\n";
  }
  for (std::size_t i = 0; i < r.levels.size(); ++i) {
    const Result::Level& l = r.levels[i];
    out << "LOD " << i << ":      " << l.spec << (l.grown > 0 ? " (balls grown by " + brief(l.grown) + ")" : std::string())
        << ", " << l.triangles << " triangles"
        << (l.built_triangles ? " (simplified from " + std::to_string(l.built_triangles) + ")" : std::string()) << ", "
        << l.bytes << " bytes, error bound " << brief(l.error_bound)
        << " + " << brief(l.position_error_bound) << ", measured " << brief(l.mesh_to_union) << " / "
        << brief(l.union_to_mesh) << " (mesh->union / union->mesh), " << l.shells << " shell(s), genus " << l.genus
        << (i < r.screen_coverage.size() ? ", until coverage " + brief(r.screen_coverage[i]) : std::string())
        << (l.file.empty() ? std::string() : " -> " + l.file) << (l.note.empty() ? "" : "; " + l.note) << "\n";
  }
  if (r.enclose_margin > 0)
    out << "enclosing:  every mesh point " << r.enclosure.gap_min << " to " << r.enclosure.gap_max
        << " outside the union (balls grown by " << r.enclose_margin << "), " << r.enclosure.union_points
        << " union points tested, " << r.enclosure.union_points_outside << " outside the mesh\n";
  if (r.validated)
    out << "validation: " << (r.validation.passed ? "passed" : "FAILED") << " (deviation max "
        << r.validation.deviation_max << ", p99 " << r.validation.deviation_p99 << ", threshold "
        << r.validation.threshold << ")\n";
  if (r.surface.measured)
    out << "surface:    distance to the input surface: mesh to surface max " << r.surface.distance.a_to_b_max << " (mean "
        << r.surface.distance.a_to_b_mean << "), surface to mesh max " << r.surface.distance.b_to_a_max << " (mean "
        << r.surface.distance.b_to_a_mean << ")\n";
  out << "wrote:      " << output << "\n";
}

int convert_folder(const ConvertSettings& s, std::ostream& out, std::ostream& err) {
  std::vector<std::string> files;
  if (DIR* d = opendir(s.input.c_str())) {
    while (dirent* e = readdir(d)) {
      const std::string name = e->d_name;
      if (name[0] == '.') continue;
      const std::string path = s.input + "/" + name;
      if (is_directory(path)) continue;
      // Only files whose format can be told.
      std::ifstream in(path, std::ios::binary);
      std::string head(4096, '\0');
      in.read(head.data(), std::streamsize(head.size()));
      head.resize(std::size_t(in.gcount()));
      if (s.from_surface) {
        const std::string ext = lower_extension(name);
        if (ext == "ply" || ext == "obj" || ext == "off" || ext == "xyz" || ext == "pts" || ext == "gltf" || ext == "glb")
          files.push_back(name);
      } else if (importers::detect_format(path, head) != importers::Format::Auto) {
        files.push_back(name);
      }
    }
    closedir(d);
  } else {
    err << "ballmesh: error: " << s.input << ": cannot read the folder\n";
    return kExitInput;
  }
  std::sort(files.begin(), files.end());
  if (!is_directory(s.output) && ::mkdir(s.output.c_str(), 0755) != 0) {
    err << "ballmesh: error: " << s.output << ": cannot create the output folder\n";
    return kExitOutput;
  }
  std::vector<Result> results(files.size());
  std::vector<std::string> messages(files.size());
  std::atomic<std::size_t> next{0};
  ConvertSettings each = s;
  each.progress = false;
  auto work = [&]() {
    for (std::size_t k; (k = next++) < files.size();) {
      const std::string stem = files[k].substr(0, files[k].find_last_of('.'));
      std::ostringstream e;
      results[k] = convert_one(s.input + "/" + files[k], s.output + "/" + stem + "." + s.output_format, each, e);
      messages[k] = e.str();
    }
  };
  std::vector<std::thread> pool;
  for (int j = 1; j < std::max(1, s.jobs); ++j) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  int failed = 0;
  if (s.json) out << "[";
  for (std::size_t k = 0; k < files.size(); ++k) {
    const std::string stem = files[k].substr(0, files[k].find_last_of('.'));
    const std::string output = s.output + "/" + stem + "." + s.output_format;
    err << messages[k];
    if (results[k].code) ++failed;
    if (s.json) out << (k ? ",\n " : "") << result_json(s.input + "/" + files[k], output, results[k]);
    else if (!s.quiet)
      out << (results[k].code ? "FAILED " : "ok     ") << files[k] << " -> " << output << " ("
          << results[k].triangles << " triangles)\n";
  }
  if (s.json) out << "]\n";
  else if (!s.quiet) out << files.size() - std::size_t(failed) << " converted, " << failed << " failed\n";
  return std::min(failed, 100);
}

}  // namespace

int convert(const ConvertSettings& s, std::ostream& out, std::ostream& err) {
  if (s.up != "y" && s.up != "z") {
    err << "ballmesh: error: --up must be y or z\n";
    return kExitUsage;
  }
  if (!(s.scale > 0) || !std::isfinite(s.scale)) {
    err << "ballmesh: error: --scale must be a finite value > 0\n";
    return kExitUsage;
  }
  if (is_directory(s.input)) {
    if (!s.balls_out.empty()) {
      err << "ballmesh: error: --balls-out takes one file: convert the folder's files one by one to keep their balls\n";
      return kExitUsage;
    }
    return convert_folder(s, out, err);
  }
  const std::string out_ext = lower_extension(s.output);
  if (out_ext != "glb" && out_ext != "gltf" && out_ext != "ply" && out_ext != "obj") {
    err << "ballmesh: error: " << s.output << ": unknown output format (use .glb, .gltf, .ply or .obj)\n";
    return kExitUsage;
  }
  if (const std::string e = lower_extension(s.balls_out); !s.balls_out.empty() && e != "xyzr" && e != "glb" && e != "gltf") {
    err << "ballmesh: error: " << s.balls_out << ": unknown ball format for --balls-out (use .xyzr, or .glb / .gltf for sphere colliders)\n";
    return kExitUsage;
  }
  ConvertSettings one = s;
  one.progress = s.progress && !s.quiet && ::isatty(2);
  const Result r = convert_one(s.input, s.output, one, err);
  // Balls from a surface that missed the topology or the bound fail the build, and what
  // differs and where is what a script needs: --json and --report give it (exit_code 3, no
  // output file); the text stays on stderr.
  const bool failed_surface = r.code == kExitBuild && r.surface.points;
  if (r.code && r.code != kExitInvalid && !failed_surface) return r.code;
  if (!s.report.empty()) {
    if (Status st = exporters::write_file(s.report, result_json(s.input, s.output, r) + "\n"); !st.ok()) {
      err << "ballmesh: error: " << st.message << "\n";
      return kExitOutput;
    }
  }
  if (s.json) out << result_json(s.input, s.output, r) << "\n";
  else if (!s.quiet && !failed_surface) print_human(r, s.output, s, out);
  return r.code;
}

int render(const RenderSettings& s, std::ostream& out, std::ostream& err) {
  if (s.animations) {
    if (s.mesh.empty()) {
      err << "ballmesh: error: render --animations takes RIG SKINNED.glb OUT.png\n";
      return kExitUsage;
    }
    return render_worst_frame(s, out, err);
  }
  Balls balls;
  if (Status st = importers::import_balls_file(s.input, {}, balls); !st.ok()) {
    err << "ballmesh: error: " << st.message << "\n";
    return kExitInput;
  }
  Context context;
  Mesh mesh;
  if (!s.mesh.empty()) {
    if (Status st = importers::import_mesh_file(s.mesh, mesh); !st.ok()) {
      err << "ballmesh: error: " << st.message << "\n";
      return kExitInput;
    }
  } else if (Status st = build_mesh(context, balls.view(), s.build, mesh); !st.ok()) {
    err << "ballmesh: error: " << s.input << ": " << st.message << "\n";
    return kExitBuild;
  }
  Image image;
  if (Status st = render_preview(context, balls.view(), &mesh, RenderOptions{}, image); !st.ok()) {
    err << "ballmesh: error: " << st.message << "\n";
    return kExitBuild;
  }
  if (Status st = exporters::write_png(s.output, image); !st.ok()) {
    err << "ballmesh: error: " << st.message << "\n";
    return kExitOutput;
  }
  out << "wrote " << s.output << " (" << image.width << "x" << image.height << ")\n";
  return kExitOk;
}

int validate(const ValidateSettings& s, std::ostream& out, std::ostream& err) {
  Balls balls;
  Mesh mesh;
  if (!s.animations) {
    if (Status st = importers::import_balls_file(s.balls, s.import, balls); !st.ok()) {
      err << "ballmesh: error: " << st.message << "\n";
      return kExitInput;
    }
    if (Status st = importers::import_mesh_file(s.mesh, mesh); !st.ok()) {
      err << "ballmesh: error: " << st.message << "\n";
      return kExitInput;
    }
  }
  ValidationOptions o;
  o.max_error = s.max_error;
  if (o.max_error == 0) {
    // A ballmesh glTF records the tolerance it was built with, and the error its encoding
    // adds on top (quantization, Draco).
    std::ifstream in(s.mesh, std::ios::binary);
    std::string head(1 << 16, '\0');
    in.read(head.data(), std::streamsize(head.size()));
    head.resize(std::size_t(in.gcount()));
    auto recorded = [&](const std::string& key) {
      const auto at = head.find("\"" + key + "\":");
      const double v = at == std::string::npos ? 0 : std::atof(head.c_str() + at + key.size() + 3);
      return v > 0 && std::isfinite(v) ? v : 0.0;
    };
    const double tolerance = recorded("tolerance");
    if (tolerance > 0) o.max_error = tolerance + recorded("position_error_bound");
  }
  if (s.animations) return validate_animations(s, o.max_error, out, err);
  ContextHooks hooks;
  TbbParallel parallel{s.threads};
  use_tbb(hooks, parallel);
  Context context(hooks);
  ValidationReport r;
  if (Status st = validate_mesh(context, balls.view(), mesh, o, r); !st.ok()) {
    err << "ballmesh: error: " << st.message << "\n";
    return kExitInput;
  }
  if (s.json) {
    out << validation_report_json(r) << "\n";
  } else {
    out << "mesh:        " << mesh.vertex_count() << " vertices, " << mesh.triangle_count() << " triangles, "
        << (r.closed_manifold ? "closed manifold" : "NOT a closed manifold") << ", " << r.mesh_shells
        << " shell(s), genus " << r.mesh_genus << "\n"
        << "union:       " << balls.size() << " balls, " << r.union_topology.components << " component(s), "
        << r.union_topology.tunnels << " tunnel(s), " << r.union_topology.voids << " void(s)\n"
        << "rays:        " << r.rays << " (" << r.rays_hit_both << " hit both, " << r.rays_mesh_only
        << " mesh only, " << r.rays_union_only << " union only, " << r.rays_grazing << " grazing)\n"
        << "deviation:   max " << r.deviation_max << ", p99 " << r.deviation_p99 << ", RMS " << r.deviation_rms
        << " (threshold " << r.threshold << ")\n"
        << "distance:    mesh to union " << r.mesh_to_union_max << ", union to mesh " << r.union_to_mesh_max
        << "; vertices off the boundary by at most " << r.vertex_offset_max << "\n"
        << "parity:      " << r.parity_odd << " of " << r.parity_lines << " lines odd; " << r.inside_disagree
        << " of " << r.inside_points << " points disagree\n"
        << "volume:      mesh " << r.mesh_volume << ", union " << r.union_volume << " +- " << r.union_volume_stderr << "\n"
        << "area:        mesh " << r.mesh_area << ", union " << r.union_area << " +- " << r.union_area_stderr << "\n"
        << "result:      " << (r.passed ? "passed" : "FAILED: " + r.failures) << "\n";
  }
  return r.passed ? kExitOk : kExitInvalid;
}

int info(const InfoSettings& s, std::ostream& out, std::ostream& err) {
  Balls balls;
  importers::ImportReport report;
  if (Status st = importers::import_balls_file(s.balls, s.import, balls, &report); !st.ok()) {
    err << "ballmesh: error: " << st.message << "\n";
    return kExitInput;
  }
  double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  double rmin = HUGE_VAL, rmax = 0, rsum = 0;
  for (std::size_t i = 0; i < balls.size(); ++i) {
    const double* b = &balls.xyzr[4 * i];
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], b[k] - b[3]);
      hi[k] = std::max(hi[k], b[k] + b[3]);
    }
    rmin = std::min(rmin, b[3]);
    rmax = std::max(rmax, b[3]);
    rsum += b[3];
  }
  Context context;
  Topology t;
  std::uint32_t hidden = 0;
  if (Status st = union_topology(context, balls.view(), t, &hidden); !st.ok()) {
    err << "ballmesh: error: " << s.balls << ": " << st.message << "\n";
    return kExitBuild;
  }
  const double mean = rsum / double(balls.size());
  if (s.json) {
    out << "{\"file\": " << json_string(s.balls) << ", \"format\": " << json_string(importers::format_name(report.format))
        << ", \"balls\": " << balls.size() << ", \"skipped\": " << report.skipped << ", \"hidden\": " << hidden
        << ", \"bounds\": [[" << num(lo[0]) << ", " << num(lo[1]) << ", " << num(lo[2]) << "], [" << num(hi[0]) << ", "
        << num(hi[1]) << ", " << num(hi[2]) << "]], \"radius_min\": " << num(rmin) << ", \"radius_max\": " << num(rmax)
        << ", \"radius_mean\": " << num(mean) << ", \"components\": " << t.components << ", \"tunnels\": " << t.tunnels
        << ", \"voids\": " << t.voids << "}\n";
  } else {
    out << "file:       " << s.balls << " (" << importers::format_name(report.format) << ")\n"
        << "balls:      " << balls.size() << " (" << hidden << " hidden, " << report.skipped << " records skipped)\n"
        << "bounds:     [" << lo[0] << ", " << lo[1] << ", " << lo[2] << "] to [" << hi[0] << ", " << hi[1] << ", "
        << hi[2] << "]\n"
        << "radii:      " << rmin << " to " << rmax << ", mean " << mean << "\n"
        << "union:      " << t.components << " component(s), " << t.voids << " void(s), " << t.tunnels
        << " tunnel(s)\n";
  }
  return kExitOk;
}

}  // namespace ballmesh::cli

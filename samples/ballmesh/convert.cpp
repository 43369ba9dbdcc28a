// SPDX-License-Identifier: GPL-3.0-or-later
#include "convert.h"

#include <algorithm>
#include <cctype>
#include <ostream>

#include <ballmesh/exporters/obj.h>
#include <ballmesh/exporters/ply.h>
#include <ballmesh/exporters/png.h>
#include <ballmesh/render.h>
#include <ballmesh/importers/import.h>

namespace ballmesh::cli {
namespace {

std::string lower_extension(const std::string& path) {
  const auto slash = path.find_last_of('/');
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

// Reads the balls and builds their mesh; returns kExitOk or the exit code of the failure,
// having said why on `err`.
int load_and_build(const std::string& input, const importers::ImportOptions& import,
                   const BuildOptions& build, Balls& balls, importers::ImportReport& report,
                   Mesh& mesh, BuildStats& stats, std::ostream& err) {
  if (Status st = importers::import_balls_file(input, import, balls, &report); !st.ok()) {
    err << "ballmesh: error: " << st.message << "\n";
    return kExitInput;
  }
  Context context;
  if (Status st = build_mesh(context, balls.view(), build, mesh, &stats); !st.ok()) {
    err << "ballmesh: error: " << input << ": " << st.message << "\n";
    return kExitBuild;
  }
  return kExitOk;
}

}  // namespace

int convert(const ConvertSettings& s, std::ostream& out, std::ostream& err) {
  const std::string out_ext = lower_extension(s.output);
  if (out_ext != "glb" && out_ext != "gltf" && out_ext != "ply" && out_ext != "obj") {
    err << "ballmesh: error: " << s.output
        << ": unknown output format (use .glb, .gltf, .ply or .obj)\n";
    return kExitUsage;
  }
  Balls balls;
  importers::ImportReport report;
  Mesh mesh;
  BuildStats stats;
  if (int code = load_and_build(s.input, s.import, s.build, balls, report, mesh, stats, err)) return code;

  Status saved;
  exporters::GltfReport gltf_report;
  if (out_ext == "glb" || out_ext == "gltf") {
    exporters::GltfOptions g = s.gltf;
    g.binary = out_ext == "glb";
    g.ball_count = stats.balls;
    g.mode = s.build.mode == MeshMode::Paper ? "paper" : "tolerance";
    g.tolerance = stats.tolerance_used;
    // Compression may add at most a tenth of the mesh tolerance (paper mode: 1e-4 of the
    // diagonal) unless asked otherwise.
    if (g.max_position_error == 0)
      g.max_position_error = stats.tolerance_used > 0 ? 0.1 * stats.tolerance_used : 1e-4 * stats.diagonal;
    saved = exporters::write_gltf(s.output, mesh, balls.view(), g, &gltf_report);
  } else if (out_ext == "obj") {
    saved = exporters::write_obj(s.output, mesh);
  } else {
    saved = exporters::write_ply(s.output, mesh, exporters::PlyOptions{!s.ascii_ply});
  }
  if (!saved.ok()) {
    err << "ballmesh: error: " << saved.message << "\n";
    return kExitOutput;
  }
  if (!s.quiet) {
    out << "input:      " << importers::format_name(report.format) << ", " << report.balls
        << " balls";
    if (report.skipped) {
      out << ", " << report.skipped << " records skipped (";
      for (std::size_t k = 0; k < report.skip_reasons.size(); ++k)
        out << (k ? ", " : "") << report.skip_reasons[k].second << " " << report.skip_reasons[k].first;
      out << ")";
    }
    out << "\n";
    for (const std::string& note : report.notes) out << "            " << note << "\n";
    out << "balls:      " << stats.balls << " (" << stats.hidden_balls << " hidden)\n"
        << "mode:       "
        << (s.build.mode == MeshMode::Paper ? std::string("paper")
                                            : "tolerance " + std::to_string(stats.tolerance_used))
        << "\n"
        << "topology:   " << stats.topology.components << " component(s), "
        << stats.topology.tunnels << " tunnel(s), " << stats.topology.voids << " void(s)\n"
        << "patches:    " << stats.patches << "\n"
        << "vertices:   " << mesh.vertex_count() << "\n"
        << "triangles:  " << mesh.triangle_count() << "\n"
        << "build time: " << stats.seconds_total << " s\n";
    if (gltf_report.bytes)
      out << "file bytes: " << gltf_report.bytes << " (" << gltf_report.vertices
          << " stored vertices, position error <= " << gltf_report.position_error_bound << ")\n";
    out << "wrote:      " << s.output << "\n";
  }
  return kExitOk;
}

int render(const RenderSettings& s, std::ostream& out, std::ostream& err) {
  Balls balls;
  importers::ImportReport report;
  Mesh mesh;
  BuildStats stats;
  if (int code = load_and_build(s.input, {}, s.build, balls, report, mesh, stats, err)) return code;
  Context context;
  Image image;
  RenderOptions options;
  if (Status st = render_preview(context, balls.view(), &mesh, options, image); !st.ok()) {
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

}  // namespace ballmesh::cli

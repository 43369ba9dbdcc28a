// SPDX-License-Identifier: GPL-3.0-or-later
#include <ballmesh/validate.h>

#include <charconv>
#include <cmath>

namespace ballmesh {
namespace {

void number(std::string& out, double v) {
  if (!std::isfinite(v)) {
    out += "null";
    return;
  }
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, std::size_t(r.ptr - buf));
}

void text(std::string& out, const std::string& s) {
  out += '"';
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      out += ' ';
      continue;
    }
    out += c;
  }
  out += '"';
}

}  // namespace

std::string validation_report_json(const ValidationReport& r) {
  std::string o = "{";
  auto key = [&](const char* k) {
    if (o.size() > 1) o += ", ";
    o += '"';
    o += k;
    o += "\": ";
  };
  auto num = [&](const char* k, double v) { key(k); number(o, v); };
  key("passed");
  o += r.passed ? "true" : "false";
  key("failures");
  text(o, r.failures);
  num("diagonal", r.diagonal);
  num("threshold", r.threshold);
  num("rays", double(r.rays));
  num("rays_hit_both", double(r.rays_hit_both));
  num("rays_missed_both", double(r.rays_missed_both));
  num("rays_mesh_only", double(r.rays_mesh_only));
  num("rays_union_only", double(r.rays_union_only));
  num("rays_grazing", double(r.rays_grazing));
  key("one_sided_points");
  o += '[';
  for (std::size_t i = 0; i < r.one_sided_points.size(); ++i) {
    o += i ? ", [" : "[";
    for (int k = 0; k < 3; ++k) {
      if (k) o += ", ";
      number(o, r.one_sided_points[i][k]);
    }
    o += ']';
  }
  o += ']';
  num("deviation_max", r.deviation_max);
  num("deviation_mean", r.deviation_mean);
  num("deviation_rms", r.deviation_rms);
  num("deviation_p99", r.deviation_p99);
  num("deviation_max_relative", r.diagonal > 0 ? r.deviation_max / r.diagonal : 0);
  num("deviation_p99_relative", r.diagonal > 0 ? r.deviation_p99 / r.diagonal : 0);
  num("parity_lines", double(r.parity_lines));
  num("parity_odd", double(r.parity_odd));
  num("inside_points", double(r.inside_points));
  num("inside_disagree", double(r.inside_disagree));
  num("mesh_to_union_max", r.mesh_to_union_max);
  num("union_to_mesh_max", r.union_to_mesh_max);
  num("vertex_offset_max", r.vertex_offset_max);
  key("union_to_mesh_worst_ball");
  if (r.union_to_mesh_worst_ball == 0xFFFFFFFFu) o += "null";
  else number(o, double(r.union_to_mesh_worst_ball));
  num("exposed_balls_probed", double(r.exposed_balls_probed));
  num("boundary_points_checked", double(r.boundary_points_checked));
  num("mesh_volume", r.mesh_volume);
  num("mesh_area", r.mesh_area);
  num("union_volume", r.union_volume);
  num("union_volume_stderr", r.union_volume_stderr);
  num("union_area", r.union_area);
  num("union_area_stderr", r.union_area_stderr);
  key("closed_manifold");
  o += r.closed_manifold ? "true" : "false";
  num("mesh_shells", r.mesh_shells);
  num("mesh_genus", r.mesh_genus);
  num("union_components", r.union_topology.components);
  num("union_tunnels", r.union_topology.tunnels);
  num("union_voids", r.union_topology.voids);
  num("fillable_voids", r.fillable_voids);
  o += "}";
  return o;
}

}  // namespace ballmesh

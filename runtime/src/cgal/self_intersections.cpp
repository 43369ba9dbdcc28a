// SPDX-License-Identifier: GPL-3.0-or-later
// Self-intersections of a triangle mesh, for skinned meshes whose bent joints may fold the
// surface through itself: CGAL's box-intersection filter and exact triangle predicates.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <boost/iterator/function_output_iterator.hpp>

#include <new>
#include <string>

#include <ballmesh/mesh_topology.h>

#include "detail/self_intersections.h"

namespace ballmesh {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;
using Face = SurfaceMesh::Face_index;

struct LimitReached {};

}  // namespace

Status detail::self_intersecting_pairs(const Mesh& mesh, std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs,
                                       std::uint64_t limit) noexcept {
  pairs.clear();
  try {
    SurfaceMesh sm;
    std::vector<SurfaceMesh::Vertex_index> v(mesh.vertex_count());
    for (std::size_t i = 0; i < v.size(); ++i)
      v[i] = sm.add_vertex({mesh.positions[3 * i], mesh.positions[3 * i + 1], mesh.positions[3 * i + 2]});
    // Faces are added in triangle order, so a face's index is its triangle's.
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
      const std::uint32_t* f = &mesh.triangles[3 * t];
      if (f[0] >= v.size() || f[1] >= v.size() || f[2] >= v.size() ||
          sm.add_face(v[f[0]], v[f[1]], v[f[2]]) == SurfaceMesh::null_face())
        return {StatusCode::InvalidArgument,
                "triangle " + std::to_string(t) + " does not fit a closed oriented manifold: self-intersections are "
                                                  "counted on such meshes only"};
    }
    auto keep = [&](const std::pair<Face, Face>& p) {
      pairs.emplace_back(std::uint32_t(p.first), std::uint32_t(p.second));
      if (pairs.size() >= limit) throw LimitReached{};
    };
    try {
      CGAL::Polygon_mesh_processing::self_intersections(faces(sm), sm, boost::make_function_output_iterator(keep));
    } catch (const LimitReached&) {
    }
    return Status::success();
  } catch (const std::bad_alloc&) {
    return Status::failure(StatusCode::OutOfMemory, "out of memory while looking for self-intersections");
  } catch (const std::exception& e) {
    return Status::failure(StatusCode::Internal, "self-intersections: ", e.what());
  }
}

Status count_self_intersections(const Mesh& mesh, std::uint64_t& pairs, std::uint64_t limit) noexcept {
  pairs = 0;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> found;
  const Status s = detail::self_intersecting_pairs(mesh, found, limit);
  pairs = found.size();
  return s;
}

}  // namespace ballmesh

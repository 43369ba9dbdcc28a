// SPDX-License-Identifier: GPL-3.0-or-later
// CGAL's own union-of-balls mesher (Skin_surface_3), the exact peer.
#include <map>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polyhedron_3.h>
#include <CGAL/make_union_of_balls_3.h>

#include "peers.h"

namespace ballmesh::bench {

Mesh cgal_union_of_balls(const std::vector<double>& xyzr, int subdivisions) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Polyhedron = CGAL::Polyhedron_3<K>;
  std::vector<K::Weighted_point_3> points;
  for (std::size_t i = 0; i + 3 < xyzr.size(); i += 4)
    points.emplace_back(K::Point_3(xyzr[i], xyzr[i + 1], xyzr[i + 2]), xyzr[i + 3] * xyzr[i + 3]);
  Polyhedron p;
  CGAL::make_union_of_balls_mesh_3(p, points.begin(), points.end(), subdivisions);

  Mesh mesh;
  std::map<Polyhedron::Vertex_const_handle, std::uint32_t> index;
  for (auto v = p.vertices_begin(); v != p.vertices_end(); ++v) {
    index.emplace(v, std::uint32_t(index.size()));
    mesh.positions.insert(mesh.positions.end(), {v->point().x(), v->point().y(), v->point().z()});
  }
  for (auto f = p.facets_begin(); f != p.facets_end(); ++f) {
    auto h = f->facet_begin();
    std::vector<std::uint32_t> corners;
    do corners.push_back(index.at(h->vertex()));
    while (++h != f->facet_begin());
    for (std::size_t k = 1; k + 1 < corners.size(); ++k)
      mesh.triangles.insert(mesh.triangles.end(), {corners[0], corners[k], corners[k + 1]});
  }
  return mesh;
}

}  // namespace ballmesh::bench

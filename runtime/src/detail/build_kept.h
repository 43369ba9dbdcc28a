// SPDX-License-Identifier: GPL-3.0-or-later
// build_mesh with a regular triangulation kept from the last build (the Remesher's entry).
#pragma once

#include <ballmesh/build.h>

namespace ballmesh::detail {

struct KeptTriangulation;  // remesh/kept_triangulation.h

// build_mesh, with `kept` (or null: build_mesh itself) holding the regular triangulation from
// one call to the next. The result is build_mesh's, bit for bit; an untiled build brings the
// kept triangulation to these balls instead of building one (a tiled build does not use it).
[[nodiscard]] Status build_mesh_kept(Context& context, const BallsView& balls, const BuildOptions& options,
                                     Mesh& out, BuildStats* stats, KeptTriangulation* kept) noexcept;

}  // namespace ballmesh::detail

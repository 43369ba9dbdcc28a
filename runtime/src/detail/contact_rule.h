// SPDX-License-Identifier: GPL-3.0-or-later
// The contact rule shared by build_mesh and validate_mesh: every radius is shrunk by this
// relative amount first, so balls that only touch (tangent, or meeting in a circle of radius
// below about 4.5e-5·sqrt(r_i·r_j)) do not connect and the boundary never pinches.
#pragma once

namespace ballmesh::detail {

inline constexpr double kContactShrink = 1e-9;

}  // namespace ballmesh::detail

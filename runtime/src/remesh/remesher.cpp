// SPDX-License-Identifier: GPL-3.0-or-later
// Remesher (ballmesh/remesh.h): build_mesh with the regular triangulation kept between frames.
#include <ballmesh/remesh.h>

#include <new>

#include "detail/build_kept.h"
#include "remesh/kept_triangulation.h"

namespace ballmesh {

struct Remesher::State {
  detail::KeptTriangulationPtr kept = detail::make_kept_triangulation();
};

Remesher::Remesher(Context& context) noexcept : context_(&context) {}

Remesher::~Remesher() = default;

Status Remesher::update(const BallsView& balls, const BuildOptions& options, Mesh& out, BuildStats* stats,
                        RemeshStats* remesh) noexcept {
  if (remesh) *remesh = RemeshStats{};
  if (!state_) {
    try {
      state_ = std::make_unique<State>();
    } catch (const std::bad_alloc&) {
      out.clear();
      return Status::failure(StatusCode::OutOfMemory, "out of memory");
    }
  }
  Status st = detail::build_mesh_kept(*context_, balls, options, out, stats, state_->kept.get());
  if (!st.ok()) {
    detail::clear_kept_triangulation(*state_->kept);
    return st;
  }
  if (remesh) {
    const detail::TriangulationReuse r = detail::last_reuse(*state_->kept);
    remesh->triangulation_reused = r.reused;
    remesh->moved_vertices = r.moved;
    remesh->reinserted_balls = r.reinserted;
    remesh->retried_hidden_balls = r.retried_hidden;
    remesh->repair_rounds = r.repair_rounds;
    remesh->repaired_region_cells = r.repaired_region_cells;
    remesh->seconds_check = r.seconds_check;
  }
  return st;
}

void Remesher::reset() noexcept {
  if (state_) detail::clear_kept_triangulation(*state_->kept);
}

}  // namespace ballmesh

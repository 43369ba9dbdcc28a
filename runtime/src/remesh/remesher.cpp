// SPDX-License-Identifier: GPL-3.0-or-later
// Remesher (ballmesh/remesh.h): each frame's balls in groups that do not meet; a group that
// moved rigidly keeps its mesh, moved; the others are built, in the whole frame's working
// frame so that their triangles are build_mesh's (build_kept.h); one group of every ball is
// built by build_mesh itself, on the kept regular triangulation.
#include <ballmesh/remesh.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <new>

#include "detail/build_kept.h"
#include "detail/contact_rule.h"
#include "detail/mesh_union.h"
#include "detail/parallel.h"
#include "detail/progress.h"
#include "detail/working_frame.h"
#include "remesh/ball_groups.h"
#include "remesh/kept_triangulation.h"
#include "remesh/mesh_groups.h"

namespace ballmesh {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Union-find over the frame's units (kept groups and groups of loose balls).
std::uint32_t find(std::vector<std::uint32_t>& parent, std::uint32_t x) {
  while (parent[x] != x) {
    parent[x] = parent[parent[x]];
    x = parent[x];
  }
  return x;
}

}  // namespace

struct Remesher::State {
  detail::KeptTriangulationPtr kept = detail::make_kept_triangulation();
  bool kept_holds_balls = false;  // not cleared since build_mesh last used it
  std::vector<detail::MeshGroup> groups;  // the last frame's, by first ball
  std::size_t balls = 0;                  // how many balls they were of
  // Per frame, kept for their buffers.
  std::vector<double> now;
  std::vector<detail::Ball> working, subset;
  std::vector<std::uint32_t> loose, label, ball_group, ball_first, order, parent;
  std::vector<std::uint32_t> kept_units, moved, class_size, build_of;
  std::vector<detail::MeshGroup> next;
  std::vector<detail::MeshGroup*> all;
  std::vector<detail::BallSphere> spheres;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  detail::GroupingScratch grouping;
  // Contexts for groups built side by side, kept for their scratch.
  std::mutex workers_mutex;
  std::vector<std::unique_ptr<Context>> workers;

  std::unique_ptr<Context> take_worker(const ContextHooks& hooks) {
    {
      const std::lock_guard<std::mutex> lock(workers_mutex);
      if (!workers.empty()) {
        std::unique_ptr<Context> c = std::move(workers.back());
        workers.pop_back();
        c->set_hooks(hooks);
        return c;
      }
    }
    std::unique_ptr<Context> c(new (std::nothrow) Context(hooks));
    return c && c->scratch() ? std::move(c) : nullptr;
  }
  void give_worker(std::unique_ptr<Context> c) {
    const std::lock_guard<std::mutex> lock(workers_mutex);
    workers.push_back(std::move(c));
  }
};

Remesher::Remesher(Context& context, const RemeshOptions& options) noexcept : context_(&context), options_(options) {}

Remesher::~Remesher() = default;

namespace {

void report_kept(const detail::KeptTriangulation& kept, RemeshStats& remesh) {
  const detail::TriangulationReuse r = detail::last_reuse(kept);
  remesh.triangulation_reused = r.reused;
  remesh.moved_vertices = r.moved;
  remesh.reinserted_balls = r.reinserted;
  remesh.retried_hidden_balls = r.retried_hidden;
  remesh.repair_rounds = r.repair_rounds;
  remesh.repaired_region_cells = r.repaired_region_cells;
  remesh.seconds_check = r.seconds_check;
}

}  // namespace

Status Remesher::update(const BallsView& balls, const BuildOptions& options, Mesh& out, BuildStats* stats,
                        RemeshStats* remesh) noexcept {
  RemeshStats local_remesh;
  RemeshStats& rs = remesh ? *remesh : local_remesh;
  rs = RemeshStats{};
  if (!(options_.rigid_tolerance >= 0) || !std::isfinite(options_.rigid_tolerance)) {
    out.clear();
    return Status::failure(StatusCode::InvalidArgument, "RemeshOptions::rigid_tolerance must be finite and >= 0");
  }
  try {
    if (!state_) state_ = std::make_unique<State>();
    State& s = *state_;
    const auto t_start = std::chrono::steady_clock::now();

    // build_mesh of every ball on the kept triangulation; with groups, kept as one group.
    auto build_whole = [&](bool keep_as_group, double diagonal) -> Status {
      BuildStats whole;
      Status st = detail::build_mesh_kept(*context_, balls, options, out, &whole, s.kept.get());
      s.kept_holds_balls = true;
      if (stats) *stats = whole;
      if (!st.ok()) {
        s.groups.clear();
        detail::clear_kept_triangulation(*s.kept);
        s.balls = 0;
        return st;
      }
      report_kept(*s.kept, rs);
      if (!keep_as_group) {
        s.groups.clear();
      } else {
        s.groups.resize(1);  // its buffers kept from frame to frame
        s.loose.resize(s.balls);
        for (std::uint32_t i = 0; i < s.balls; ++i) s.loose[i] = i;
        s.groups[0].mesh = out;
        detail::keep_group(s.loose, s.now, whole, options.mode, diagonal, s.groups[0]);
      }
      rs.groups = 1;
      rs.built_groups = 1;
      return st;
    };

    if (!options_.move_rigid_groups || options.tiles > 1) {
      s.balls = 0;
      return build_whole(false, 0);
    }
    if (Status v = validate_balls(balls); !v.ok()) return build_whole(false, 0);  // build_mesh's own error
    const std::size_t n = balls.count;
    s.now.resize(4 * n);
    for (std::size_t i = 0; i < n; ++i) read_ball(balls, i, &s.now[4 * i]);
    const detail::WorkingFrame frame = detail::read_working_frame(balls, s.working);
    detail::UnionMeshing meshing;
    if (!std::isfinite(frame.diagonal) || n == 0 || !detail::meshing_parameters(options, frame.diagonal, meshing).ok()) {
      s.balls = 0;
      return build_whole(false, 0);  // build_mesh's own error, or its mesh of no balls
    }
    const double tolerance = options_.rigid_tolerance * frame.diagonal;
    if (s.balls != n) s.groups.clear();
    s.balls = n;

    // 1. Kept groups that moved rigidly are units; so is each other kept group, as it was
    // (balls that met keep a group together until its build finds it in pieces: then its
    // balls are grouped again). The first frame groups every ball.
    const auto t_group = std::chrono::steady_clock::now();
    std::vector<std::uint32_t>& kept_units = s.kept_units;  // indices into s.groups
    kept_units.clear();
    std::vector<std::vector<std::uint32_t>> loose_units;
    auto group_loose = [&](const std::vector<std::uint32_t>& ids) {
      const std::uint32_t count = detail::group_meeting_balls(s.now, ids, s.grouping, s.label);
      const std::size_t first = loose_units.size();
      loose_units.resize(first + count);
      for (std::size_t k = 0; k < ids.size(); ++k) loose_units[first + s.label[k]].push_back(ids[k]);
    };
    if (s.groups.empty()) {
      s.loose.resize(n);
      for (std::uint32_t i = 0; i < n; ++i) s.loose[i] = i;
      group_loose(s.loose);
    } else {
      for (std::uint32_t g = 0; g < s.groups.size(); ++g) {
        detail::MeshGroup& group = s.groups[g];
        if (group.movable && detail::fine_enough(group, options.mode, meshing.tolerance, frame.diagonal) &&
            detail::moved_rigidly(group.xyzr, s.now, group.balls, group.anchors, tolerance, group.motion))
          kept_units.push_back(g);
        else if (group.stats.topology.components > 1)
          group_loose(group.balls);
        else
          loose_units.push_back(group.balls);
      }
    }
    const std::size_t loose_groups = loose_units.size();
    const std::size_t units = kept_units.size() + loose_groups;
    auto unit_balls = [&](std::size_t u) -> const std::vector<std::uint32_t>& {
      return u < kept_units.size() ? s.groups[kept_units[u]].balls : loose_units[u - kept_units.size()];
    };
    // 2. A sphere around each unit's balls where they are now.
    s.spheres.resize(units);
    for (std::size_t u = 0; u < units; ++u) {
      if (u < kept_units.size()) {
        s.spheres[u] = detail::moved_sphere(s.groups[kept_units[u]], tolerance);
        continue;
      }
      const std::vector<std::uint32_t>& ids = unit_balls(u);
      detail::BallSphere& sphere = s.spheres[u];
      for (int c = 0; c < 3; ++c) sphere.centre[c] = s.now[4 * std::size_t(ids[0]) + std::size_t(c)];
      sphere.reach = 0;
      for (const std::uint32_t i : ids) {
        const double* p = &s.now[4 * std::size_t(i)];
        const double dx = p[0] - sphere.centre[0], dy = p[1] - sphere.centre[1], dz = p[2] - sphere.centre[2];
        sphere.reach = std::max(sphere.reach, std::sqrt(dx * dx + dy * dy + dz * dz) + p[3]);
      }
      sphere.reach *= 1.0 + 1e-12;
    }
    // 3. Units whose balls meet are one group.
    s.parent.resize(units);
    for (std::uint32_t u = 0; u < units; ++u) s.parent[u] = u;
    detail::overlapping_spheres(s.spheres, s.order, s.pairs);
    for (const auto& [a, b] : s.pairs) {
      const std::uint32_t ra = find(s.parent, a), rb = find(s.parent, b);
      if (ra == rb) continue;
      if (detail::groups_may_meet(s.now, unit_balls(a), s.spheres[a], unit_balls(b), s.spheres[b], s.grouping))
        s.parent[std::max(ra, rb)] = std::min(ra, rb);
    }
    // 4. A group of one kept unit moves; every other is built from its balls.
    // (No allocation here when every group moves: the steady state of parts apart.)
    std::vector<std::uint32_t>& size = s.class_size;
    size.assign(units, 0);
    for (std::uint32_t u = 0; u < units; ++u) ++size[find(s.parent, u)];
    std::vector<std::uint32_t>& moved = s.moved;  // kept groups to move
    moved.clear();
    std::vector<std::vector<std::uint32_t>> to_build;  // balls of the groups to build
    std::vector<std::uint32_t>& build_of = s.build_of;  // a class's group to build
    build_of.assign(units, 0xFFFFFFFFu);
    for (std::uint32_t u = 0; u < units; ++u) {
      const std::uint32_t root = find(s.parent, u);
      if (size[root] == 1 && u < kept_units.size()) {
        moved.push_back(kept_units[u]);
        continue;
      }
      if (build_of[root] == 0xFFFFFFFFu) {
        build_of[root] = std::uint32_t(to_build.size());
        to_build.emplace_back();
      }
      std::vector<std::uint32_t>& ids = to_build[build_of[root]];
      ids.insert(ids.end(), unit_balls(u).begin(), unit_balls(u).end());
    }
    for (std::vector<std::uint32_t>& ids : to_build) std::sort(ids.begin(), ids.end());
    rs.seconds_grouping = seconds_since(t_group);
    rs.groups = std::uint32_t(moved.size() + to_build.size());
    // One group of every ball to build: build_mesh itself, on the kept triangulation.
    if (moved.empty() && to_build.size() == 1) {
      const double grouping = rs.seconds_grouping;
      const Status st = build_whole(true, frame.diagonal);
      rs.seconds_grouping = grouping;
      return st;
    }
    if (s.kept_holds_balls) {  // stale once groups are built apart (clearing allocates: once)
      detail::clear_kept_triangulation(*s.kept);
      s.kept_holds_balls = false;
    }

    // 5. Each group to build, alone in the whole frame's working frame.
    rs.moved_groups = std::uint32_t(moved.size());
    rs.built_groups = std::uint32_t(to_build.size());
    // Side by side on the context's threads, largest first, each in a context of its own
    // (the results do not depend on which): a group's build uses those threads too.
    std::vector<std::uint32_t> by_size(to_build.size());
    for (std::uint32_t k = 0; k < by_size.size(); ++k) by_size[k] = k;
    std::stable_sort(by_size.begin(), by_size.end(),
                     [&](std::uint32_t a, std::uint32_t b) { return to_build[a].size() > to_build[b].size(); });
    std::vector<Mesh> pieces(to_build.size());
    std::vector<BuildStats> piece_stats(to_build.size());
    std::vector<Status> results(to_build.size());
    detail::Progress progress(context_->hooks());
    std::atomic<std::size_t> done{0};
    // A frame that stops here leaves nothing kept: the next one starts afresh.
    auto stop = [&](const Status& st) {
      s.groups.clear();
      s.balls = 0;
      out.clear();
      return st;
    };
    if (!progress.report("groups", 0, to_build.size())) return stop(Status::failure(StatusCode::Cancelled, "cancelled"));
    ContextHooks worker_hooks = context_->hooks();
    worker_hooks.progress = nullptr;  // callbacks come from the calling thread only
    worker_hooks.log = nullptr;
    if (!to_build.empty()) detail::parallel_for(context_->hooks(), to_build.size(), 1, [&](std::size_t begin, std::size_t end) {
      std::unique_ptr<Context> worker = s.take_worker(worker_hooks);
      for (std::size_t x = begin; x < end; ++x) {
        const std::size_t k = by_size[x];
        std::vector<detail::Ball> subset(to_build[k].size());
        for (std::size_t y = 0; y < subset.size(); ++y) subset[y] = s.working[to_build[k][y]];
        results[k] = worker ? detail::build_mesh_in_frame(*worker, subset, frame, options, pieces[k], piece_stats[k],
                                                          &progress, &done, to_build.size())
                            : Status::failure(StatusCode::OutOfMemory, "out of memory");
        done.fetch_add(1, std::memory_order_relaxed);
      }
      if (worker) s.give_worker(std::move(worker));
    });
    BuildStats built_seconds;
    for (std::size_t k = 0; k < to_build.size(); ++k) {
      const Status& st = results[k];
      if (st.code == StatusCode::Cancelled || st.code == StatusCode::OutOfMemory) return stop(st);
      // Any other failure: build_mesh's own for the whole frame (its message names the ball).
      if (!st.ok()) return build_whole(false, 0);
    }
    if (!progress.report("groups", to_build.size(), to_build.size()))
      return stop(Status::failure(StatusCode::Cancelled, "cancelled"));
    // The frame's groups: the moved ones, then the built ones.
    std::vector<detail::MeshGroup>& next = s.next;
    next.clear();
    next.resize(moved.size() + to_build.size());
    for (std::size_t k = 0; k < moved.size(); ++k) {
      next[k] = std::move(s.groups[moved[k]]);
      rs.moved_balls += std::uint32_t(next[k].balls.size());
    }
    for (std::size_t k = 0; k < to_build.size(); ++k) {
      built_seconds.seconds_complex += piece_stats[k].seconds_complex;
      built_seconds.seconds_triangulation += piece_stats[k].seconds_triangulation;
      built_seconds.seconds_patches += piece_stats[k].seconds_patches;
      built_seconds.seconds_check += piece_stats[k].seconds_check;
      next[moved.size() + k].mesh = std::move(pieces[k]);
      detail::keep_group(to_build[k], s.now, piece_stats[k], options.mode, frame.diagonal, next[moved.size() + k]);
    }
    std::sort(next.begin(), next.end(),
              [](const detail::MeshGroup& a, const detail::MeshGroup& b) { return a.balls[0] < b.balls[0]; });
    std::swap(s.groups, next);  // the old groups' shells stay for the next frame

    // 6. The frame's mesh, in build_mesh's order.
    std::vector<detail::MeshGroup*>& all = s.all;
    all.resize(s.groups.size());
    std::size_t triangles = 0;
    for (std::size_t g = 0; g < s.groups.size(); ++g) {
      all[g] = &s.groups[g];
      triangles += s.groups[g].mesh.triangle_ball.size();
    }
    if (triangles > options.max_triangles) return build_whole(false, 0);  // build_mesh's error
    detail::assemble_groups(all, n, s.ball_group, s.ball_first, out);
    if (stats) {
      BuildStats& st = *stats;
      st = BuildStats{};
      st.balls = std::uint32_t(n);
      st.diagonal = frame.diagonal;
      st.tolerance_used = meshing.tolerance;
      for (const detail::MeshGroup& g : s.groups) detail::add_group_stats(g.stats, st);
      st.seconds_complex = built_seconds.seconds_complex;
      st.seconds_triangulation = built_seconds.seconds_triangulation;
      st.seconds_patches = built_seconds.seconds_patches;
      st.seconds_check = built_seconds.seconds_check;
      st.seconds_total = seconds_since(t_start);
    }
    return Status::success();
  } catch (const std::bad_alloc&) {
    out.clear();
    if (state_) {
      state_->groups.clear();
      state_->balls = 0;
      detail::clear_kept_triangulation(*state_->kept);
    }
    return Status::failure(StatusCode::OutOfMemory, "out of memory");
  } catch (...) {
    out.clear();
    if (state_) {
      state_->groups.clear();
      state_->balls = 0;
    }
    return Status::failure(StatusCode::Internal, "unexpected error");
  }
}

void Remesher::reset() noexcept {
  if (!state_) return;
  detail::clear_kept_triangulation(*state_->kept);
  state_->groups.clear();
  state_->groups.shrink_to_fit();
  state_->balls = 0;
  const std::lock_guard<std::mutex> lock(state_->workers_mutex);
  state_->workers.clear();
}

}  // namespace ballmesh

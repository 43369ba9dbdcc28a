// SPDX-License-Identifier: GPL-3.0-or-later
// Remeshing moving balls (issue 19): a Remesher against a fresh build_mesh on a reused
// context, frame after frame, in the same run.
//
//   bench_remesh [--frames N] [--threads T] [--only rig|blob|crowd|crowd-close] [--json FILE] [--dump DIR]
//                [--validate-all]
//
// --dump DIR writes frames 0 and 1 of each sequence as DIR/<sequence>-<frame>.xyzr and exits.
//
// Sequences (all built here, seeded):
//   rig    2,000 balls on 20 bones (a pelvis, a spine of 3, neck and head, two arms of 3 and
//          two legs of 4), each bone a capsule of 25 rings of 4 balls (placed and sized a
//          little unevenly, seeded), moving rigidly with its bone through a walk-like cycle
//          (40 frames a step) while the root walks forward
//   blob   10,000 balls (random_blob), each displaced by 5% of its radius in a random
//          direction every frame
//   crowd  100 copies of a 500-ball proxy (random_blob(500)), each turning and moving on
//          its own path about a 10 x 10 grid whose spacing (1.9 times the proxy's reach from
//          its centre) makes neighbours touch and part: over 40 frames up to 2 copies touch
//          another at once (none in most frames), 20 times a pair meets or parts
//   crowd-close  the same 1.6 reaches apart: 75 of the 100 copies touch another in a
//          median frame, and pairs meet or part 278 times over 40 frames
// Modes: paper, and the tolerance 1e-2 of frame 0's bounding-box diagonal, given as an absolute
// tolerance for the whole sequence (as an engine fixes it: a relative one would follow the
// box frame by frame, and a Remesher moves a group only while the tolerance is no finer than
// the one it was built at).
// Per sequence and mode: the remesher's milliseconds per frame (median and p95 over the
// frames after the first), the fresh build's median, the heap allocations per remesher
// frame (median after the first 3 frames; counted by this binary's operator new), how often
// the triangulation was reused, how many groups were moved, and whether every frame's mesh
// equalled the fresh one ("bytes"), or had moved groups and otherwise build_mesh's counts and
// topology ("moved"); frames 1 and last (--validate-all: every frame) are measured by
// validate_mesh.
// Both run through the same TBB threads (T, 0 = all cores).
// Against OpenVDB (when bench_remesh was built with it: scripts/bench-remesh.sh installs it),
// per sequence and mode: ParticlesToLevelSet + volumeToMesh of every frame from scratch (the
// voxel pipeline has no update), at the coarsest voxel (the remesher's mesh->union error,
// the larger of frames 1 and last, times 2^(k/2)) whose own frame-1 mesh->union error is at
// most that, both measured by validate_mesh. Its union->mesh error and topology are reported as they come:
// a voxel grid loses small voids and tunnels.
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <memory>
#include <new>
#include <random>
#include <string>
#include <vector>

#include <ballmesh/build.h>
#include <ballmesh/parallel.h>
#include <ballmesh/remesh.h>
#include <ballmesh/validate.h>
#include <tbb/task_arena.h>

#include "peers/peers.h"
#include "random_blob.h"
#include "same_mesh.h"

// Every heap allocation of the process, counted (the library allocates through these).
namespace {
std::atomic<std::uint64_t> g_allocations{0};
}
void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new(std::size_t size, std::align_val_t align) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  const std::size_t a = std::size_t(align);
  if (void* p = std::aligned_alloc(a, (size + a - 1) / a * a)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size, std::align_val_t align) { return operator new(size, align); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace {

using namespace ballmesh;

struct Settings {
  int frames = 40;
  bool validate_all = false;  // --validate-all: every frame through validate_mesh, not 1 and last
  int threads = 0;
  std::string only;
  std::string json;
  std::string dump;
};

// A sequence: frame f's balls as x y z r.
using Sequence = std::function<std::vector<double>(int frame)>;

struct Mat3 {
  double m[3][3];
  static Mat3 identity() { return {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}; }
  static Mat3 about(int axis, double angle) {
    const double c = std::cos(angle), s = std::sin(angle);
    Mat3 r = identity();
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    r.m[a][a] = c;
    r.m[a][b] = -s;
    r.m[b][a] = s;
    r.m[b][b] = c;
    return r;
  }
  Mat3 operator*(const Mat3& o) const {
    Mat3 r{};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k) r.m[i][j] += m[i][k] * o.m[k][j];
    return r;
  }
  void apply(const double in[3], double out[3]) const {
    for (int i = 0; i < 3; ++i) out[i] = m[i][0] * in[0] + m[i][1] * in[1] + m[i][2] * in[2];
  }
};

// The rig: bones as (parent, offset from the parent's joint in the parent's frame at rest,
// direction and length of the bone, thickness, swing axis, swing amplitude, phase).
struct Bone {
  int parent;
  double offset[3];
  double dir[3];
  double length, width;
  int axis;
  double amplitude, phase;
};

std::vector<Bone> walker_bones() {
  const double pi = 3.14159265358979;
  std::vector<Bone> b;
  b.push_back({-1, {0, 0, 0}, {0, 0, 1}, 0.25, 0.16, 2, 0.10, 0.0});        // 0 pelvis
  b.push_back({0, {0, 0, 0.25}, {0, 0, 1}, 0.2, 0.14, 1, 0.05, pi / 2});    // 1-3 spine
  b.push_back({1, {0, 0, 0.2}, {0, 0, 1}, 0.2, 0.14, 1, 0.05, pi / 2});
  b.push_back({2, {0, 0, 0.2}, {0, 0, 1}, 0.2, 0.15, 2, 0.08, pi});
  b.push_back({3, {0, 0, 0.2}, {0, 0, 1}, 0.1, 0.05, 1, 0.1, 0.0});         // 4 neck
  b.push_back({4, {0, 0, 0.1}, {0, 0, 1}, 0.22, 0.10, 2, 0.2, 0.3});        // 5 head
  for (int side = -1; side <= 1; side += 2) {
    const double phase = side < 0 ? 0.0 : pi;
    const int shoulder = int(b.size());
    b.push_back({3, {0.2 * side, 0, 0.18}, {0, 0, -1}, 0.3, 0.06, 0, 0.6, phase});   // upper arm
    b.push_back({shoulder, {0, 0, -0.3}, {0, 0, -1}, 0.27, 0.05, 0, 0.4, phase + 0.5});  // forearm
    b.push_back({shoulder + 1, {0, 0, -0.27}, {0, 0, -1}, 0.1, 0.04, 0, 0.3, phase + 1});  // hand
    const int hip = int(b.size());
    b.push_back({0, {0.1 * side, 0, 0}, {0, 0, -1}, 0.45, 0.08, 0, 0.5, phase + pi});    // thigh
    b.push_back({hip, {0, 0, -0.45}, {0, 0, -1}, 0.42, 0.06, 0, 0.45, phase + pi + 1});  // shin
    b.push_back({hip + 1, {0, 0, -0.42}, {0, 0.6, -0.8}, 0.16, 0.045, 0, 0.3, phase});   // foot
    b.push_back({hip + 2, {0, 0.096, -0.128}, {0, 1, 0}, 0.06, 0.035, 0, 0.3, phase});   // toe
  }
  return b;  // 6 + 2 * 7 = 20 bones
}

std::vector<double> rig_frame(const std::vector<Bone>& bones, int frame) {
  const double t = 2 * 3.14159265358979 * frame / 40.0;  // a step cycle every 40 frames
  std::vector<Mat3> rot(bones.size());
  std::vector<std::array<double, 3>> at(bones.size());
  std::vector<double> out;
  out.reserve(2000 * 4);
  for (std::size_t k = 0; k < bones.size(); ++k) {
    const Bone& b = bones[k];
    const Mat3 local = Mat3::about(b.axis, b.amplitude * std::sin(t + b.phase));
    if (b.parent < 0) {
      rot[k] = local;
      at[k] = {0.0, 0.02 * frame, 1.0 + 0.02 * std::sin(2 * t)};  // walking along y, bobbing
    } else {
      rot[k] = rot[std::size_t(b.parent)] * local;
      double off[3];
      rot[std::size_t(b.parent)].apply(b.offset, off);
      at[k] = {at[std::size_t(b.parent)][0] + off[0], at[std::size_t(b.parent)][1] + off[1],
               at[std::size_t(b.parent)][2] + off[2]};
    }
    // 25 rings of 4 balls along the bone, in its frame, each ball a little off its ring's
    // even spacing and size (seeded per bone): exact rings would make every four balls
    // cospherical, which no fitted proxy is and which slows the exact predicates.
    std::mt19937_64 jitter(1000 + k);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (int ring = 0; ring < 25; ++ring) {
      const double s = b.length * (ring + 0.5 + 0.2 * unit(jitter)) / 25.0;
      for (int q = 0; q < 4; ++q) {
        const double ang = 1.5707963 * q + 0.3 * ring + 0.2 * unit(jitter);
        const double size = 0.75 * b.width * (1.0 + 0.1 * unit(jitter));
        // A frame around dir: any two unit vectors orthogonal to it.
        const double* d = b.dir;
        const double helper[3] = {std::fabs(d[0]) < 0.9 ? 1.0 : 0.0, std::fabs(d[0]) < 0.9 ? 0.0 : 1.0, 0.0};
        double u[3] = {d[1] * helper[2] - d[2] * helper[1], d[2] * helper[0] - d[0] * helper[2],
                       d[0] * helper[1] - d[1] * helper[0]};
        const double ul = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
        for (double& x : u) x /= ul;
        const double v[3] = {d[1] * u[2] - d[2] * u[1], d[2] * u[0] - d[0] * u[2], d[0] * u[1] - d[1] * u[0]};
        const double rr = 0.5 * b.width;
        double p[3], w[3];
        for (int i = 0; i < 3; ++i) p[i] = d[i] * s + rr * (std::cos(ang) * u[i] + std::sin(ang) * v[i]);
        rot[k].apply(p, w);
        out.insert(out.end(), {at[k][0] + w[0], at[k][1] + w[1], at[k][2] + w[2], size});
      }
    }
  }
  return out;
}

Sequence rig_sequence() {
  const std::vector<Bone> bones = walker_bones();
  return [bones](int frame) { return rig_frame(bones, frame); };
}

Sequence blob_sequence() {
  auto state = std::make_shared<std::vector<double>>(test::random_blob(10000, 10000));
  auto rng = std::make_shared<std::mt19937_64>(19);
  auto last = std::make_shared<int>(0);
  return [state, rng, last](int frame) {
    std::normal_distribution<double> normal(0.0, 1.0);
    for (; *last < frame; ++*last)
      for (std::size_t i = 0; i < state->size(); i += 4) {
        double d[3] = {normal(*rng), normal(*rng), normal(*rng)};
        const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        for (int k = 0; k < 3; ++k) (*state)[i + k] += 0.05 * (*state)[i + 3] * d[k] / len;
      }
    return *state;
  };
}

Sequence crowd_sequence(double spacing_in_reaches = 1.9) {
  const std::vector<double> proxy = test::random_blob(500, 500);
  // The proxy's centre and reach.
  double c[3] = {0, 0, 0};
  for (std::size_t i = 0; i < proxy.size(); i += 4)
    for (int k = 0; k < 3; ++k) c[k] += proxy[i + k] / 500.0;
  double reach = 0;
  for (std::size_t i = 0; i < proxy.size(); i += 4) {
    const double dx = proxy[i] - c[0], dy = proxy[i + 1] - c[1], dz = proxy[i + 2] - c[2];
    reach = std::max(reach, std::sqrt(dx * dx + dy * dy + dz * dz) + proxy[i + 3]);
  }
  return [proxy, c0 = c[0], c1 = c[1], c2 = c[2], reach, spacing_in_reaches](int frame) {
    std::vector<double> out;
    out.reserve(100 * proxy.size());
    const double spacing = spacing_in_reaches * reach;  // neighbours touch when they swing towards each other
    for (int copy = 0; copy < 100; ++copy) {
      const double t = 0.08 * frame + 0.7 * copy;
      const Mat3 r = Mat3::about(2, t * (copy % 2 ? 1.0 : -1.0)) * Mat3::about(0, 0.3 * std::sin(t));
      const double gx = spacing * (copy % 10) + 0.15 * reach * std::sin(t),
                   gy = spacing * (copy / 10) + 0.15 * reach * std::cos(1.3 * t), gz = 0.1 * reach * std::sin(0.7 * t);
      for (std::size_t i = 0; i < proxy.size(); i += 4) {
        const double p[3] = {proxy[i] - c0, proxy[i + 1] - c1, proxy[i + 2] - c2};
        double w[3];
        r.apply(p, w);
        out.insert(out.end(), {gx + w[0], gy + w[1], gz + w[2], proxy[i + 3]});
      }
    }
    return out;
  };
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}
double p95(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[std::min(v.size() - 1, std::size_t(std::ceil(0.95 * double(v.size())) - 1))];
}
double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}


// OpenVDB at the remesher's error, on the same frames.
struct VoxelRow {
  bool ran = false;
  std::string skipped;  // why not, when it did not run
  double voxel = 0, median_ms = 0, p95_ms = 0, triangles = 0;
  double mesh_to_union = 0, union_to_mesh = 0;  // frame 1's
  bool topology_ok = false;                     // frame 1's, as validate_mesh judges it
};

struct Row {
  std::string sequence, mode;
  std::size_t balls = 0;
  double median_ms = 0, p95_ms = 0, fresh_median_ms = 0, allocations_per_frame = 0, triangles = 0;
  double mesh_to_union = 0, union_to_mesh = 0;  // the remesher's frames 1 and last, by validate_mesh
  int reused = 0, frames = 0;
  // Every frame without a moved group is build_mesh's arrays bit for bit, and every frame
  // with one has build_mesh's counts and the union's topology (BuildStats).
  bool same = true;
  int identical_frames = 0;  // frames equal to build_mesh's bit for bit
  double offset = 0;         // the largest vertex offset where only positions differ
  int position_only_frames = 0;  // frames that differ from build_mesh's in positions alone
  bool topology_ok = true;   // frame 1's and the last frame's mesh, by validate_mesh
  double moved_groups = 0, groups = 0, moved_share = 0;  // medians over frames after the first
  double diagonal = 0;                                   // frame 1's
  VoxelRow vdb;
};

// A closed manifold with the union's shells (less voids small enough to be filled) and genus.
bool same_topology(const ValidationReport& r) {
  const std::uint32_t shells = r.union_topology.components + r.union_topology.voids;
  return r.closed_manifold && r.mesh_shells <= shells && r.mesh_shells + r.fillable_voids >= shells &&
         r.mesh_genus == r.union_topology.tunnels;
}

// Frame 1's mesh measured against its balls.
ValidationReport measure_mesh(Context& context, const std::vector<double>& balls, const Mesh& mesh) {
  ValidationOptions vo;
  ValidationReport report;
  const Status st = validate_mesh(context, BallsView::from_doubles(balls.data(), balls.size() / 4), mesh, vo, report);
  if (!st.ok()) {
    std::fprintf(stderr, "bench_remesh: validate_mesh: %s\n", st.message.c_str());
    std::exit(1);
  }
  return report;
}

// OpenVDB on frames 1..frames-1 of `sequence` (a copy from frame 0) at the coarsest voxel
// whose frame-1 mesh is as close to the union as the remesher's (`error`).
VoxelRow run_openvdb(const Sequence& sequence, double error, Context& context, const Settings& settings) {
  VoxelRow row;
  if (!bench::have_openvdb()) {
    row.skipped = "not installed (libopenvdb-dev; scripts/bench-remesh.sh installs it)";
    return row;
  }
  // OpenVDB runs on TBB's own scheduler: held to the same thread count as the remesher.
  tbb::task_arena arena(settings.threads > 0 ? settings.threads : tbb::task_arena::automatic);
  std::vector<std::vector<double>> frames;
  for (int f = 0; f < settings.frames; ++f) frames.push_back(sequence(f));
  const std::vector<double>& first = frames[1];
  try {
    for (int k = 6; k >= -6 && row.voxel == 0; --k) {
      const double voxel = error * std::pow(2.0, 0.5 * k);
      std::size_t ignored = 0;
      Mesh mesh;
      arena.execute([&] { mesh = bench::openvdb_particles(first, voxel, ignored); });
      const ValidationReport r = measure_mesh(context, first, mesh);
      if (r.mesh_to_union_max <= error) {
        row.voxel = voxel;
        row.mesh_to_union = r.mesh_to_union_max;
        row.union_to_mesh = r.union_to_mesh_max;
        row.topology_ok = same_topology(r);
        row.triangles = double(mesh.triangle_count());
      }
    }
    if (row.voxel == 0) {
      row.skipped = "no voxel down to 1/8 of the remesher's error reached it";
      return row;
    }
    std::vector<double> ms;
    for (int f = 1; f < settings.frames; ++f) {
      std::size_t ignored = 0;
      Mesh mesh;
      const auto t0 = std::chrono::steady_clock::now();
      arena.execute([&] { mesh = bench::openvdb_particles(frames[std::size_t(f)], row.voxel, ignored); });
      ms.push_back(ms_since(t0));
    }
    row.median_ms = median(ms);
    row.p95_ms = p95(ms);
    row.ran = true;
  } catch (const std::exception& e) {
    row.skipped = std::string("failed: ") + e.what();
  }
  return row;
}

Row run(const std::string& name, const Sequence& sequence, MeshMode mode, const Settings& settings) {
  TbbParallel parallel{settings.threads};
  ContextHooks hooks;
  use_tbb(hooks, parallel);
  Context context(hooks), fresh_context(hooks);
  Remesher remesher(context);
  BuildOptions options;
  options.mode = mode;
  {
    const std::vector<double> first = sequence(0);
    double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
    for (std::size_t i = 0; i < first.size(); i += 4)
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], first[i + std::size_t(k)] - first[i + 3]);
        hi[k] = std::max(hi[k], first[i + std::size_t(k)] + first[i + 3]);
      }
    options.tolerance = 1e-2 * std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                         (hi[2] - lo[2]) * (hi[2] - lo[2]));
  }
  Row row;
  row.sequence = name;
  row.mode = mode == MeshMode::Paper ? "paper" : "tolerance";
  std::vector<double> remesh_ms, fresh_ms, allocations, triangles, moved_groups, groups, moved_share;
  Mesh mesh, fresh;
  for (int f = 0; f < settings.frames; ++f) {
    const std::vector<double> balls = sequence(f);
    row.balls = balls.size() / 4;
    const BallsView view = BallsView::from_doubles(balls.data(), balls.size() / 4);
    RemeshStats rs;
    const std::uint64_t a0 = g_allocations.load();
    auto t0 = std::chrono::steady_clock::now();
    BuildStats stats;
    const Status st = remesher.update(view, options, mesh, &stats, &rs);
    const double t_remesh = ms_since(t0);
    const std::uint64_t a1 = g_allocations.load();
    t0 = std::chrono::steady_clock::now();
    BuildStats fresh_stats;
    const Status fst = build_mesh(fresh_context, view, options, fresh, &fresh_stats);
    const double t_fresh = ms_since(t0);
    if (!st.ok() || !fst.ok()) {
      std::fprintf(stderr, "%s frame %d: %s / %s\n", name.c_str(), f, st.message.c_str(), fst.message.c_str());
      std::exit(1);
    }
    double offset = 0;
    const bool identical = test::same_mesh(mesh, fresh);
    const bool counts = stats.topology.components == fresh_stats.topology.components &&
                        stats.topology.tunnels == fresh_stats.topology.tunnels &&
                        stats.topology.voids == fresh_stats.topology.voids && stats.patches == fresh_stats.patches &&
                        stats.arcs == fresh_stats.arcs && stats.hidden_balls == fresh_stats.hidden_balls;
    row.same = row.same && (identical || (rs.moved_groups > 0 && counts));
    row.identical_frames += identical;
    if (!identical && test::same_but_positions(mesh, fresh, offset)) {
      row.offset = std::max(row.offset, offset);
      ++row.position_only_frames;
    }
    if (f == 1 || f + 1 == settings.frames || (settings.validate_all && f > 0)) {
      row.diagonal = fresh_stats.diagonal;
      const ValidationReport r = measure_mesh(fresh_context, balls, mesh);
      row.mesh_to_union = std::max(row.mesh_to_union, r.mesh_to_union_max);
      row.union_to_mesh = std::max(row.union_to_mesh, r.union_to_mesh_max);
      row.topology_ok = row.topology_ok && same_topology(r);
    }
    if (f > 0) {
      remesh_ms.push_back(t_remesh);
      fresh_ms.push_back(t_fresh);
      row.reused += rs.triangulation_reused;
      moved_groups.push_back(rs.moved_groups);
      groups.push_back(rs.groups);
      moved_share.push_back(double(rs.moved_balls) / double(row.balls));
    }
    if (f >= 3) allocations.push_back(double(a1 - a0));
    triangles.push_back(double(mesh.triangle_count()));
  }
  row.frames = settings.frames - 1;
  row.median_ms = median(remesh_ms);
  row.p95_ms = p95(remesh_ms);
  row.fresh_median_ms = median(fresh_ms);
  row.allocations_per_frame = median(allocations);
  row.triangles = median(triangles);
  row.moved_groups = median(moved_groups);
  row.groups = median(groups);
  row.moved_share = median(moved_share);
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  Settings settings;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "bench_remesh: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--frames") settings.frames = std::max(2, std::atoi(value().c_str()));
    else if (a == "--threads") settings.threads = std::atoi(value().c_str());
    else if (a == "--only") settings.only = value();
    else if (a == "--json") settings.json = value();
    else if (a == "--dump") settings.dump = value();
    else if (a == "--validate-all") settings.validate_all = true;
    else {
      std::fprintf(stderr, "bench_remesh: unknown argument %s (see the comment at the top of bench_remesh.cpp)\n",
                   a.c_str());
      return 2;
    }
  }
  auto make_sequence = [](const std::string& name) {
    return name == "rig" ? rig_sequence() : name == "blob" ? blob_sequence() : name == "crowd" ? crowd_sequence()
                                                                                                : crowd_sequence(1.6);
  };
  const std::pair<std::string, Sequence> sequences[] = {{"rig", rig_sequence()},
                                                        {"blob", blob_sequence()},
                                                        {"crowd", crowd_sequence()},
                                                        {"crowd-close", crowd_sequence(1.6)}};
  if (!settings.dump.empty()) {
    for (const auto& [name, sequence] : sequences)
      for (int f = 0; f < 2; ++f) {
        const std::string path = settings.dump + "/" + name + "-" + std::to_string(f) + ".xyzr";
        std::FILE* out = std::fopen(path.c_str(), "w");
        if (!out) {
          std::fprintf(stderr, "bench_remesh: cannot write %s\n", path.c_str());
          return 4;
        }
        const std::vector<double> balls = sequence(f);
        for (std::size_t i = 0; i < balls.size(); i += 4)
          std::fprintf(out, "%.17g %.17g %.17g %.17g\n", balls[i], balls[i + 1], balls[i + 2], balls[i + 3]);
        std::fclose(out);
      }
    return 0;
  }
  std::vector<Row> rows;
  std::printf("# frames %d, threads %d (0 = all cores); ms per frame over frames 1..%d; x_fresh = fresh median / remesh median\n",
              settings.frames, settings.threads, settings.frames - 1);
  std::printf("%-11s %-9s %6s %10s %9s %9s %9s %8s %12s %7s %9s %6s\n", "seq", "mode", "balls", "triangles", "median_ms",
              "p95_ms", "fresh_ms", "x_fresh", "allocs/frame", "reused", "moved", "same");
  for (const auto& [name, sequence] : sequences) {
    if (!settings.only.empty() && settings.only != name) continue;
    for (const MeshMode mode : {MeshMode::Paper, MeshMode::Tolerance}) {
      // Each mode from frame 0 of its own copy of the sequence (the blob's state walks).
      const Sequence fresh_sequence = make_sequence(name);
      Row r = run(name, fresh_sequence, mode, settings);
      {
        TbbParallel parallel{settings.threads};
        ContextHooks hooks;
        use_tbb(hooks, parallel);
        Context context(hooks);
        const Sequence vdb_sequence = make_sequence(name);
        r.vdb = run_openvdb(vdb_sequence, r.mesh_to_union, context, settings);
      }
      char moved[32];
      std::snprintf(moved, sizeof moved, "%.0f/%.0f", r.moved_groups, r.groups);
      std::printf("%-11s %-9s %6zu %10.0f %9.2f %9.2f %9.2f %8.2f %12.0f %3d/%-3d %9s %6s\n", r.sequence.c_str(), r.mode.c_str(),
                  r.balls, r.triangles, r.median_ms, r.p95_ms, r.fresh_median_ms, r.fresh_median_ms / r.median_ms,
                  r.allocations_per_frame, r.reused, r.frames, moved,
                  !r.same ? "NO" : r.identical_frames == r.frames + 1 ? "bytes" : "moved");
      if (r.identical_frames != r.frames + 1)
        std::printf("#        %d of %d frames build_mesh's bytes, the others with moved groups (%.0f%% of the balls "
                    "in a median frame) and build_mesh's counts and topology; %d of them build_mesh's triangles "
                    "with vertices at most %.3g (%.2g of the diagonal) off\n",
                    r.identical_frames, r.frames + 1, 100 * r.moved_share, r.position_only_frames, r.offset,
                    r.offset / r.diagonal);
      std::printf("#        remesher's frames %s %d: mesh->union %.3g, union->mesh %.3g, topology %s\n",
                  settings.validate_all ? "1 to" : "1 and", r.frames, r.mesh_to_union, r.union_to_mesh,
                  r.topology_ok ? "the union's" : "DIFFERS");
      if (r.vdb.ran)
        std::printf("#        openvdb voxel %.4g: median %.2f ms, p95 %.2f ms (x_remesh %.2f), %.0f triangles, "
                    "mesh->union %.3g, union->mesh %.3g, topology %s\n",
                    r.vdb.voxel, r.vdb.median_ms, r.vdb.p95_ms, r.vdb.median_ms / r.median_ms, r.vdb.triangles,
                    r.vdb.mesh_to_union, r.vdb.union_to_mesh, r.vdb.topology_ok ? "ok" : "differs");
      else
        std::printf("#        openvdb: %s\n", r.vdb.skipped.c_str());
      std::fflush(stdout);
      rows.push_back(r);
    }
  }
  if (!settings.json.empty()) {
    // Written beside the file and renamed into place: never a half-written JSON.
    const std::string tmp = settings.json + ".tmp";
    std::FILE* f = std::fopen(tmp.c_str(), "w");
    if (!f) {
      std::fprintf(stderr, "bench_remesh: cannot write %s\n", tmp.c_str());
      return 4;
    }
    std::fprintf(f, "{\n  \"frames\": %d,\n  \"threads\": %d,\n  \"results\": [\n", settings.frames, settings.threads);
    for (std::size_t k = 0; k < rows.size(); ++k) {
      const Row& r = rows[k];
      std::string vdb = "\"openvdb\": null";
      if (r.vdb.ran) {
        char buf[512];
        std::snprintf(buf, sizeof buf,
                      "\"openvdb\": {\"voxel\": %.6g, \"median_ms\": %.3f, \"p95_ms\": %.3f, \"triangles\": %.0f, "
                      "\"mesh_to_union\": %.6g, \"union_to_mesh\": %.6g, \"topology_ok\": %s}",
                      r.vdb.voxel, r.vdb.median_ms, r.vdb.p95_ms, r.vdb.triangles, r.vdb.mesh_to_union,
                      r.vdb.union_to_mesh, r.vdb.topology_ok ? "true" : "false");
        vdb = buf;
      }
      std::fprintf(f,
                   "    {\"sequence\": \"%s\", \"mode\": \"%s\", \"balls\": %zu, \"median_ms\": %.3f, \"p95_ms\": %.3f, "
                   "\"fresh_median_ms\": %.3f, \"allocations_per_frame\": %.0f, \"triangulation_reused_frames\": %d, "
                   "\"frames\": %d, \"same_as_fresh\": %s, \"identical_frames\": %d, \"max_vertex_offset\": %.6g, "
                   "\"groups\": %.0f, \"moved_groups\": %.0f, \"moved_ball_share\": %.4f, "
                   "\"mesh_to_union\": %.6g, \"union_to_mesh\": %.6g, \"topology_ok\": %s, %s}%s\n",
                   r.sequence.c_str(), r.mode.c_str(), r.balls, r.median_ms, r.p95_ms, r.fresh_median_ms,
                   r.allocations_per_frame, r.reused, r.frames, r.same ? "true" : "false", r.identical_frames, r.offset,
                   r.groups, r.moved_groups, r.moved_share, r.mesh_to_union, r.union_to_mesh,
                   r.topology_ok ? "true" : "false", vdb.c_str(),
                   k + 1 < rows.size() ? "," : "");
    }
    std::fprintf(f, "  ]\n}\n");
    if (std::fclose(f) != 0 || std::rename(tmp.c_str(), settings.json.c_str()) != 0) {
      std::fprintf(stderr, "bench_remesh: cannot write %s\n", settings.json.c_str());
      std::remove(tmp.c_str());
      return 4;
    }
  }
  for (const Row& r : rows)
    if (!r.same || !r.topology_ok) return 1;
  return 0;
}

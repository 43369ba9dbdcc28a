// SPDX-License-Identifier: GPL-3.0-or-later
#include "detail/mesh_self_check.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <string>

#include "detail/parallel.h"
#include "detail/union_find.h"

namespace ballmesh::detail {
namespace {

const char* fault_text(std::uint8_t f) {
  switch (f) {
    case kDuplicateEdge: return "two triangles run the same way along an edge";
    case kOpenEdge: return "an edge has a triangle on one side only (a hole)";
    case kPinched: return "the triangles around a vertex are not one disk";
  }
  return "";
}

std::string ball_name(std::uint32_t b) { return "ball " + std::to_string(b); }

std::string number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

}  // namespace

std::string manifold_failure(VertexFault fault, std::uint32_t ball) {
  return std::string("the mesh is not a closed oriented manifold: ") + fault_text(fault) + " on " + ball_name(ball);
}

std::string repeated_vertex_failure(std::uint32_t ball) {
  return "a triangle of " + ball_name(ball) + " repeats a vertex";
}

std::string sliver_failure(std::uint32_t ball, const Vec3& p0, const Vec3& p1, const Vec3& p2, double bound) {
  // Its edges say which kind: a needle (one edge far shorter) or a flat cap (three nearly
  // collinear corners far apart).
  return "a triangle of " + ball_name(ball) + " is a sliver (area " + number(triangle_area(p0, p1, p2)) + ", below " +
         number(bound) + "; edges " + number(glm::length(p1 - p0)) + ", " + number(glm::length(p2 - p1)) + ", " +
         number(glm::length(p0 - p2)) + ")";
}

bool check_shells(const std::vector<ShellSummary>& shells, const SelfCheckInput& in, SelfCheckResult& r,
                  const DescribeShell& describe) {
  auto fail = [&](std::string what) {
    r.ok = false;
    r.message = std::move(what);
    return false;
  };
  std::int64_t genus = 0;
  for (const ShellSummary& sh : shells) {
    if (sh.twice_chi % 4 != 0 || sh.twice_chi > 4)
      return fail("a shell through " + ball_name(sh.ball) + " has an impossible Euler characteristic");
    genus += (4 - sh.twice_chi) / 4;
    if (sh.volume > 0) ++r.outer_shells;
    else if (sh.volume < 0) ++r.inner_shells;
    else return fail("a shell through " + ball_name(sh.ball) + " encloses no volume");
  }
  r.genus = std::uint32_t(genus);
  Topology b = in.topology;
  if (in.voids_from_mesh) {
    b.voids = r.inner_shells;
    const std::int64_t b1 = std::int64_t(b.components) + std::int64_t(r.inner_shells) +
                            std::int64_t(in.filled_voids) - in.euler;
    if (b1 < 0) return fail("the tiles' complexes have a negative first Betti number");
    b.tunnels = std::uint32_t(b1);
  }
  if (r.outer_shells != b.components || r.inner_shells != b.voids || r.genus != b.tunnels) {
    // Name a ball of the smallest shell: the likeliest to be the wrong one.
    std::uint32_t smallest = 0;
    for (std::uint32_t sh = 1; sh < shells.size(); ++sh)
      if (std::fabs(shells[sh].volume) < std::fabs(shells[smallest].volume)) smallest = sh;
    // And what it is: its triangles, volume and width say whether it is a tiny void turned over.
    std::uint64_t shell_triangles = 0;
    Vec3 lo(HUGE_VAL), hi(-HUGE_VAL);
    if (!shells.empty()) describe(smallest, shell_triangles, lo, hi);
    return fail("the mesh has " + std::to_string(r.outer_shells) + " outer shells, " +
                std::to_string(r.inner_shells) + " inner shells and genus " + std::to_string(r.genus) +
                " where the union has " + std::to_string(b.components) + " components, " +
                std::to_string(b.voids) + " voids and " + std::to_string(b.tunnels) +
                " tunnels (smallest shell through " + ball_name(shells.empty() ? kNone : shells[smallest].ball) +
                ": " + std::to_string(shell_triangles) + " triangles, volume " +
                number(shells.empty() ? 0.0 : shells[smallest].volume) + ", " +
                number(shells.empty() ? 0.0 : glm::length(hi - lo)) + " across)");
  }
  return true;
}

SelfCheckResult check_built_mesh(const SelfCheckInput& in, const ContextHooks& hooks) {
  SelfCheckResult r;
  const std::vector<Vec3>& P = *in.positions;
  const std::vector<std::uint32_t>& T = *in.triangles;
  const std::vector<std::uint32_t>& TB = *in.triangle_ball;
  const std::vector<Ball>& balls = *in.balls;
  const std::size_t nv = P.size(), nt = T.size() / 3;
  auto fail = [&](std::string what) {
    r.ok = false;
    r.message = std::move(what);
    return r;
  };

  // 1. Every triangle: indices in range and distinct, not a sliver. In parallel, each block
  // noting its first bad triangle; the first of those is reported, whatever the threads.
  constexpr std::size_t kGrain = 4096;
  const std::size_t blocks = (nt + kGrain - 1) / kGrain;
  auto repeats_vertex = [&](const std::uint32_t* f) {
    return f[0] >= nv || f[1] >= nv || f[2] >= nv || f[0] == f[1] || f[1] == f[2] || f[0] == f[2];
  };
  auto area = [&](const std::uint32_t* f) { return triangle_area(P[f[0]], P[f[1]], P[f[2]]); };
  std::vector<std::size_t> first_bad(blocks, nt);
  parallel_for(hooks, blocks, 1, [&](std::size_t b0, std::size_t b1) {
    for (std::size_t b = b0; b < b1; ++b)
      for (std::size_t t = b * kGrain; t < std::min(nt, (b + 1) * kGrain); ++t) {
        const std::uint32_t* f = &T[3 * t];
        if (repeats_vertex(f) || !(area(f) >= sliver_area_bound(balls[TB[t]].r, in.diagonal))) {
          first_bad[b] = t;
          break;
        }
      }
  });
  for (const std::size_t t : first_bad) {
    if (t == nt) continue;
    const std::uint32_t* f = &T[3 * t];
    if (repeats_vertex(f)) return fail(repeated_vertex_failure(TB[t]));
    return fail(sliver_failure(TB[t], P[f[0]], P[f[1]], P[f[2]], sliver_area_bound(balls[TB[t]].r, in.diagonal)));
  }

  // 2. Half-edges by their first vertex: for triangle (a, b, c), a -> b with c the link
  // vertex, and so on around.
  std::vector<std::uint32_t> start(nv + 1, 0);
  for (const std::uint32_t v : T) ++start[v + 1];
  for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
  using Out = SelfCheckScratch::HalfEdge;
  SelfCheckScratch local;
  std::vector<Out>& half_edges = in.scratch ? in.scratch->out : local.out;
  half_edges.resize(T.size());  // every slot is written below
  Out* const out = half_edges.data();
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::uint32_t t = 0; t < nt; ++t)
      for (int k = 0; k < 3; ++k)
        out[fill[T[3 * t + k]]++] = {T[3 * t + (k + 1) % 3], T[3 * t + (k + 2) % 3]};
  }
  parallel_for(hooks, nv, kGrain, [&](std::size_t v0, std::size_t v1) {
    for (std::size_t v = v0; v < v1; ++v)
      std::sort(out + start[v], out + start[v + 1],
                [](const Out& x, const Out& y) { return x.to < y.to; });
  });
  // 3. Around every vertex: each edge once each way, and the link one cycle. A vertex's
  // half-edges are few (six or so): a scan finds one faster than a binary search.
  std::vector<std::uint8_t> fault(nv, kFine);
  auto find_out = [&](std::uint32_t from, std::uint32_t to) -> const Out* {
    for (std::uint32_t k = start[from]; k < start[from + 1]; ++k)
      if (out[k].to == to) return &out[k];
    return nullptr;
  };
  // Each edge's twin is looked up from its lower end only, and the twins found are counted:
  // all half-edges have one when twice that count is their number (a half-edge has at most
  // one twin, as no two run the same way).
  std::atomic<std::uint64_t> twins{0};
  parallel_for(hooks, nv, kGrain, [&](std::size_t v0, std::size_t v1) {
    std::uint64_t found = 0;
    for (std::size_t v = v0; v < v1; ++v) {
      const std::uint32_t s = start[v], e = start[v + 1];
      if (s == e) continue;
      std::uint8_t f = kFine;
      for (std::uint32_t k = s; k < e && f == kFine; ++k) {
        if (k + 1 < e && out[k].to == out[k + 1].to) f = kDuplicateEdge;
        else if (out[k].to > v) {
          if (find_out(out[k].to, std::uint32_t(v))) ++found;
          else f = kOpenEdge;
        }
      }
      if (f == kFine) {
        // Walk the link: from b to the link vertex c of (v, b, c), which must start the next
        // half-edge at v; one disk when the walk visits every half-edge before it closes.
        std::uint32_t steps = 0, at = s;
        do {
          const Out* next = find_out(std::uint32_t(v), out[at].link);
          if (!next) {
            f = kOpenEdge;
            break;
          }
          at = std::uint32_t(next - out);
          ++steps;
        } while (at != s && steps <= e - s);
        if (f == kFine && steps != e - s) f = kPinched;
      }
      fault[v] = f;
    }
    twins += found;
  });
  if (2 * twins.load() != T.size()) {
    // Some edge runs one way only from its upper end: find its vertices (only on failure).
    parallel_for(hooks, nv, kGrain, [&](std::size_t v0, std::size_t v1) {
      for (std::size_t v = v0; v < v1; ++v)
        for (std::uint32_t k = start[v]; k < start[v + 1] && fault[v] == kFine; ++k)
          if (out[k].to < v && !find_out(out[k].to, std::uint32_t(v))) fault[v] = kOpenEdge;
    });
  }
  for (std::size_t v = 0; v < nv; ++v)
    if (fault[v] != kFine) {
      std::size_t t = 0;  // a triangle at v, to name its ball
      while (T[3 * t] != v && T[3 * t + 1] != v && T[3 * t + 2] != v) ++t;
      return fail(manifold_failure(VertexFault(fault[v]), TB[t]));
    }

  if (!in.scratch || half_edges.capacity() * sizeof(Out) > SelfCheckScratch::kKeptBytes)
    std::vector<Out>().swap(half_edges);  // not needed below

  // 4. Shells: components over edges, each one's signed volume and Euler characteristic
  // (closed: E = 3F/2, so chi = V - F/2).
  UnionFind components(nv);
  for (std::size_t t = 0; t < nt; ++t) {
    components.unite(T[3 * t], T[3 * t + 1]);
    components.unite(T[3 * t], T[3 * t + 2]);
  }
  std::vector<std::uint32_t> shell_of(nv, kNone);
  std::vector<Vec3> shell_origin;  // a vertex of each shell: tiny shells far out keep their sign
  std::uint32_t shells = 0;
  for (std::uint32_t v = 0; v < nv; ++v)
    if (start[v + 1] > start[v]) {
      const std::uint32_t root = components.find(v);
      if (shell_of[root] == kNone) {
        shell_of[root] = shells++;
        shell_origin.push_back(P[root]);
      }
      shell_of[v] = shell_of[root];
    }
  std::vector<ShellSummary> summary(shells);
  for (std::uint32_t v = 0; v < nv; ++v)
    if (shell_of[v] != kNone) summary[shell_of[v]].twice_chi += 2;
  std::vector<std::uint8_t> named(shells, 0);
  for (std::size_t t = 0; t < nt; ++t) {
    const std::uint32_t* f = &T[3 * t];
    const std::uint32_t sh = shell_of[f[0]];
    const Vec3& o = shell_origin[sh];
    summary[sh].volume += glm::dot(P[f[0]] - o, glm::cross(P[f[1]] - o, P[f[2]] - o)) / 6.0;
    summary[sh].twice_chi -= 1;
    if (!named[sh]) {
      named[sh] = 1;
      summary[sh].ball = TB[t];
    }
  }
  check_shells(summary, in, r, [&](std::uint32_t shell, std::uint64_t& triangles, Vec3& lo, Vec3& hi) {
    for (std::size_t t = 0; t < nt; ++t)
      if (shell_of[T[3 * t]] == shell) {
        ++triangles;
        for (int k = 0; k < 3; ++k) {
          lo = glm::min(lo, P[T[3 * t + k]]);
          hi = glm::max(hi, P[T[3 * t + k]]);
        }
      }
  });
  return r;
}

std::uint32_t exposed_ball_without_triangle(const std::vector<std::uint8_t>& exposed,
                                            const std::vector<std::uint32_t>& triangle_ball) {
  std::vector<std::uint8_t> carried(exposed.size(), 0);
  for (const std::uint32_t ball : triangle_ball) carried[ball] = 1;
  for (std::size_t i = 0; i < exposed.size(); ++i)
    if (exposed[i] && !carried[i]) return std::uint32_t(i);
  return kNone;
}

}  // namespace ballmesh::detail

// SPDX-License-Identifier: GPL-3.0-or-later
// Tessellation of one exposed sphere patch (DESIGN.md §4): the sphere is projected
// stereographically from a covered pole, so the patch becomes a bounded planar domain whose
// boundary is the projected arc chords. CGAL's constrained Delaunay triangulation meshes it
// with the chords as constraints (never split, so both patches of an arc share its points),
// the domain is the odd-nesting region, and in tolerance mode interior points are added
// until every lifted triangle lies within the tolerance of the sphere.

#include "detail/patch_tessellation.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include <glm/geometric.hpp>

namespace ballmesh::detail {
namespace {

// In paper mode a triangle may stand for at most this much of the unit sphere beyond its
// flat self (about 60 degrees of arc): the seed's coarse faces, never a lid over a
// hemisphere.
constexpr double kPaperLiftGap = 0.5;

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
struct FaceInfo {
  int nesting = -1;
  // The corners the face had when it was found close enough to its sphere: later passes
  // skip it while it still has them. (CGAL reuses a face in place when it inserts a point
  // in it or flips an edge, so a flag alone would outlive the face it was set for.)
  const void* settled[3] = {nullptr, nullptr, nullptr};
  bool in_domain() const { return nesting % 2 == 1; }
};
using Vb = CGAL::Triangulation_vertex_base_with_info_2<std::uint32_t, K>;
using Fbi = CGAL::Triangulation_face_base_with_info_2<FaceInfo, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K, Fbi>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::No_constraint_intersection_tag>;
using Point2 = K::Point_2;
using Face_handle = Cdt::Face_handle;
using Vertex_handle = Cdt::Vertex_handle;

// Stereographic projection from the pole p̂ onto the plane through the centre orthogonal
// to it, in the right-handed frame (e1, e2, p̂); q is a unit vector.
struct Projection {
  Vec3 pole, e1, e2;

  explicit Projection(const Vec3& p) : pole(p) {
    const Vec3 helper = std::fabs(p.x) < 0.6 ? Vec3(1, 0, 0)
                        : std::fabs(p.y) < 0.6 ? Vec3(0, 1, 0)
                                               : Vec3(0, 0, 1);
    e1 = glm::normalize(glm::cross(helper, p));
    e2 = glm::cross(p, e1);
  }
  Point2 project(const Vec3& q) const {
    const double denom = 1.0 - glm::dot(q, pole);
    return {glm::dot(q, e1) / denom, glm::dot(q, e2) / denom};
  }
  Vec3 lift(double u, double v) const {
    const double s = u * u + v * v;
    return (2.0 * u * e1 + 2.0 * v * e2 + (s - 1.0) * pole) / (s + 1.0);
  }
};

// A point the refinement asks for.
struct Insert {
  Point2 p;
  double scale;  // size of the face or edge that asked for it
  // The face's centroid, tried when p (its circumcentre) lies between a chord and its arc,
  // inside a neighbour: else a big face by the boundary would never be split.
  bool has_fallback = false;
  Point2 fallback = Point2(0, 0);
};

}  // namespace

struct PatchScratch::Buffers {
  std::vector<Face_handle> border, next_border, stack, domain;
  std::vector<Vertex_handle> handles, interior;  // handles: every loop's, one after another
  std::vector<Insert> inserts;
  std::vector<std::array<std::uint32_t, 3>> patch;
};

PatchScratch::PatchScratch() = default;
PatchScratch::~PatchScratch() = default;
PatchScratch::PatchScratch(PatchScratch&&) noexcept = default;
PatchScratch& PatchScratch::operator=(PatchScratch&&) noexcept = default;

namespace {

// Nesting levels: the infinite region is 0, crossing a constraint adds one. Each region is
// flooded whole at the level it is first reached at, so the order of the flood (a stack
// here) does not change the levels.
void mark_nesting(Cdt& cdt, PatchScratch::Buffers& b) {
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->info().nesting = -1;
  b.border.assign(1, cdt.infinite_face());
  int level = 0;
  while (!b.border.empty()) {
    b.next_border.clear();
    for (Face_handle start : b.border) {
      if (start->info().nesting != -1) continue;
      b.stack.assign(1, start);
      start->info().nesting = level;
      while (!b.stack.empty()) {
        const Face_handle f = b.stack.back();
        b.stack.pop_back();
        for (int k = 0; k < 3; ++k) {
          const Face_handle nb = f->neighbor(k);
          if (nb->info().nesting != -1) continue;
          if (cdt.is_constrained({f, k})) {
            b.next_border.push_back(nb);
          } else {
            nb->info().nesting = level;
            b.stack.push_back(nb);
          }
        }
      }
    }
    b.border.swap(b.next_border);
    ++level;
  }
}

// Makes the chord (u, v) a constraint; false when it meets a constraint already there. Most
// chords are Delaunay edges already: those are marked here as CGAL's insert_constraint marks
// them first (both sides of the edge), without the stack (a deque) it builds on every call.
bool insert_chord(Cdt& cdt, Vertex_handle u, Vertex_handle v) {
  Face_handle f;
  int i;
  if (cdt.dimension() == 2 && cdt.is_edge(u, v, f, i)) {
    if (f->is_constrained(i)) return false;
    f->set_constraint(i, true);
    f->neighbor(i)->set_constraint(cdt.mirror_index(f, i), true);
    return true;
  }
  try {
    cdt.insert_constraint(u, v);
  } catch (const Cdt::Intersection_of_constraints_exception&) {
    return false;
  }
  return true;
}

// Largest distance between the flat triangle (a, b, c), corners on the unit sphere, and
// the sphere: 1 - min |x| over the triangle. The nearest point to the centre is the foot of
// the perpendicular when that lies inside, else the midpoint of an edge (a chord).
double unit_sagitta(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = glm::cross(b - a, c - a);
  const double nn = glm::dot(n, n);
  if (nn <= 0) return 0;
  const Vec3 foot = (glm::dot(a, n) / nn) * n;
  const bool inside = glm::dot(glm::cross(b - a, foot - a), n) >= 0 &&
                      glm::dot(glm::cross(c - b, foot - b), n) >= 0 &&
                      glm::dot(glm::cross(a - c, foot - c), n) >= 0;
  double nearest;
  if (inside) {
    nearest = glm::length(foot);
  } else {
    nearest = std::min({glm::length(0.5 * (a + b)), glm::length(0.5 * (b + c)),
                        glm::length(0.5 * (c + a))});
  }
  return 1.0 - nearest;
}

// How far the part of the sphere that planar triangle (a, b, c) stands for lies from the
// flat triangle through its lifted corners (qa, qb, qc), on the unit sphere, and where: the
// largest distance over the lifted centroid, edge midpoints and the triangle's point
// nearest the plane's origin (which lifts to the point farthest from the pole: a triangle
// over the origin stands for the far side of the sphere). The sagitta above bounds the other
// direction. A patch that covers most of its sphere can have all its corners by the pole,
// flat triangles close to the sphere near them while they stand for the whole far side: the
// sagitta is small, this gap is not.
struct LiftGap {
  double gap = 0;
  Point2 worst = Point2(0, 0);  // inside the triangle (pulled a tenth towards the centroid)
};
// Probes within `limit` of the flat point with their barycentric coordinates (an upper bound
// on their distance to the flat triangle) skip the exact distance: the verdict against
// `limit`, and the worst probe when one is over it, are those of the exact distances.
LiftGap lift_gap(const Projection& proj, const Point2& a, const Point2& b, const Point2& c,
                 const Vec3& qa, const Vec3& qb, const Vec3& qc, double limit) {
  const Point2 centroid = CGAL::centroid(a, b, c);
  const Vec3 nearest = closest_on_triangle(Vec3(0.0), Vec3(a.x(), a.y(), 0), Vec3(b.x(), b.y(), 0),
                                           Vec3(c.x(), c.y(), 0));
  // Barycentric coordinates of `nearest` (on the triangle, so each in [0, 1]).
  const double det = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
  double wb = 0, wc = 0;
  if (det != 0) {
    wb = ((nearest.x - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (nearest.y - a.y())) / det;
    wc = ((b.x() - a.x()) * (nearest.y - a.y()) - (nearest.x - a.x()) * (b.y() - a.y())) / det;
  }
  const Point2 probes[5] = {centroid, CGAL::midpoint(a, b), CGAL::midpoint(b, c), CGAL::midpoint(c, a),
                            Point2(nearest.x, nearest.y)};
  const Vec3 flat[5] = {(qa + qb + qc) / 3.0, 0.5 * (qa + qb), 0.5 * (qb + qc), 0.5 * (qc + qa),
                        (1.0 - wb - wc) * qa + wb * qb + wc * qc};
  LiftGap r;
  for (int k = 0; k < 5; ++k) {
    const Point2& p = probes[k];
    const Vec3 q = proj.lift(p.x(), p.y());
    const double bound = glm::length(q - flat[k]);
    const double gap = bound <= limit ? bound : glm::length(q - closest_on_triangle(q, qa, qb, qc));
    if (gap > r.gap) {
      r.gap = gap;
      r.worst = Point2(0.9 * p.x() + 0.1 * centroid.x(), 0.9 * p.y() + 0.1 * centroid.y());
    }
  }
  return r;
}

// How far the part of the unit sphere a planar triangle can stand for reaches from the plane
// through its lifted corners: the planar circumdisc lifts to the cap of that plane away from
// the pole, and the lifted triangle lies in it. 1 + s d for the plane n.x = d (|n| = 1),
// s = +1 when the pole is on the side n points to: over 1 when the cap holds the centre.
double far_cap_height(const Vec3& pole, const Vec3& qa, const Vec3& qb, const Vec3& qc) {
  const Vec3 n = glm::cross(qb - qa, qc - qa);
  const double len = glm::length(n);
  if (len <= 0) return 0;
  const Vec3 u = n / len;
  const double d = glm::dot(u, qa);
  return 1.0 + (glm::dot(u, pole) > d ? d : -d);
}

// Chords of the loops that cross another chord or pass through another boundary point, by
// exact predicates (only run when the triangulation refused the loops).
void find_crossing_chords(const std::vector<std::vector<std::uint32_t>>& loops,
                          const std::vector<Vec3>& positions, const Ball& ball, const Projection& proj,
                          PatchResult& result) {
  result.needs_finer_arcs = true;
  struct Chord {
    std::uint32_t a, b;
    K::Segment_2 s;
  };
  std::vector<Chord> chords;
  for (const auto& loop : loops)
    for (std::size_t k = 0; k < loop.size(); ++k) {
      const std::uint32_t a = loop[k], b = loop[(k + 1) % loop.size()];
      chords.push_back({a, b, K::Segment_2(proj.project(glm::normalize(positions[a] - ball.c)),
                                           proj.project(glm::normalize(positions[b] - ball.c)))});
    }
  // Sweep and prune: only chords whose bounding boxes overlap can meet (the boxes are of the
  // very doubles the exact predicates see, so the filter loses nothing). Loops of ten
  // thousand chords come from arcs refined many times.
  std::vector<CGAL::Bbox_2> box(chords.size());
  std::vector<std::uint32_t> by_x(chords.size());
  for (std::size_t x = 0; x < chords.size(); ++x) {
    box[x] = chords[x].s.bbox();
    by_x[x] = std::uint32_t(x);
  }
  std::sort(by_x.begin(), by_x.end(), [&](std::uint32_t u, std::uint32_t v) {
    return box[u].xmin() < box[v].xmin() || (box[u].xmin() == box[v].xmin() && u < v);
  });
  std::vector<std::uint8_t> bad(chords.size(), 0);
  for (std::size_t xi = 0; xi < by_x.size(); ++xi)
    for (std::size_t yi = xi + 1; yi < by_x.size() && box[by_x[yi]].xmin() <= box[by_x[xi]].xmax(); ++yi) {
      const std::size_t x = by_x[xi], y = by_x[yi];
      if (box[y].ymin() > box[x].ymax() || box[x].ymin() > box[y].ymax()) continue;
      const Chord &p = chords[x], &q = chords[y];
      const bool share = p.a == q.a || p.a == q.b || p.b == q.a || p.b == q.b;
      bool meet;
      if (share) {
        // Chords from one point meet elsewhere only when they overlap.
        meet = CGAL::collinear(p.s.source(), p.s.target(), q.s.source()) &&
               CGAL::collinear(p.s.source(), p.s.target(), q.s.target());
        if (meet) {
          // Collinear: they overlap when they leave the shared point the same way.
          const auto shared = (p.a == q.a || p.a == q.b) ? p.s.source() : p.s.target();
          const auto pf = (shared == p.s.source()) ? p.s.target() : p.s.source();
          const auto qf = (shared == q.s.source()) ? q.s.target() : q.s.source();
          meet = CGAL::angle(pf, shared, qf) == CGAL::ACUTE;
        }
      } else {
        meet = CGAL::do_intersect(p.s, q.s);
      }
      if (meet) bad[x] = bad[y] = 1;
    }
  for (std::size_t x = 0; x < chords.size(); ++x)
    if (bad[x]) result.bad_chords.emplace_back(chords[x].a, chords[x].b);
}

}  // namespace

Status tessellate_patch(const PatchRequest& request, const std::vector<Vec3>& positions,
                        PatchScratch& scratch, std::vector<Vec3>& new_points, std::vector<std::uint32_t>& triangles,
                        PatchResult& result) {
  result = PatchResult{};
  const Ball& ball = request.ball;
  const Projection proj(request.pole);
  if (!scratch.buffers) scratch.buffers = std::make_unique<PatchScratch::Buffers>();
  PatchScratch::Buffers& b = *scratch.buffers;
  Cdt cdt;

  // Boundary points, each inserted once; a second id at the same planar point means two
  // boundary points coincide and the patch cannot be meshed as given.
  for (const auto& loop : *request.loops) {
    if (loop.size() < 3) {  // two arcs of one chord each: they need a point between
      result.needs_finer_arcs = true;
      return Status::success();
    }
  }
  // A patch's boundary points lie anywhere in `positions` and in the boundary balls' lists
  // (their arcs are numbered by ball pair): fetch them all at once, so that their cache
  // misses overlap instead of each stalling one point's insertion (a fifth of this function's
  // time on the loose 100k union).
  const BoundaryBalls& members = *request.boundary_balls;
  for (const auto& loop : *request.loops)
    for (const std::uint32_t id : loop) {
      __builtin_prefetch(&positions[id]);
      if (id < members.size()) __builtin_prefetch(&members.offsets[id]);
    }
  b.handles.clear();
  for (const auto& loop : *request.loops) {
    const std::size_t first = b.handles.size();
    for (std::size_t k = 0; k < loop.size(); ++k) {
      const std::uint32_t id = loop[k];
      if (id < members.size()) __builtin_prefetch(members.begin(id));  // read by the refinement
      const Vec3 q = glm::normalize(positions[id] - ball.c);
      const std::size_t before = cdt.number_of_vertices();
      const Vertex_handle v = cdt.insert(proj.project(q));
      if (cdt.number_of_vertices() > before) v->info() = id;
      else if (v->info() != id)
        return {StatusCode::Internal, "two boundary points of a patch coincide"};
      b.handles.push_back(v);
      if (k > 0 && !insert_chord(cdt, b.handles[b.handles.size() - 2], v)) {
        find_crossing_chords(*request.loops, positions, ball, proj, result);
        return Status::success();
      }
    }
    if (!insert_chord(cdt, b.handles.back(), b.handles[first])) {
      find_crossing_chords(*request.loops, positions, ball, proj, result);
      return Status::success();
    }
  }
  // A constraint through another boundary point would have split it: detect by count.
  std::size_t boundary_points = 0;
  for (const auto& loop : *request.loops) boundary_points += loop.size();
  if (cdt.number_of_vertices() != boundary_points) {
    find_crossing_chords(*request.loops, positions, ball, proj, result);
    return Status::success();
  }
  mark_nesting(cdt, b);

  // Each loop must have the domain on its right in the plane (the projection reverses the
  // sphere's orientation, on which the exposed side is on the left). A loop that does not
  // sits in the sliver between another loop's chord and its arc: sample the arcs finer.
  std::size_t loop_first = 0;
  for (const auto& loop : *request.loops) {
    const Vertex_handle* handles = b.handles.data() + loop_first;
    loop_first += loop.size();
    for (std::size_t k = 0; k < loop.size(); ++k) {
      const Vertex_handle u = handles[k], v = handles[(k + 1) % loop.size()];
      Face_handle f;
      int i;
      if (!cdt.is_edge(u, v, f, i))
        return {StatusCode::Internal, "a loop chord is missing from the patch triangulation"};
      // f holds the edge as (ccw(i), cw(i)) counter-clockwise: it is on the left of u -> v
      // when that is its order.
      const bool f_left = f->vertex(Cdt::ccw(i)) == u;
      const Face_handle left = f_left ? f : f->neighbor(i);
      const Face_handle right = f_left ? f->neighbor(i) : f;
      if (left->info().in_domain() || !right->info().in_domain()) {
        result.needs_finer_arcs = true;
        return Status::success();
      }
    }
  }

  // Refinement. A triangle or an interior edge whose corners all lie on one circle (i, j)
  // lies flat in that circle's plane, where the patch of ball j may use it too: split it,
  // in both modes. In tolerance mode also split every triangle farther than the tolerance
  // from the sphere.
  const double unit_tol =
      request.mode == MeshMode::Tolerance ? request.tolerance / ball.r : HUGE_VAL;
  auto on_boundary = [&](Vertex_handle v) { return v->info() < members.size(); };
  auto share_circle = [&](Vertex_handle u, Vertex_handle v) {
    if (!on_boundary(u) || !on_boundary(v)) return false;
    const std::uint32_t *b0 = members.begin(v->info()), *b1 = members.end(v->info());
    for (const std::uint32_t* x = members.begin(u->info()); x != members.end(u->info()); ++x)
      if (*x != request.ball_id && std::binary_search(b0, b1, *x)) return true;
    return false;
  };
  // All three on one circle (i, j): pairwise sharing is not enough, the corners of a small
  // triangular patch share a different circle along each side.
  auto share_one_circle = [&](Vertex_handle u, Vertex_handle v, Vertex_handle w) {
    if (!on_boundary(u) || !on_boundary(v) || !on_boundary(w)) return false;
    for (const std::uint32_t* x = members.begin(u->info()); x != members.end(u->info()); ++x)
      if (*x != request.ball_id && std::binary_search(members.begin(v->info()), members.end(v->info()), *x) &&
          std::binary_search(members.begin(w->info()), members.end(w->info()), *x))
        return true;
    return false;
  };
  auto covered = [&](const Vec3& q) {
    const Vec3 x = ball.c + ball.r * q;
    for (const Ball& nb : *request.neighbours)
      if (glm::dot(x - nb.c, x - nb.c) < nb.r * nb.r) return true;
    return false;
  };
  std::vector<Insert>& inserts = b.inserts;
  auto is_settled = [](Face_handle f) {
    for (int k = 0; k < 3; ++k)
      if (f->info().settled[k] != &*f->vertex(k)) return false;
    return true;
  };
  for (int pass = 0; pass < 64; ++pass) {
    inserts.clear();
    for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
      if (!f->info().in_domain() || is_settled(f)) continue;
      const Point2 &a = f->vertex(0)->point(), &b = f->vertex(1)->point(),
                   &c = f->vertex(2)->point();
      const bool flat = share_one_circle(f->vertex(0), f->vertex(1), f->vertex(2));
      if (!flat) {
        const Vec3 qa = proj.lift(a.x(), a.y()), qb = proj.lift(b.x(), b.y()),
                   qc = proj.lift(c.x(), c.y());
        const bool sagitta_ok = unit_tol == HUGE_VAL || unit_sagitta(qa, qb, qc) <= unit_tol;
        if (sagitta_ok) {
          const LiftGap gap = lift_gap(proj, a, b, c, qa, qb, qc, std::min(unit_tol, kPaperLiftGap));
          // A ball not much bigger than the tolerance (tau >= r/2) passes the sagitta with a
          // plane close to its centre, and the probes can miss the far side of what such a
          // face stands for: bound the whole of it by its cap. (Below that, the sagitta keeps
          // faces small and the cap adds nothing.)
          const bool cap_ok = unit_tol < kPaperLiftGap || far_cap_height(proj.pole, qa, qb, qc) <= unit_tol;
          if (gap.gap <= std::min(unit_tol, kPaperLiftGap) && cap_ok) {
            for (int k = 0; k < 3; ++k) f->info().settled[k] = &*f->vertex(k);
            continue;
          }
          // Split where the face strays most from the sphere it stands for; a face whose cap
          // is too tall splits below, at its planar circumcentre or else its centroid.
          if (gap.gap > std::min(unit_tol, kPaperLiftGap)) {
            inserts.push_back({gap.worst, std::sqrt(CGAL::squared_radius(a, b, c)), false, gap.worst});
            continue;
          }
        }
      }
      // The planar circumcentre when it falls inside the domain away from the
      // constraints, else the centroid (always inside this face).
      Point2 p = CGAL::circumcenter(a, b, c);
      Cdt::Locate_type lt;
      int li;
      const Face_handle at = cdt.locate(p, lt, li, f);
      const bool usable = !flat && ((lt == Cdt::FACE && at->info().in_domain()) ||
                                    (lt == Cdt::EDGE && !cdt.is_constrained({at, li}) &&
                                     at->info().in_domain()));
      const Point2 centroid = CGAL::centroid(a, b, c);
      inserts.push_back({usable ? p : centroid, std::sqrt(CGAL::squared_radius(a, b, c)), usable, centroid});
    }
    for (auto e = cdt.finite_edges_begin(); e != cdt.finite_edges_end(); ++e) {
      const Face_handle f = e->first;
      const int k = e->second;
      if (cdt.is_constrained(*e) || !f->info().in_domain() || !f->neighbor(k)->info().in_domain())
        continue;
      const Vertex_handle u = f->vertex(Cdt::cw(k)), v = f->vertex(Cdt::ccw(k));
      if (!share_circle(u, v)) continue;
      inserts.push_back({CGAL::midpoint(u->point(), v->point()),
                         std::sqrt(CGAL::squared_distance(u->point(), v->point()))});
    }
    if (inserts.empty()) break;
    // Insert in a canonical order: the triangulation's own storage order is not one.
    std::sort(inserts.begin(), inserts.end(), [](const Insert& x, const Insert& y) {
      return x.p.x() != y.p.x() ? x.p.x() < y.p.x() : x.p.y() < y.p.y();
    });
    if (cdt.number_of_vertices() + inserts.size() > request.max_points)
      return {StatusCode::InvalidArgument,
              "the tolerance asks for more triangles than max_triangles allows"};
    std::size_t inserted = 0;
    for (const Insert& ins : inserts) {
      Point2 p = ins.p;
      if (ins.has_fallback && covered(proj.lift(p.x(), p.y()))) p = ins.fallback;
      Cdt::Locate_type lt;
      int li;
      const Face_handle at = cdt.locate(p, lt, li);
      if (lt == Cdt::VERTEX) continue;
      if (lt == Cdt::EDGE && cdt.is_constrained({at, li})) continue;
      // Neighbouring faces that are nearly cocircular ask for nearly the same point:
      // insert it once.
      bool crowded = false;
      for (int k = 0; k < 3 && !crowded; ++k)
        if (!cdt.is_infinite(at->vertex(k)))
          crowded = CGAL::squared_distance(p, at->vertex(k)->point()) <
                    1e-4 * ins.scale * ins.scale;
      if (crowded) continue;
      // Between a chord and its arc the polygon is wider than the exposed region: a point
      // there would lie inside a neighbour, off the union's boundary.
      if (covered(proj.lift(p.x(), p.y()))) continue;
      const Vertex_handle v = cdt.insert(p, lt, at, li);
      v->info() = 0xFFFFFFFEu;  // interior point, numbered below
      ++inserted;
    }
    // Every point asked for was refused: the triangulation is as it was, so every later pass
    // would ask for the same points and refuse them again.
    if (inserted == 0) break;
    mark_nesting(cdt, b);
  }

  // Interior points: lift and number them in a canonical order (by planar position).
  std::vector<Vertex_handle>& interior = b.interior;
  interior.clear();
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v)
    if (v->info() == 0xFFFFFFFEu) interior.push_back(v);
  std::sort(interior.begin(), interior.end(), [](Vertex_handle x, Vertex_handle y) {
    return x->point().x() != y->point().x() ? x->point().x() < y->point().x()
                                            : x->point().y() < y->point().y();
  });
  for (const Vertex_handle v : interior) {
    v->info() = kNewPointBase + std::uint32_t(new_points.size());
    new_points.push_back(ball.c + ball.r * proj.lift(v->point().x(), v->point().y()));
  }

  // Counter-clockwise in the (e1, e2) plane faces into the ball (e1 × e2 = pole, and the
  // plane's origin maps to -pole): emit each triangle reversed so it faces outwards. Each
  // starts at its smallest index and the patch's triangles are sorted, again for a
  // canonical order.
  std::vector<Face_handle>& domain = b.domain;
  std::vector<std::array<std::uint32_t, 3>>& patch = b.patch;
  domain.clear();
  patch.clear();
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (!f->info().in_domain()) continue;
    domain.push_back(f);
    std::array<std::uint32_t, 3> t = {f->vertex(0)->info(), f->vertex(2)->info(), f->vertex(1)->info()};
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    patch.push_back(t);
  }
  std::sort(patch.begin(), patch.end());
  for (const auto& t : patch) triangles.insert(triangles.end(), t.begin(), t.end());

  // Connected exposed regions: faces of the domain joined across unconstrained edges.
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->info().nesting *= 2;
  // After doubling, in-domain faces have nesting ≡ 2 (mod 4); mark visited by adding 1.
  for (const Face_handle seed : domain) {
    if (seed->info().nesting % 2 != 0) continue;
    ++result.components;
    b.stack.assign(1, seed);
    seed->info().nesting += 1;
    while (!b.stack.empty()) {
      const Face_handle f = b.stack.back();
      b.stack.pop_back();
      for (int k = 0; k < 3; ++k) {
        if (cdt.is_constrained({f, k})) continue;
        const Face_handle nb = f->neighbor(k);
        if (cdt.is_infinite(nb) || nb->info().nesting % 2 != 0) continue;
        nb->info().nesting += 1;
        b.stack.push_back(nb);
      }
    }
  }
  return Status::success();
}

}  // namespace ballmesh::detail

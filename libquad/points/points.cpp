#include "points/points.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "core/box_tree.hpp"
#include "core/error.hpp"
#include "points/curve_edges.hpp"

namespace lq {
namespace {

using points_detail::CurveEdges;
namespace bgi = box_tree::bgi;
// A point as a small cube, the index's box: points of a flat surface parallel
// to the axes would have boxes of zero volume, and the R-tree's split
// heuristics, which compare volumes, would then build overlapping nodes.
using PointEntry = box_tree::BoxEntry;
using PointTree = bgi::rtree<PointEntry, bgi::quadratic<16>>;

// A curve point stays this far (in edge parameter) from the edge's ends: the
// remesher splits the edge there, and a split at an end would be a zero edge.
constexpr double kMinEdgeParameter = 1e-6;
// A direction within 45 degrees of a curve's tangent runs along the curve; one
// within 45 degrees of the way back to the parent leads back onto it.
constexpr double kCos45 = 0.70710678118654752;
// At a corner, a direction closer than 10 degrees (its sine) to a curve edge
// runs along the curve.
constexpr double kNearCurveSine = 0.17364817766693035;

bool is_feature(const Model& model, EdgeHandle e) { return model.is_curve(e) || model.mesh.is_boundary(e); }

// The three halfedges of a face, h[k] ending at its k-th vertex (circulator order).
std::array<HalfedgeHandle, 3> face_halfedges(const TriMesh& mesh, FaceHandle f) {
  const HalfedgeHandle h0 = mesh.halfedge_handle(f);
  const HalfedgeHandle h1 = mesh.next_halfedge_handle(h0);
  return {h0, h1, mesh.next_halfedge_handle(h1)};
}

struct Triangle {
  Vec3 p[3];
  Vec3 n;             // unit normal
  double area2 = 0;   // twice the area

  Triangle(const TriMesh& mesh, FaceHandle f) {
    const auto h = face_halfedges(mesh, f);
    for (int k = 0; k < 3; ++k) p[k] = mesh.point(mesh.to_vertex_handle(h[k]));
    const Vec3 c = OpenMesh::cross(p[1] - p[0], p[2] - p[0]);
    area2 = c.norm();
    n = area2 > 0 ? c / area2 : Vec3(0, 0, 0);
  }
  // Barycentric coordinates of x (projected onto the plane).
  Vec3 bary(const Vec3& x) const {
    Vec3 b;
    for (int k = 0; k < 3; ++k)
      b[k] = OpenMesh::dot(OpenMesh::cross(p[(k + 2) % 3] - p[(k + 1) % 3], x - p[(k + 1) % 3]), n) / area2;
    return b;
  }
  // Change of the barycentric coordinates along the tangent vector u.
  Vec3 bary_change(const Vec3& u) const {
    Vec3 b;
    for (int k = 0; k < 3; ++k) b[k] = OpenMesh::dot(OpenMesh::cross(p[(k + 2) % 3] - p[(k + 1) % 3], u), n) / area2;
    return b;
  }
  Vec3 at(const Vec3& b) const { return b[0] * p[0] + b[1] * p[1] + b[2] * p[2]; }
};

// Coordinates rounded onto the triangle: tiny negatives to 0, sum 1.
Vec3 clamp_bary(Vec3 b) {
  for (int k = 0; k < 3; ++k) b[k] = std::max(b[k], 0.0);
  const double sum = b[0] + b[1] + b[2];
  return sum > 0 ? b / sum : Vec3(1, 1, 1) / 3;
}

enum class WalkStatus { found, left_surface, failed };

struct WalkResult {
  WalkStatus status = WalkStatus::failed;
  FaceHandle face;
  Vec3 bary;
  int triangles = 0;
};

// Section 3.2.1: the point of T0 at distance h from p on the circle in the
// plane of the direction d and the normal n of p's face f, found by walking
// the section of T0 by that plane from p in direction d, triangle by
// triangle, until it leaves the sphere of radius h. The walk stops at curve
// and boundary edges: a point never crosses onto another surface.
WalkResult walk(const Model& model, FaceHandle f, const Vec3& p, const Vec3& d, double h, int max_triangles) {
  const TriMesh& mesh = model.mesh;
  WalkResult result;
  Triangle tri(mesh, f);
  const Vec3 m = OpenMesh::cross(d, tri.n);  // normal of the cutting plane
  if (!(tri.area2 > 0) || !(m.norm() > 0.5)) return result;
  Vec3 q = p, u = d;
  int entered = -1;  // the vertex opposite the edge the walk came in through: never left through again
  for (result.triangles = 1; result.triangles <= max_triangles; ++result.triangles) {
    const Vec3 beta = tri.bary(q), delta = tri.bary_change(u);
    double s_exit = HUGE_VAL;
    int exit = -1;
    for (int k = 0; k < 3; ++k) {
      if (!(delta[k] < 0) || k == entered) continue;
      const double s = std::max(-beta[k] / delta[k], 0.0);
      if (s < s_exit) s_exit = s, exit = k;
    }
    // The far root of |q + s u - p| = h; q is inside the sphere.
    const Vec3 w = q - p;
    const double b = OpenMesh::dot(u, w), c = OpenMesh::sqrnorm(w) - h * h;
    const double s_circle = -b + std::sqrt(std::max(b * b - c, 0.0));
    if (s_circle <= s_exit) {
      result.status = WalkStatus::found;
      result.face = f;
      result.bary = clamp_bary(beta + s_circle * delta);
      return result;
    }
    if (exit < 0) return result;
    const HalfedgeHandle crossed = face_halfedges(mesh, f)[(exit + 2) % 3];
    if (is_feature(model, mesh.edge_handle(crossed))) {
      result.status = WalkStatus::left_surface;
      return result;
    }
    Vec3 on_edge = beta + s_exit * delta;
    on_edge[exit] = 0;
    q = tri.at(clamp_bary(on_edge));
    const HalfedgeHandle entry = mesh.opposite_halfedge_handle(crossed);
    const Vec3 previous = u;
    f = mesh.face_handle(entry);
    tri = Triangle(mesh, f);
    // The section's direction in the new triangle: along plane x plane,
    // pointing away from the crossed edge.
    u = OpenMesh::cross(m, tri.n);
    const Vec3 inward = OpenMesh::cross(tri.n, mesh.point(mesh.to_vertex_handle(entry)) -
                                                   mesh.point(mesh.from_vertex_handle(entry)));
    const double l = u.norm();
    if (!(tri.area2 > 0) || !(l > 1e-9)) return result;
    u /= l;
    // A section along the crossed edge itself (a walk along a mesh edge)
    // keeps going the way it went. Both are cosines: no length scale.
    const double inward_length = inward.norm();
    double side = inward_length > 0 ? OpenMesh::dot(u, inward) / inward_length : 0;
    if (!(std::fabs(side) > 1e-9)) side = OpenMesh::dot(u, previous);
    if (!(std::fabs(side) > 1e-9)) return result;
    if (side < 0) u = -u;
    const auto h = face_halfedges(mesh, f);
    for (int k = 0; k < 3; ++k)
      if (h[(k + 2) % 3] == entry) entered = k;
  }
  result.triangles = max_triangles;
  return result;
}

// What the front needs of a point to spawn from it: the faces it lies in,
// with its barycentric coordinates there and the directions it may take.
struct Spawn {
  FaceHandle face;
  Vec3 bary;
  Vec3 direction;
};

class Front {
 public:
  Front(const Model& t0, const CrossField& cross, const SizeField& size, const PointOptions& options,
        PointReport& report)
      : t0_(t0), mesh_(t0.mesh), cross_(cross), size_(size), options_(options), report_(report),
        edges_(t0), trees_(std::max(t0.num_surfaces, 1)) {}

  PointSet run() {
    sample_curves();
    set_.num_curve_points = static_cast<int>(set_.points.size());
    for (int i = 0; i < set_.num_curve_points; ++i) index_curve_point(i);
    seed_closed_components();
    find_tips();
    const long long limit = options_.max_points > 0 ? options_.max_points : automatic_limit();
    // The FIFO queue of point indices: every point is pushed once (a seed,
    // or when accepted) and never removed; `head` is its front.
    std::vector<int> queue = seeds_;
    queue.reserve(queue.size() + static_cast<std::size_t>(std::min<long long>(limit, 1 << 24)));
    std::vector<Spawn> spawns;
    for (std::size_t head = 0;; ++head) {
      if (head == queue.size()) {
        // The front is done: a tip it never reached starts a front of its own.
        const int tip = place_unreached_tip();
        if (tip < 0) break;
        queue.push_back(tip);
      }
      const int i = queue[head];
      spawns_of(i, spawns);
      for (const Spawn& s : spawns) {
        const int accepted = try_candidate(i, s);
        if (accepted < 0) continue;
        if (report_.surface_points > limit)
          throw MeshingError("points: more than " + std::to_string(limit) + " surface points (the bound of the area)");
        queue.push_back(accepted);
      }
    }
    relax();
    return std::move(set_);
  }

 private:
  // --- curves (section 3.1) ---

  int add_corner(VertexHandle v) {
    GeneratedPoint p;
    p.kind = PointKind::corner;
    p.vertex = v;
    p.position = mesh_.point(v);
    p.label = 0;  // every curve has an even count: all corners can share one label
    set_.points.push_back(p);
    ++report_.corner_points;
    return static_cast<int>(set_.points.size()) - 1;
  }

  // Queues point i once.
  void seed(int i) {
    if (static_cast<int>(seeded_.size()) <= i) seeded_.resize(i + 1, 0);
    if (!seeded_[i]) seeds_.push_back(i), seeded_[i] = 1;
  }

  int corner_point(int model_vertex) {
    int& index = corner_index_[model_vertex];
    if (index < 0) index = add_corner(edges_.representative(model_vertex));
    return index;
  }

  void sample_curves() {
    corner_index_.assign(t0_.num_model_vertices, -1);
    // Corners first, in corner id order (a corner need not end any curve).
    std::vector<std::pair<int, int>> corners;
    for (auto v : mesh_.vertices())
      if (!v.deleted() && t0_.is_corner(v)) corners.emplace_back(t0_.corner(v), t0_.model_vertex(v));
    std::sort(corners.begin(), corners.end());
    for (const auto& c : corners)
      if (corner_index_[c.second] < 0) corner_point(c.second);
    for (std::size_t id = 0; id < t0_.curves.size(); ++id) sample_curve(static_cast<int>(id));
    // Corners at the end of no curve spawn too, after the curves.
    for (std::size_t i = 0; i < set_.points.size(); ++i)
      if (set_.points[i].kind == PointKind::corner) seed(static_cast<int>(i));
  }

  // Integral of 1/h over an edge of length l where h goes linearly from h0 to h1.
  static double inverse_size_integral(double l, double h0, double h1) {
    const double dh = h1 - h0;
    return std::fabs(dh) < 1e-9 * h0 ? l / h0 : l * std::log(h1 / h0) / dh;
  }
  // The fraction of that edge where the integral reaches `part` (the
  // middle of an edge of zero length).
  static double inverse_size_fraction(double part, double l, double h0, double h1) {
    const double dh = h1 - h0;
    if (!(l > 0)) return 0.5;
    return std::fabs(dh) < 1e-9 * h0 ? part * h0 / l : h0 / dh * std::expm1(part * dh / l);
  }

  void sample_curve(int id) {
    const std::vector<int>& chain = t0_.curves[id].vertices;
    if (chain.size() < 2) return;
    const bool closed = t0_.curves[id].closed();
    const VertexHandle first = edges_.representative(chain.front());
    const bool from_corner = t0_.is_corner(first);
    const std::size_t n_edges = chain.size() - 1;
    std::vector<double> cumulative(n_edges + 1, 0.0), h(chain.size());
    for (std::size_t k = 0; k < chain.size(); ++k) h[k] = size_.at(edges_.representative(chain[k]));
    std::vector<double> length(n_edges);
    for (std::size_t k = 0; k < n_edges; ++k) {
      length[k] = (mesh_.point(edges_.representative(chain[k + 1])) - mesh_.point(edges_.representative(chain[k])))
                      .norm();
      cumulative[k + 1] = cumulative[k] + inverse_size_integral(length[k], h[k], h[k + 1]);
    }
    const double total = cumulative.back();
    // Section 3.1: the count rounded to an even number, at least 2.
    const int segments = 2 * std::max(1, static_cast<int>(std::min(std::round(total / 2), 5e8)));
    // An open curve (or a loop through a corner) has its ends as points and
    // segments - 1 points between; a loop without a corner gets `segments`
    // points, the first half a segment from its start.
    const bool ends_are_points = !closed || from_corner;
    if (ends_are_points) seed(corner_point(chain.front()));
    const int count = ends_are_points ? segments - 1 : segments;
    std::size_t edge = 0;
    for (int k = 1; k <= count; ++k) {
      const double target = total * (ends_are_points ? k : k - 0.5) / segments;
      while (edge + 1 < n_edges && cumulative[edge + 1] <= target) ++edge;
      const double s = inverse_size_fraction(target - cumulative[edge], length[edge], h[edge], h[edge + 1]);
      add_curve_point(id, chain[edge], chain[edge + 1], std::clamp(s, kMinEdgeParameter, 1 - kMinEdgeParameter),
                      ends_are_points ? k % 2 : (k - 1) % 2);
    }
    if (ends_are_points && !closed) seed(corner_point(chain.back()));
  }

  void add_curve_point(int curve, int from, int to, double s, int label) {
    const EdgeHandle e = edges_.canonical(from, to);
    if (!e.is_valid()) throw InputError("points: curve " + std::to_string(curve) + " has no mesh edge " +
                                        std::to_string(from) + "-" + std::to_string(to));
    const HalfedgeHandle h = mesh_.halfedge_handle(e, 0);
    GeneratedPoint p;
    p.kind = PointKind::curve;
    p.edge = e;
    p.t = t0_.model_vertex(mesh_.from_vertex_handle(h)) == from ? s : 1 - s;
    const Vec3 a = mesh_.point(mesh_.from_vertex_handle(h)), b = mesh_.point(mesh_.to_vertex_handle(h));
    p.position = a + p.t * (b - a);
    p.curve = curve;
    p.label = label;
    set_.points.push_back(p);
    seed(static_cast<int>(set_.points.size()) - 1);
    ++report_.curve_points;
  }

  // A part of a surface that no curve or boundary touches (a sphere, a
  // torus) has no curve point to start from: it gets one seed point, label
  // 0 and no parent, at the centroid of its largest triangle.
  void seed_closed_components() {
    std::vector<char> seen(mesh_.n_faces(), 0);
    std::vector<FaceHandle> stack;
    for (auto start : mesh_.faces()) {
      if (start.deleted() || seen[start.idx()]) continue;
      bool touches_feature = false;
      FaceHandle largest = start;
      double largest_area = -1;
      seen[start.idx()] = 1;
      stack.assign(1, start);
      while (!stack.empty()) {  // each face is pushed once
        const FaceHandle f = stack.back();
        stack.pop_back();
        const double area = mesh_.calc_face_area(f);
        if (area > largest_area) largest_area = area, largest = f;
        for (auto h : mesh_.fh_range(f)) {
          if (is_feature(t0_, h.edge())) {
            touches_feature = true;
            continue;
          }
          const FaceHandle g = h.opp().face();
          if (g.is_valid() && !seen[g.idx()]) seen[g.idx()] = 1, stack.push_back(g);
        }
      }
      if (touches_feature || !(largest_area > 0)) continue;
      GeneratedPoint p;
      p.kind = PointKind::surface;
      p.face = largest;
      p.bary = Vec3(1, 1, 1) / 3;
      p.position = point_on_face(mesh_, p.face, p.bary);
      p.surface = t0_.surface(p.face);
      const int index = static_cast<int>(set_.points.size());
      set_.points.push_back(p);
      trees_.at(p.surface).insert(entry(index));
      seed(index);
      ++report_.surface_points, ++report_.seed_points;
    }
  }

  // --- spawning ---

  // Faces around a corner or curve point, on every sheet, with the point's
  // barycentric coordinates there.
  template <class F>
  void for_each_face_of_curve_point(const GeneratedPoint& p, F&& f) const {
    if (p.kind == PointKind::corner) return for_each_face_at(p.vertex, f);
    const HalfedgeHandle h = mesh_.halfedge_handle(p.edge, 0);
    const int from = t0_.model_vertex(mesh_.from_vertex_handle(h)), to = t0_.model_vertex(mesh_.to_vertex_handle(h));
    for (EdgeHandle e : edges_.sheets(from, to))
      for (int side = 0; side < 2; ++side) {
        const FaceHandle face = mesh_.face_handle(mesh_.halfedge_handle(e, side));
        if (!face.is_valid()) continue;
        Vec3 b(0, 0, 0);
        int k = 0;
        for (auto v : mesh_.fv_range(face)) {
          const int m = t0_.model_vertex(v);
          b[k++] = m == from ? 1 - p.t : m == to ? p.t : 0;
        }
        f(face, b);
      }
  }

  // Faces around vertex v (every copy), with v's barycentric coordinates there.
  template <class F>
  void for_each_face_at(VertexHandle v, F&& f) const {
    t0_.for_each_copy(v, [&](VertexHandle c) {
      for (auto face : mesh_.vf_range(c)) {
        Vec3 b(0, 0, 0);
        int k = 0;
        for (auto u : face.vertices()) b[k++] = u == c ? 1 : 0;
        f(FaceHandle(face), b);
      }
    });
  }

  // The T0 vertex a surface point lies exactly on (a tip's point), or none.
  VertexHandle vertex_at(const GeneratedPoint& p) const {
    int k = 0;
    for (auto v : mesh_.fv_range(p.face))
      if (p.bary[k++] == 1) return v;
    return VertexHandle();
  }

  // The surfaces around curve or corner point i.
  std::vector<int> surfaces_of_curve_point(int i) const {
    std::vector<int> surfaces;
    for_each_face_of_curve_point(set_.points[i], [&](FaceHandle f, const Vec3&) {
      const int s = t0_.surface(f);
      if (std::find(surfaces.begin(), surfaces.end(), s) == surfaces.end()) surfaces.push_back(s);
    });
    return surfaces;
  }

  void index_curve_point(int i) {
    for (int s : surfaces_of_curve_point(i)) trees_.at(s).insert(entry(i));
  }

  void spawns_of(int i, std::vector<Spawn>& spawns) const {
    const GeneratedPoint& p = set_.points[i];
    spawns.clear();
    if (p.kind == PointKind::surface) {
      // The direction back to the parent leads onto the parent: not walked.
      Vec3 back(0, 0, 0);
      if (p.parent >= 0) back = set_.points[p.parent].position - p.position;
      const double back_norm = back.norm();
      auto spawn = [&](FaceHandle f, const Vec3& b, const Vec3& d) {
        if (OpenMesh::dot(d, back) > kCos45 * back_norm) ++report_.skipped_directions;
        else spawns.push_back({f, b, d});
      };
      const VertexHandle v = vertex_at(p);
      if (!v.is_valid()) {
        const Cross c = cross_.cross_at(p.face, p.bary);
        for (const Vec3& d : {c.first, c.second, -c.first, -c.second}) spawn(p.face, p.bary, d);
        return;
      }
      // On a vertex, as from a corner: each face's directions inside its wedge.
      for_each_face_at(v, [&](FaceHandle f, const Vec3& b) {
        const Cross c = cross_.cross_at(f, b);
        for (const Vec3& d : {c.first, c.second, -c.first, -c.second}) {
          if (enters_wedge(v, f, d)) spawn(f, b, d);
          else ++report_.skipped_directions;
        }
      });
      return;
    }
    for_each_face_of_curve_point(p, [&](FaceHandle f, const Vec3& b) {
      const Cross c = cross_.cross_at(f, b);
      for (const Vec3& d : {c.first, c.second, -c.first, -c.second}) {
        if (enters_face(p, f, d)) spawns.push_back({f, b, d});
        else ++report_.skipped_directions;
      }
    });
  }

  // Whether direction d (tangent to face f) leaves a curve or corner point
  // into f without running along a curve.
  bool enters_face(const GeneratedPoint& p, FaceHandle f, const Vec3& d) const {
    const auto h = face_halfedges(mesh_, f);
    if (p.kind == PointKind::curve) {
      const HalfedgeHandle ref = mesh_.halfedge_handle(p.edge, 0);
      const Vec3 t = (mesh_.point(mesh_.to_vertex_handle(ref)) - mesh_.point(mesh_.from_vertex_handle(ref))).normalized();
      if (std::fabs(OpenMesh::dot(d, t)) > kCos45) return false;
      // Into the face: towards the face's vertex off the curve edge.
      for (int k = 0; k < 3; ++k) {
        const int m = t0_.model_vertex(mesh_.to_vertex_handle(h[k]));
        const int from = t0_.model_vertex(mesh_.from_vertex_handle(ref)), to = t0_.model_vertex(mesh_.to_vertex_handle(ref));
        if (m == from || m == to) continue;
        const Vec3 w = mesh_.point(mesh_.to_vertex_handle(h[k])) - p.position;
        return OpenMesh::dot(d, w - OpenMesh::dot(w, t) * t) > 0;
      }
      return false;
    }
    return enters_wedge(p.vertex, f, d);
  }

  // Whether direction d (tangent to face f) leaves vertex v into f: inside
  // the face's wedge at v, away from the curves at v.
  bool enters_wedge(VertexHandle v, FaceHandle f, const Vec3& d) const {
    const auto h = face_halfedges(mesh_, f);
    for (int k = 0; k < 3; ++k) {
      const VertexHandle c = mesh_.to_vertex_handle(h[k]);
      if (t0_.model_vertex(c) != t0_.model_vertex(v)) continue;
      const HalfedgeHandle out = h[(k + 1) % 3], in = h[k];  // c -> next, previous -> c
      const Vec3 e1 = mesh_.point(mesh_.to_vertex_handle(out)) - mesh_.point(c);
      const Vec3 e2 = mesh_.point(mesh_.from_vertex_handle(in)) - mesh_.point(c);
      const Vec3 n = OpenMesh::cross(e1, e2);
      const double a = OpenMesh::dot(OpenMesh::cross(d, e2), n), b = OpenMesh::dot(OpenMesh::cross(e1, d), n);
      if (a < 0 || b < 0) return false;
      if (is_feature(t0_, mesh_.edge_handle(out)) && OpenMesh::cross(e1.normalized(), d).norm() < kNearCurveSine)
        return false;
      if (is_feature(t0_, mesh_.edge_handle(in)) && OpenMesh::cross(e2.normalized(), d).norm() < kNearCurveSine)
        return false;
      return true;
    }
    return false;
  }

  // --- the candidate and its filter (section 3.2.2) ---

  // The index of the accepted point, or -1.
  int try_candidate(int parent, const Spawn& s) {
    const GeneratedPoint& from = set_.points[parent];
    const double h = size_.size_at(s.face, s.bary);
    ++report_.candidates;
    const WalkResult w = walk(t0_, s.face, from.position, s.direction, h, options_.max_walk_triangles);
    report_.walk_triangles += w.triangles;
    if (w.status == WalkStatus::left_surface) return ++report_.rejected_left_surface, -1;
    if (w.status == WalkStatus::failed) return ++report_.rejected_walk, -1;
    GeneratedPoint p = surface_point_at(w);
    if (options_.row_alignment > 0) {
      // A second walk to the step that puts the candidate on its neighbours' row.
      const double step = aligned_step(p, s.direction, h);
      if (step != h) {
        const WalkResult aligned = walk(t0_, s.face, from.position, s.direction, step, options_.max_walk_triangles);
        report_.walk_triangles += aligned.triangles;
        if (aligned.status == WalkStatus::found) p = surface_point_at(aligned), ++report_.aligned_candidates;
      }
    }
    p.label = 1 - from.label;
    p.parent = parent;
    const Blocking blocking = blocking_of(p);
    // The front has reached a tip: the tip's point takes the candidate's place.
    if (blocking.tip >= 0) return place_tip(blocking.tip, parent);
    if (blocking.point) return ++report_.rejected_exclusion, -1;
    return add_surface_point(p);
  }

  // The surface point where walk w ended (label and parent unset).
  GeneratedPoint surface_point_at(const WalkResult& w) const {
    GeneratedPoint p;
    p.kind = PointKind::surface;
    p.face = w.face;
    p.bary = w.bary;
    p.position = point_on_face(mesh_, w.face, w.bary);
    p.surface = t0_.surface(w.face);
    return p;
  }

  // The front steps h along the cross at each point, so rows drift where the
  // field turns: points of the next row, each h ahead of its own parent, end
  // up sheared against the row beside them (the rhombic cells of issue 6).
  // The step from the parent that puts candidate c, found h along d, on the
  // row of its neighbours beside it (offset across d within 0.5 to 1.5 h,
  // along d within h / 2): h plus their mean offset along d, by at most
  // row_alignment h; h when there are none or the offset is below h / 100.
  double aligned_step(const GeneratedPoint& c, const Vec3& d, double h) const {
    const Cross cross = cross_.cross_at(c.face, c.bary);
    const Vec3 n = cross_.face_crosses(c.face).n;
    const bool first = std::fabs(OpenMesh::dot(cross.first, d)) >= std::fabs(OpenMesh::dot(cross.second, d));
    Vec3 along = first ? cross.first : cross.second;
    const Vec3 across = first ? cross.second : cross.first;
    if (OpenMesh::dot(along, d) < 0) along = -along;
    double sum = 0;
    int count = 0;
    for_each_near(c.surface, c.position, box_reach(along, across, n, Vec3(0.5 * h, 1.5 * h, 0.5 * h)), [&](int j) {
      if (j < 0) return;  // a waiting tip is no point yet
      const Vec3 o = set_.points[j].position - c.position;
      const double u = OpenMesh::dot(o, along), v = std::fabs(OpenMesh::dot(o, across));
      if (std::fabs(u) < 0.5 * h && v > 0.5 * h && v < 1.5 * h && std::fabs(OpenMesh::dot(o, n)) < 0.5 * h)
        sum += u, ++count;
    });
    if (count == 0) return h;
    const double shift = std::clamp(sum / count, -options_.row_alignment * h, options_.row_alignment * h);
    return std::fabs(shift) < 0.01 * h ? h : h + shift;
  }

  // The half sides of the axis-aligned box of the box with half sides r[0],
  // r[1], r[2] along the orthonormal a, b, n.
  static Vec3 box_reach(const Vec3& a, const Vec3& b, const Vec3& n, const Vec3& r) {
    Vec3 reach;
    for (int k = 0; k < 3; ++k) reach[k] = r[0] * std::fabs(a[k]) + r[1] * std::fabs(b[k]) + r[2] * std::fabs(n[k]);
    return reach;
  }

  int add_surface_point(const GeneratedPoint& p) {
    const int index = static_cast<int>(set_.points.size());
    set_.points.push_back(p);
    trees_.at(p.surface).insert(entry(index));
    ++report_.surface_points;
    return index;
  }

  // Point i's entry in the index: a cube of a hundredth of the smallest size.
  PointEntry entry(int i) const { return entry_at(set_.points[i].position, i); }
  // Tip k waiting for the front is indexed as -1 - k.
  PointEntry entry_at(const Vec3& x, int id) const {
    const double pad = 0.01 * size_.min();
    return PointEntry(box_tree::box_around({x - Vec3(pad, pad, pad), x + Vec3(pad, pad, pad)}), id);
  }

  // Calls f(j) for every point j indexed on `surface` whose box meets the
  // axis-aligned box of half sides `reach` about x.
  template <class F>
  void for_each_near(int surface, const Vec3& x, const Vec3& reach, F&& f) const {
    const box_tree::Box box(box_tree::box_point(x - reach), box_tree::box_point(x + reach));
    trees_.at(surface).query(bgi::intersects(box),
                             boost::make_function_output_iterator([&](const PointEntry& e) { f(e.second); }));
  }

  // A point's frame: cross, face normal, and its size.
  struct Frame {
    Cross c;
    Vec3 n;
    double h = 0;
    // Whether offset d lies in the open cube of half side r of this frame.
    bool holds(const Vec3& d, double r) const {
      return std::fabs(OpenMesh::dot(d, c.first)) < r && std::fabs(OpenMesh::dot(d, c.second)) < r &&
             std::fabs(OpenMesh::dot(d, n)) < r;
    }
  };
  Frame frame_of(const GeneratedPoint& p) const {
    return {cross_.cross_at(p.face, p.bary), cross_.face_crosses(p.face).n, size_.size_at(p.face, p.bary)};
  }

  struct Blocking {
    bool point = false;  // an existing point of p's surface within alpha h(p) of p, in p's frame
    int tip = -1;        // a waiting tip of p's surface that near, in p's frame or in the tip's
  };
  // The L-infinity norm of a frame: cross first, second, face normal. A
  // waiting tip blocks in both frames, so that no point accepted before the
  // tip's lies in the tip's exclusion cube either.
  Blocking blocking_of(const GeneratedPoint& p) const {
    const Frame frame = frame_of(p);
    const double r = options_.alpha * frame.h;
    // The axis-aligned box of the frame's cube of half side r, or of a tip's.
    Vec3 reach = box_reach(frame.c.first, frame.c.second, frame.n, Vec3(r, r, r));
    for (int k = 0; k < 3; ++k) reach[k] = std::max(reach[k], tip_reach_);
    Blocking blocking;
    for_each_near(p.surface, p.position, reach, [&](int j) {
      if (j >= 0) return void(blocking.point = blocking.point || frame.holds(set_.points[j].position - p.position, r));
      const Tip& tip = tips_[-1 - j];
      const Vec3 d = tip.point.position - p.position;
      if (blocking.tip < 0 && (frame.holds(d, r) || tip.frame.holds(-d, options_.alpha * tip.frame.h)))
        blocking.tip = -1 - j;
    });
    return blocking;
  }

  // --- tips (PointOptions::tip_height_rel) ---

  struct Tip {
    GeneratedPoint point;  // label and parent set when placed
    Frame frame;
    bool placed = false;
  };

  // The tips, indexed on their surfaces to wait for the front; a tip within
  // the exclusion of a curve point, a seed or an earlier tip is left out.
  void find_tips() {
    if (!(options_.tip_height_rel > 0)) return;
    const double bar = options_.tip_height_rel * bbox_diagonal(mesh_);
    std::vector<Vec3> link;
    for (auto v : mesh_.vertices()) {
      if (v.deleted() || mesh_.is_boundary(v) || t0_.is_corner(v) || t0_.has_copies(v)) continue;
      bool on_feature = false;
      for (auto e : v.edges()) on_feature = on_feature || is_feature(t0_, e);
      if (on_feature) continue;
      const Vec3 x = mesh_.point(v);
      const double h = size_.at(v);
      link.clear();
      for (auto u : v.vertices()) {
        const Vec3 d = mesh_.point(u) - x;
        const double l = d.norm();
        link.push_back(x + (l > h ? h / l : 1.0) * d);
      }
      Vec3 centroid(0, 0, 0), area(0, 0, 0);
      for (std::size_t k = 0; k < link.size(); ++k) {
        centroid += link[k];
        area += OpenMesh::cross(link[k] - x, link[(k + 1) % link.size()] - x);
      }
      centroid /= static_cast<double>(link.size());
      const double a = area.norm();
      if (!(a > 0) || !(std::fabs(OpenMesh::dot(x - centroid, area)) > bar * a)) continue;
      Tip tip;
      tip.point.kind = PointKind::surface;
      tip.point.face = *mesh_.vf_range(v).begin();
      for_each_face_at(v, [&](FaceHandle f, const Vec3& b) {
        if (f == tip.point.face) tip.point.bary = b;
      });
      tip.point.position = x;
      tip.point.surface = t0_.surface(tip.point.face);
      tip.frame = frame_of(tip.point);
      const Blocking blocking = blocking_of(tip.point);
      if (blocking.point || blocking.tip >= 0) continue;
      const int k = static_cast<int>(tips_.size());
      tips_.push_back(tip);
      trees_.at(tip.point.surface).insert(entry_at(x, -1 - k));
      // A candidate lies in the tip's cube only if within sqrt(3) alpha h of it.
      tip_reach_ = std::max(tip_reach_, std::sqrt(3.0) * options_.alpha * tip.frame.h);
    }
  }

  // Places tip k as the point of `parent` (-1: none, label 0); its index.
  // Not reached by the front, it counts as a seed: no candidate placed it.
  int place_tip(int k, int parent, bool reached = true) {
    Tip& tip = tips_[k];
    tip.placed = true;
    trees_.at(tip.point.surface).remove(entry_at(tip.point.position, -1 - k));
    GeneratedPoint p = tip.point;
    p.parent = parent;
    p.label = parent >= 0 ? 1 - set_.points[parent].label : 0;
    ++report_.tip_points;
    if (!reached) ++report_.seed_points;
    return add_surface_point(p);
  }

  // The first tip the front did not reach, placed as the child of the
  // nearest point of its surface; -1 when there is none.
  int place_unreached_tip() {
    for (std::size_t k = next_unreached_; k < tips_.size(); ++k) {
      if (tips_[k].placed) continue;
      next_unreached_ = k + 1;
      const Vec3& x = tips_[k].point.position;
      int nearest = -1;
      trees_.at(tips_[k].point.surface)
          .query(bgi::nearest(box_tree::box_point(x), 1) && bgi::satisfies([](const PointEntry& e) { return e.second >= 0; }),
                 boost::make_function_output_iterator([&](const PointEntry& e) { nearest = e.second; }));
      return place_tip(static_cast<int>(k), nearest, false);
    }
    next_unreached_ = tips_.size();
    return -1;
  }

  // --- the relaxation (PointOptions::relax_iterations) ---

  // Neighbours up to this far (in h, per frame axis) count in the lattice
  // residual: their offsets round to -1, 0 or 1 per axis.
  static constexpr double kLatticeReach = 1.5;
  // A move is half the mean residual, at most this much of h; smaller than
  // kMinMove of h it is not made.
  static constexpr double kMaxMove = 0.25, kMinMove = 0.02;

  void relax() {
    if (options_.relax_iterations == 0) return;
    frames_.resize(set_.points.size());
    for (int i = set_.num_curve_points; i < static_cast<int>(set_.points.size()); ++i)
      frames_[i] = frame_of(set_.points[i]);
    std::vector<int> near;
    for (int sweep = 0; sweep < options_.relax_iterations; ++sweep) {
      reindex();
      for (int i = set_.num_curve_points; i < static_cast<int>(set_.points.size()); ++i) relax_point(i, near);
    }
  }

  // The trees again, bulk-loaded, at the points' current positions.
  void reindex() {
    std::vector<std::vector<PointEntry>> entries(trees_.size());
    for (int i = 0; i < set_.num_curve_points; ++i)
      for (int s : surfaces_of_curve_point(i)) entries.at(s).push_back(entry(i));
    for (int i = set_.num_curve_points; i < static_cast<int>(set_.points.size()); ++i)
      entries.at(set_.points[i].surface).push_back(entry(i));
    for (std::size_t s = 0; s < trees_.size(); ++s) trees_[s] = PointTree(entries[s].begin(), entries[s].end());
  }

  // Moves surface point i towards the position where its neighbours sit at
  // lattice offsets of h in its frame; `near` is scratch space.
  void relax_point(int i, std::vector<int>& near) {
    const GeneratedPoint& p = set_.points[i];
    if (vertex_at(p).is_valid()) return;  // a tip's point stays on its tip
    const Frame& frame = frames_[i];
    const double h = frame.h;
    // One query for the residual and the exclusion test after the move: the
    // lattice neighbours lie within sqrt(1.5^2 + 1.5^2 + 1) h < 2.4 h; the
    // points whose cube (up to twice this size, sqrt(3) alpha h_j) may hold
    // the moved point, within 2 sqrt(3) alpha h + kMaxMove h. Neighbours moved
    // in this sweep are indexed where they were: up to kMaxMove of their h
    // (about this h) away.
    const double stale = 2 * kMaxMove * h;
    const double reach = std::max(2.4 * h, (2 * std::sqrt(3.0) * options_.alpha + kMaxMove) * h) + stale;
    near.clear();
    for_each_near(p.surface, p.position, Vec3(reach, reach, reach), [&](int j) {
      if (j != i) near.push_back(j);
    });
    Vec3 residual(0, 0, 0);
    double weight = 0;
    for (int j : near) {
      const Vec3 d = set_.points[j].position - p.position;
      const double a = OpenMesh::dot(d, frame.c.first) / h, b = OpenMesh::dot(d, frame.c.second) / h;
      if (!(std::fabs(OpenMesh::dot(d, frame.n)) < h) || !(std::max(std::fabs(a), std::fabs(b)) < kLatticeReach))
        continue;
      double ia = std::clamp(std::round(a), -1.0, 1.0), ib = std::clamp(std::round(b), -1.0, 1.0);
      // A squeezed neighbour belongs on the nearer axis.
      if (ia == 0 && ib == 0) {
        if (std::fabs(a) >= std::fabs(b)) ia = a < 0 ? -1 : 1;
        else ib = b < 0 ? -1 : 1;
      }
      const double w = ia != 0 && ib != 0 ? 0.5 : 1;  // diagonal neighbours count half
      residual += w * ((a - ia) * frame.c.first + (b - ib) * frame.c.second);
      weight += w;
    }
    if (!(weight > 0)) return;
    Vec3 move = (0.5 * h / weight) * residual;
    double length = move.norm();
    if (!(length > kMinMove * h)) return;
    if (length > kMaxMove * h) move *= kMaxMove * h / length, length = kMaxMove * h;
    const WalkResult w = walk(t0_, p.face, p.position, move / length, length, options_.max_walk_triangles);
    if (w.status != WalkStatus::found) return void(++report_.relax_refused);
    GeneratedPoint moved = p;
    moved.face = w.face;
    moved.bary = w.bary;
    moved.position = point_on_face(mesh_, w.face, w.bary);
    const Frame moved_frame = frame_of(moved);
    if (excluded_after_move(moved, moved_frame, near)) return void(++report_.relax_refused);
    set_.points[i] = moved;
    frames_[i] = moved_frame;
    ++report_.relax_moves;
  }

  // Whether moved point p lies in the exclusion cube of one of the points
  // `near` it, in its own frame or, for a surface point, in that point's
  // frame: the front's exclusion then holds whichever came first.
  bool excluded_after_move(const GeneratedPoint& p, const Frame& frame, const std::vector<int>& near) const {
    const double r = options_.alpha * frame.h;
    for (int j : near) {
      const GeneratedPoint& q = set_.points[j];
      const Vec3 d = q.position - p.position;
      if (frame.holds(d, r)) return true;
      if (q.kind == PointKind::surface && frames_[j].holds(d, options_.alpha * frames_[j].h)) return true;
    }
    return false;
  }

  // Four times the points the exclusion squares can pack on the area.
  long long automatic_limit() const {
    double bound = 0;
    for (auto f : mesh_.faces()) {
      if (f.deleted()) continue;
      double h = HUGE_VAL;
      for (auto v : f.vertices()) h = std::min(h, size_.at(v));
      const double r = options_.alpha * h;
      bound += 4 * mesh_.calc_face_area(f) / (r * r);
    }
    return static_cast<long long>(std::min(bound, 1e15)) + set_.num_curve_points + 16;
  }

  const Model& t0_;
  const TriMesh& mesh_;
  const CrossField& cross_;
  const SizeField& size_;
  const PointOptions& options_;
  PointReport& report_;
  CurveEdges edges_;
  std::vector<PointTree> trees_;  // per surface: its surface points and the curve points on it
  std::vector<int> corner_index_;  // per model vertex: its corner point or -1
  std::vector<int> seeds_;         // curve points in curve order (corners once)
  std::vector<char> seeded_;       // per point: in seeds_
  std::vector<Frame> frames_;      // per surface point during the relaxation: its frame where it is now
  std::vector<Tip> tips_;
  double tip_reach_ = 0;           // the largest half side of a tip's cube's axis-aligned box
  std::size_t next_unreached_ = 0;  // tips before it are placed
  PointSet set_;
};

}  // namespace

Vec3 point_on_face(const TriMesh& mesh, FaceHandle f, const Vec3& bary) {
  const auto h = face_halfedges(mesh, f);
  return bary[0] * mesh.point(mesh.to_vertex_handle(h[0])) + bary[1] * mesh.point(mesh.to_vertex_handle(h[1])) +
         bary[2] * mesh.point(mesh.to_vertex_handle(h[2]));
}


PointSet generate_points(const Model& t0, const CrossField& cross, const SizeField& size, const PointOptions& options,
                         PointReport* report) {
  if (!(options.alpha > 0) || !(options.alpha <= 2))
    throw InputError("points: alpha must be in (0, 2], not " + std::to_string(options.alpha));
  if (!(options.row_alignment >= 0) || !(options.row_alignment <= 0.5))
    throw InputError("points: row_alignment must be in [0, 0.5], not " + std::to_string(options.row_alignment));
  if (options.relax_iterations < 0) throw InputError("points: relax_iterations must not be negative");
  if (options.max_walk_triangles < 1) throw InputError("points: max_walk_triangles must be at least 1");
  if (options.max_points < 0) throw InputError("points: max_points must not be negative");
  if (t0.mesh.n_faces() == 0) throw InputError("points: the model has no faces");
  if (size.sizes().size() != t0.mesh.n_vertices() || cross.directions().size() != t0.mesh.n_vertices())
    throw InputError("points: the fields do not belong to the model");
  PointReport local;
  PointReport& r = report ? *report : local;
  r = PointReport();
  return Front(t0, cross, size, options, r).run();
}

}  // namespace lq

#include "remesh/remesh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <deque>
#include <limits>
#include <optional>
#include <string>

#include "core/error.hpp"
#include "quality/triangle_tree.hpp"

namespace lq {
namespace {

constexpr double kDegree = M_PI / 180.0;

double angle_at(const Vec3& apex, const Vec3& a, const Vec3& b) {
  const Vec3 u = a - apex, v = b - apex;
  return std::atan2((u % v).norm(), u | v);
}

// The cost of a triangle for pairing: a monochromatic one needs a Steiner
// point; otherwise the angle opposite its one same-label edge should be right.
double pairing_cost(const std::array<Vec3, 3>& p, const std::array<int, 3>& label) {
  constexpr double kMonochromatic = 10;
  if (label[0] == label[1] && label[1] == label[2]) return kMonochromatic;
  for (int i = 0; i < 3; ++i)
    if (label[(i + 1) % 3] == label[(i + 2) % 3])
      return std::abs(angle_at(p[i], p[(i + 1) % 3], p[(i + 2) % 3]) - M_PI / 2) / (M_PI / 2);
  return 0;  // unreachable with two labels
}

// Whether a triangle has an angle within 90 +- 15 degrees: a cosine of at
// most sin(15 degrees) in magnitude (no arc tangent: most of the final swaps
// ask this).
bool has_right_angle(const std::array<Vec3, 3>& p) {
  const double sine_tolerance = std::sin(15 * kDegree);
  for (int i = 0; i < 3; ++i) {
    const Vec3 u = p[(i + 1) % 3] - p[i], v = p[(i + 2) % 3] - p[i];
    const double lengths2 = u.sqrnorm() * v.sqrnorm(), dot = u | v;
    if (lengths2 > 0 && dot * dot <= sine_tolerance * sine_tolerance * lengths2) return true;
  }
  return false;
}

// How far the opposite angles of edge (a, b) sum beyond 180 degrees, with c
// and d its opposite vertices: positive for an edge that is not Delaunay.
double delaunay_excess(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return angle_at(c, a, b) + angle_at(d, b, a) - M_PI;
}

// Whether edge (a, b) is Delaunay by a clear margin, without the angles:
// the opposite angles sum below 180 degrees exactly when the sine of their
// sum is positive (it is |u1 x v1| (u2 . v2) + (u1 . v1) |u2 x v2| over the
// lengths). Most edges are; the others take delaunay_excess.
bool clearly_delaunay(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  constexpr double kMargin = 1e-9;  // of the sine: far above its rounding
  const Vec3 u1 = a - c, v1 = b - c, u2 = b - d, v2 = a - d;
  const double sine = (u1 % v1).norm() * (u2 | v2) + (u1 | v1) * (u2 % v2).norm();
  if (!(sine > 0)) return false;
  return sine * sine > kMargin * kMargin * u1.sqrnorm() * v1.sqrnorm() * u2.sqrnorm() * v2.sqrnorm();
}

// A swap is made only for at least this gain (radians or pairing cost): no
// swaps back and forth over rounding.
constexpr double kMinSwapGain = 1e-6;

// A vertex this close to a plane (times T0's bounding-box diagonal) lies in
// it: far below the distance bar (1.8e-3), above the rounding of points cut
// from T0 faces.
constexpr double kFlatTolerance = 1e-9;

// Rounding slack of the plane test of a T0 face and of the culls by Sphere
// (times T0's diagonal): they skip only what the exact test would reject.
constexpr double kPlaneSlack = 1e-9;

// A ball that holds a triangle (about its centroid): a point `bound` or more
// outside it is at least that far from the triangle.
struct Sphere {
  Vec3 centre{0, 0, 0};
  double radius = 0;
  static Sphere around(const std::array<Vec3, 3>& c) {
    const Vec3 centre = (c[0] + c[1] + c[2]) / 3;
    return {centre, std::sqrt(std::max({(c[0] - centre).sqrnorm(), (c[1] - centre).sqrnorm(), (c[2] - centre).sqrnorm()}))};
  }
  bool beyond(const Vec3& p, double bound) const {
    const double reach = bound + radius;
    return (p - centre).sqrnorm() >= reach * reach;
  }
};

// Whether a triangle fits T0, by a key of its vertices: open addressing with
// linear probing in one array (std::unordered_map's node per entry made its
// lookups cache misses: a quarter of the Delaunay swaps' time on the beetle).
class FitCache {
 public:
  // Keys are nonzero (three distinct vertex indices) and below 2^63.
  std::optional<bool> find(std::uint64_t key) const {
    if (slots_.empty()) return std::nullopt;
    for (std::size_t i = slot_of(key);; i = (i + 1) & mask()) {
      if (slots_[i] == 0) return std::nullopt;
      if (slots_[i] >> 1 == key) return (slots_[i] & 1) != 0;
    }
  }
  void insert(std::uint64_t key, bool value) {
    if (2 * (used_ + 1) > slots_.size()) grow();
    std::size_t i = slot_of(key);
    while (slots_[i] != 0) i = (i + 1) & mask();
    slots_[i] = key << 1 | (value ? 1 : 0);
    ++used_;
  }

 private:
  std::size_t mask() const { return slots_.size() - 1; }
  std::size_t slot_of(std::uint64_t key) const { return (key * 0x9E3779B97F4A7C15ull) >> (64 - bits_); }
  void grow() {
    std::vector<std::uint64_t> old = std::move(slots_);
    bits_ = old.empty() ? 12 : bits_ + 1;
    slots_.assign(std::size_t(1) << bits_, 0);
    used_ = 0;
    for (std::uint64_t entry : old)
      if (entry != 0) insert(entry >> 1, (entry & 1) != 0);
  }
  std::vector<std::uint64_t> slots_;  // key << 1 | fits; 0: empty
  std::size_t used_ = 0;
  int bits_ = 0;  // slots_.size() == 2^bits_
};

class Remesher {
 public:
  Remesher(Model& model, const PointSet& points, const RemeshOptions& options)
      : model_(model), mesh_(model.mesh), points_(points), options_(options) {
    mesh_.add_property(original_);
    mesh_.add_property(vertex_t0_);
    mesh_.add_property(face_t0_);
    mesh_.add_property(flat_on_t0_);
    for (auto v : mesh_.vertices()) {
      mesh_.property(original_, v) = 1;
      const auto f = *mesh_.vf_range(v).begin();
      mesh_.property(vertex_t0_, v) = f.is_valid() ? f.idx() : -1;
    }
    diagonal_ = bbox_diagonal(mesh_);
    t0_corners_.resize(mesh_.n_faces());
    t0_normals_.resize(mesh_.n_faces());
    t0_centre_.resize(mesh_.n_faces());
    t0_radius_.resize(mesh_.n_faces());
    for (auto f : mesh_.faces()) {
      mesh_.property(face_t0_, f) = f.idx();
      mesh_.property(flat_on_t0_, f) = 1;
      int k = 0;
      for (auto u : mesh_.fv_range(f)) t0_corners_[f.idx()][k++] = mesh_.point(u);
      const auto& c = t0_corners_[f.idx()];
      t0_normals_[f.idx()] = ((c[1] - c[0]) % (c[2] - c[0])).normalize_cond();
      const Vec3 centre = (c[0] + c[1] + c[2]) / 3;
      t0_centre_[f.idx()] = centre;
      t0_radius_[f.idx()] = std::max({(c[0] - centre).norm(), (c[1] - centre).norm(), (c[2] - centre).norm()});
    }
    reference_ = [this](FaceHandle f) { return t0_normals_[mesh_.property(face_t0_, f)]; };
    t0_adjacent_.resize(mesh_.n_faces());
    for (auto f : mesh_.faces()) {
      int k = 0;
      for (auto h : mesh_.fh_range(f)) {
        const FaceHandle g = mesh_.face_handle(mesh_.opposite_halfedge_handle(h));
        t0_adjacent_[f.idx()][k++] = g.is_valid() ? g.idx() : -1;
      }
    }
    t0_tree_.emplace(mesh_);
    mark_folded_t0();
    t0_planar_.assign(mesh_.n_vertices(), 1);
    for (auto e : mesh_.edges()) {
      if (in_one_plane(e)) continue;  // no witnesses (place_edge_witnesses)
      for (int side = 0; side < 2; ++side) t0_planar_[mesh_.to_vertex_handle(mesh_.halfedge_handle(e, side)).idx()] = 0;
      const HalfedgeHandle h = mesh_.halfedge_handle(e, mesh_.is_boundary(mesh_.halfedge_handle(e, 0)) ? 1 : 0);
      t0_edges_.push_back({mesh_.point(mesh_.from_vertex_handle(h)), mesh_.point(mesh_.to_vertex_handle(h)),
                           mesh_.face_handle(h)});
    }
    fit_ = [this](const LocalChange& change) { return change_fits(change); };
    cos_fit_ = std::cos(options.collapse.max_reference_angle * kDegree);
    collapse_ = options.collapse;
    collapse_.max_distance = options.max_distance_rel * diagonal_;
  }

  // T0 faces around a vertex of an edge where T0 folds back onto itself
  // (normals opposite; on defective models like the beetle): there the
  // nearest T0 face of a point is a tie between two sheets, and only the full
  // fit test looks at both.
  void mark_folded_t0() {
    constexpr double kFoldedBack = -0.99;
    t0_folded_.assign(mesh_.n_faces(), 0);
    for (auto e : mesh_.edges()) {
      const FaceHandle f = mesh_.face_handle(mesh_.halfedge_handle(e, 0));
      const FaceHandle g = mesh_.face_handle(mesh_.halfedge_handle(e, 1));
      if (!f.is_valid() || !g.is_valid() || (t0_normals_[f.idx()] | t0_normals_[g.idx()]) > kFoldedBack) continue;
      for (int side = 0; side < 2; ++side)
        for (auto u : mesh_.vf_range(mesh_.to_vertex_handle(mesh_.halfedge_handle(e, side)))) t0_folded_[u.idx()] = 1;
    }
  }

  RemeshResult run() {
    validate_points();
    report_.points = static_cast<int>(points_.points.size());
    insert_corner_and_curve_points();
    insert_surface_points();
    place_edge_witnesses();
    count_originals();
    report_.swaps += delaunay_swaps();
    remove_originals();
    label_kept_originals();
    report_.quality_swaps = quality_swaps();
    report_.swaps += report_.quality_swaps;
    return finish();
  }

 private:
  void validate_points() const {
    const auto bad = [](std::size_t i, const std::string& why) {
      throw InputError("points: point " + std::to_string(i) + " " + why);
    };
    for (std::size_t i = 0; i < points_.points.size(); ++i) {
      const GeneratedPoint& p = points_.points[i];
      if (p.label != 0 && p.label != 1) bad(i, "has no label 0/1");
      switch (p.kind) {
        case PointKind::corner:
          if (!p.vertex.is_valid() || p.vertex.idx() >= int(mesh_.n_vertices())) bad(i, "names no vertex of T0");
          break;
        case PointKind::curve:
          if (!p.edge.is_valid() || p.edge.idx() >= int(mesh_.n_edges()) || !model_.is_curve(p.edge))
            bad(i, "names no curve edge of T0");
          if (!(p.t >= 0 && p.t <= 1)) bad(i, "has an edge parameter outside [0, 1]");
          break;
        case PointKind::surface:
          if (!p.face.is_valid() || p.face.idx() >= int(mesh_.n_faces())) bad(i, "names no triangle of T0");
          if (!std::isfinite(p.bary[0] + p.bary[1] + p.bary[2])) bad(i, "has no barycentric coordinates");
          break;
      }
    }
  }

  double t0_face_distance(const Vec3& p, int face) const {
    const auto& c = t0_corners_[face];
    return (closest_point_on_triangle(p, c[0], c[1], c[2]) - p).norm();
  }

  // Whether T0 face `face` may lie nearer to p than `bound`: outside its
  // bounding sphere by `bound` or more, or further than that from its plane,
  // it cannot (tests far cheaper than the closest point; the plane skips most
  // neighbours in a descent). The plane's slack only covers rounding: what it
  // skips could never have been nearer, so the answer is the same.
  bool may_be_nearer(const Vec3& p, int face, double bound) const {
    const double reach = bound + t0_radius_[face];
    if ((p - t0_centre_[face]).sqrnorm() >= reach * reach) return false;
    return std::abs((p - t0_corners_[face][0]) | t0_normals_[face]) <= bound + kPlaneSlack * diagonal_;
  }

  struct T0Hit {
    int face = -1;
    double distance = std::numeric_limits<double>::infinity();
  };

  // The T0 faces of a triangle's vertices: where the search for the T0 face
  // nearest to a point of it starts.
  std::array<int, 3> t0_faces_of(const std::array<VertexHandle, 3>& vertex) const {
    return {mesh_.property(vertex_t0_, vertex[0]), mesh_.property(vertex_t0_, vertex[1]),
            mesh_.property(vertex_t0_, vertex[2])};
  }

  // The T0 face nearest to p: first steps to nearer neighbours from the
  // nearest of the T0 faces `from` (-1: none; cheap, and an upper bound of the
  // distance), then, when `exact` (unless p is on T0) or when that bound is
  // beyond the bar, the tree within it.
  T0Hit nearest_t0(const Vec3& p, const std::array<int, 3>& from, bool exact) const {
    constexpr int kMaxSteps = 32;
    T0Hit hit;
    for (int f : from) {
      if (f < 0 || f == hit.face || !may_be_nearer(p, f, hit.distance)) continue;
      const double d = t0_face_distance(p, f);
      if (d < hit.distance) hit = {f, d};
    }
    for (int step = 0; step < kMaxSteps && hit.face >= 0; ++step) {
      int next = -1;
      for (int g : t0_adjacent_[hit.face]) {
        if (g < 0 || !may_be_nearer(p, g, hit.distance)) continue;
        const double d = t0_face_distance(p, g);
        if (d < hit.distance) hit.distance = d, next = g;
      }
      if (next < 0) break;
      hit.face = next;
    }
    // On T0 (up to rounding) no other face can be nearer.
    const bool on_t0 = hit.distance <= 1e-12 * diagonal_;
    if ((exact && !on_t0) || hit.distance > collapse_.max_distance) {
      const TriangleTree::Result r = t0_tree_->closest(p, FaceHandle(hit.face));
      if (r.face.is_valid()) hit = {r.face.idx(), r.distance};
    }
    return hit;
  }

  // Whether a new triangle lies within the distance bar of T0 at its centroid
  // and edge midpoints (where a chord of a curved T0 is furthest: the
  // circumcentre of an equilateral and of a right triangle), and within the
  // reference angle of the T0 face nearest to its centroid (the face the fold
  // measure of T1 uses). A triangle that is off T0 by more than a quarter of the bar
  // there is sampled finer (a barycentric grid of 4 steps): across a crease of
  // T0 the furthest point can lie between those samples.
  bool triangle_fits(const NewTriangle& t) const {
    // Vertices never move once the points are in, so a triangle's answer
    // holds for good: swaps and collapses that fail are tried again and again.
    const int first = static_cast<int>(std::min_element(t.vertex.begin(), t.vertex.end()) - t.vertex.begin());
    std::uint64_t key = 0;
    for (int i = 0; i < 3; ++i) key = key * kKeyBase + static_cast<std::uint64_t>(t.vertex[(first + i) % 3].idx());
    const bool keyed = mesh_.n_vertices() < kKeyBase;
    if (keyed) {
      const std::optional<bool> known = fit_known_.find(key);
      if (known) return *known;
    }
    const bool fits = triangle_fits_t0(t);
    if (keyed) fit_known_.insert(key, fits);
    return fits;
  }

  bool triangle_fits_t0(const NewTriangle& t) const {
    constexpr int kFineSteps = 4;
    const std::array<Vec3, 3>& p = t.corner;
    const std::array<int, 3> vertex_faces = t0_faces_of(t.vertex);
    const T0Hit at_centroid = nearest_t0((p[0] + p[1] + p[2]) / 3, vertex_faces, true);
    if (at_centroid.face < 0) return true;
    if (at_centroid.distance > collapse_.max_distance) return false;
    const Vec3 n = ((p[1] - p[0]) % (p[2] - p[0])).normalize_cond();
    if ((n | t0_normals_[at_centroid.face]) < cos_fit_) return false;
    // The other samples start from the faces of the nearest vertices and the
    // centroid's (fewer steps than from all three vertices' faces).
    double furthest = at_centroid.distance;
    for (int i = 0; i < 3; ++i) {
      const std::array<int, 3> from = {vertex_faces[i], vertex_faces[(i + 1) % 3], at_centroid.face};
      const double d = nearest_t0((p[i] + p[(i + 1) % 3]) / 2, from, false).distance;
      if (d > collapse_.max_distance) return false;
      furthest = std::max(furthest, d);
    }
    if (furthest <= 0.25 * collapse_.max_distance) return true;
    for (int i = 0; i <= kFineSteps; ++i)
      for (int j = 0; i + j <= kFineSteps; ++j) {
        const int k = kFineSteps - i - j;
        if (i == kFineSteps || j == kFineSteps || k == kFineSteps) continue;  // the corners
        if (i % 2 == 0 && j % 2 == 0 && k % 2 == 0) continue;                  // the midpoints, seen
        const Vec3 x = (i * p[0] + j * p[1] + k * p[2]) / kFineSteps;
        const int nearest_vertex = i >= j && i >= k ? 0 : j >= k ? 1 : 2;
        const std::array<int, 3> from = {vertex_faces[nearest_vertex], at_centroid.face, -1};
        if (nearest_t0(x, from, false).distance > collapse_.max_distance) return false;
      }
    return true;
  }

  // Whether a change fits T0 both ways: its triangles close to T0 (above),
  // and T0 close to them: the removed vertex and every original vertex removed
  // before whose witness the replaced faces hold (each removed original is a
  // witness held by the face nearest to it, handed on by every later change).
  bool change_fits(const LocalChange& change) const {
    if (in_flat_t0(change.before, change.removed)) return true;
    for (const NewTriangle& t : change.after)
      if (!triangle_fits(t)) return false;
    // A triangle whose ball is beyond the tolerance from a witness cannot cover it.
    after_spheres_.clear();
    for (const NewTriangle& t : change.after) after_spheres_.push_back(Sphere::around(t.corner));
    const double reach = collapse_.max_distance + kPlaneSlack * diagonal_;
    const auto covered = [&](const Vec3& w) {
      for (std::size_t i = 0; i < change.after.size(); ++i) {
        if (after_spheres_[i].beyond(w, reach)) continue;
        const std::array<Vec3, 3>& c = change.after[i].corner;
        if ((closest_point_on_triangle(w, c[0], c[1], c[2]) - w).norm() <= collapse_.max_distance) return true;
      }
      return false;
    };
    if (change.removed.is_valid() && !covered(mesh_.point(change.removed))) return false;
    for (FaceHandle f : change.before)
      if (f.idx() < int(face_witnesses_.size()))
        for (int w : face_witnesses_[f.idx()])
          if (!covered(witnesses_[w])) return false;
    return true;
  }

  // Whether a change of `faces` stays where T0 is flat: every face lies on T0
  // (flat_on_t0_), facing the same way, every vertex of them in the plane of
  // one T0 face, and a collapse removes a surface vertex. The change's own tests keep every new
  // triangle's orientation, so the new triangles tile what the old ones did
  // (the swapped quad, the removed vertex's star): they lie on T0, over the
  // removed vertex and the witnesses, and no sample needs a T0 search. Most
  // changes on CAD models are such (the Delaunay swaps inside a cut T0 face).
  bool in_flat_t0(const std::vector<FaceHandle>& faces, VertexHandle removed) const {
    if (faces.empty()) return false;
    if (removed.is_valid() && vertex_role(model_, removed) != VertexRole::surface) return false;
    const int plane = mesh_.property(face_t0_, faces.front());
    const Vec3& origin = t0_corners_[plane][0];
    const Vec3& normal = t0_normals_[plane];
    const double tolerance = kFlatTolerance * diagonal_;
    for (FaceHandle f : faces) {
      // A face on the other side (a sheet folded back onto itself, as on the
      // beetle) would not tile with the others.
      const int under = mesh_.property(face_t0_, f);
      if (!mesh_.property(flat_on_t0_, f) || t0_folded_[under] || (t0_normals_[under] | normal) < 0.5) return false;
      for (auto u : mesh_.fv_range(f))
        if (std::abs((mesh_.point(u) - origin) | normal) > tolerance) return false;
    }
    return true;
  }

  // After a change: the witnesses `moving` go to the nearest face among
  // `faces` that is left (the first of equals). The face with the nearest
  // ball bounds that distance: faces whose ball lies beyond it are skipped.
  void hand_over(const std::vector<FaceHandle>& faces, const std::vector<int>& moving) {
    if (moving.empty()) return;
    left_.clear();
    for (FaceHandle f : faces) {
      if (mesh_.status(f).deleted()) continue;
      Piece piece{f, {}, {}};
      int k = 0;
      for (auto u : mesh_.fv_range(f)) piece.corner[k++] = mesh_.point(u);
      piece.sphere = Sphere::around(piece.corner);
      left_.push_back(piece);
    }
    if (left_.empty()) return;
    const auto distance2 = [](const Vec3& x, const Piece& piece) {
      return (closest_point_on_triangle(x, piece.corner[0], piece.corner[1], piece.corner[2]) - x).sqrnorm();
    };
    for (int w : moving) {
      const Vec3& x = witnesses_[w];
      std::size_t seed = 0;
      double seed_gap = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < left_.size(); ++i) {
        const double gap = (x - left_[i].sphere.centre).norm() - left_[i].sphere.radius;
        if (gap < seed_gap) seed_gap = gap, seed = i;
      }
      const double seed_d = distance2(x, left_[seed]);
      const double bound = std::sqrt(seed_d) + kPlaneSlack * diagonal_;
      FaceHandle best;
      double best_d = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < left_.size(); ++i) {
        if (i != seed && left_[i].sphere.beyond(x, bound)) continue;
        const double d = i == seed ? seed_d : distance2(x, left_[i]);
        if (d < best_d) best_d = d, best = left_[i].face;
      }
      if (best.is_valid()) face_witnesses_[best.idx()].push_back(w);
    }
  }

  // The witnesses the faces hold, taken from them into `moving`.
  void take_witnesses(const std::vector<FaceHandle>& faces, std::vector<int>& moving) {
    face_witnesses_.resize(mesh_.n_faces());
    moving.clear();
    for (FaceHandle f : faces) {
      std::vector<int>& held = face_witnesses_[f.idx()];
      moving.insert(moving.end(), held.begin(), held.end());
      held.clear();
    }
  }

  // Collapses the original v away (every copy) when a collapse fits; its
  // position becomes a witness, unless T0 is one plane all around it (then it
  // is like a point inside T0's faces).
  bool collapse(VertexHandle v) {
    std::vector<FaceHandle>& fan = faces_;
    fan.clear();
    std::vector<Vec3> removed;
    model_.for_each_copy(v, [&](VertexHandle c) {
      for (auto f : mesh_.vf_range(c)) fan.push_back(f);
      removed.push_back(mesh_.point(c));
    });
    const bool flat = in_flat_t0(fan, v);
    if (!collapse_vertex(model_, v, collapse_, reference_, fit_)) return false;
    for (FaceHandle f : fan)
      if (!mesh_.status(f).deleted()) mesh_.property(flat_on_t0_, f) = flat;
    std::vector<int>& moving = moving_;
    take_witnesses(fan, moving);
    if (!t0_planar_[v.idx()])
      for (const Vec3& x : removed) {
        moving.push_back(static_cast<int>(witnesses_.size()));
        witnesses_.push_back(x);
      }
    hand_over(fan, moving);
    return true;
  }

  // Swaps e (checked by the caller) and hands its faces' witnesses on.
  void swap(EdgeHandle e) {
    std::vector<FaceHandle>& pair = faces_;
    pair.assign({mesh_.face_handle(mesh_.halfedge_handle(e, 0)), mesh_.face_handle(mesh_.halfedge_handle(e, 1))});
    std::vector<int>& moving = moving_;
    take_witnesses(pair, moving);
    const bool flat = in_flat_t0(pair, VertexHandle());
    mesh_.flip(e);
    for (FaceHandle f : pair) mesh_.property(flat_on_t0_, f) = flat;
    hand_over(pair, moving);
  }

  bool is_original(VertexHandle v) const { return mesh_.property(original_, v) != 0; }

  // A point lands on an existing vertex: an original one becomes the point, a
  // corner or an earlier point absorbs it.
  void snap_to(VertexHandle v, int label) {
    if (is_original(v) && !model_.is_corner(v)) {
      model_.for_each_copy(v, [&](VertexHandle c) { mesh_.property(original_, c) = 0; });
      model_.set_label(v, label);
      ++report_.points_snapped;
    } else {
      ++report_.points_merged;
    }
  }

  // A new vertex (with its copies) lies on the T0 face of one of its triangles.
  void adopt(VertexHandle v, int label) {
    model_.set_label(v, label);
    model_.for_each_copy(v, [&](VertexHandle c) {
      const auto f = *mesh_.vf_range(c).begin();
      mesh_.property(vertex_t0_, c) = f.is_valid() ? mesh_.property(face_t0_, f) : -1;
    });
    ++report_.points_inserted;
  }

  void insert_corner_and_curve_points() {
    for (const GeneratedPoint& p : points_.points) {
      if (p.kind != PointKind::corner) continue;
      model_.for_each_copy(p.vertex, [&](VertexHandle c) { mesh_.property(original_, c) = 0; });
      model_.set_label(p.vertex, p.label);
      ++report_.points_inserted;
    }
    // The points of one T0 edge in increasing t, each splitting what is left of it.
    std::vector<const GeneratedPoint*> curve;
    for (const GeneratedPoint& p : points_.points)
      if (p.kind == PointKind::curve) curve.push_back(&p);
    std::sort(curve.begin(), curve.end(), [](const GeneratedPoint* a, const GeneratedPoint* b) {
      return a->edge != b->edge ? a->edge < b->edge : a->t < b->t;
    });
    VertexHandle from, to;
    EdgeHandle current;
    Vec3 a, b;
    for (const GeneratedPoint* p : curve) {
      if (p->edge != current) {
        current = p->edge;
        const HalfedgeHandle h = mesh_.halfedge_handle(current, 0);
        from = mesh_.from_vertex_handle(h);
        to = mesh_.to_vertex_handle(h);
        a = mesh_.point(from);
        b = mesh_.point(to);
      }
      const Vec3 target = a + p->t * (b - a);
      const Vec3 rest = mesh_.point(to) - mesh_.point(from);
      const double length = rest.norm();
      const double t = length > 0 ? ((target - mesh_.point(from)) | rest) / (length * length) : 0;
      if (t <= options_.snap) {
        snap_to(from, p->label);
        continue;
      }
      if (1 - t <= options_.snap) {
        snap_to(to, p->label);
        continue;
      }
      const HalfedgeHandle h = mesh_.find_halfedge(from, to);
      if (!h.is_valid()) throw MeshingError("remesh: a curve edge vanished while inserting its points");
      const VertexHandle v = split_edge_at(model_, h, t);
      adopt(v, p->label);
      from = v;
    }
  }

  // Barycentric coordinates of p in the plane of triangle f, for its vertices
  // v in circulator order; side[i] is the halfedge of f opposite v[i].
  std::array<double, 3> barycentric(FaceHandle f, const Vec3& p, std::array<VertexHandle, 3>& v,
                                    std::array<HalfedgeHandle, 3>& side) const {
    HalfedgeHandle h = mesh_.halfedge_handle(f);
    for (int k = 0; k < 3; ++k, h = mesh_.next_halfedge_handle(h)) {
      v[k] = mesh_.to_vertex_handle(h);
      side[(k + 1) % 3] = h;  // h runs from v[k - 1] to v[k]
    }
    const Vec3 &a = mesh_.point(v[0]), &b = mesh_.point(v[1]), &c = mesh_.point(v[2]);
    const Vec3 n = (b - a) % (c - a);
    const double n2 = n.sqrnorm();
    if (n2 <= 0) return {1.0 / 3, 1.0 / 3, 1.0 / 3};
    const double la = (((c - b) % (p - b)) | n) / n2, lb = (((a - c) % (p - c)) | n) / n2;
    return {la, lb, 1 - la - lb};
  }

  // The current triangle inside T0 face `parent` that holds p: a walk that
  // stays inside parent, from the piece the last point of parent fell in
  // (points come face by face), with a scan of parent's pieces when the walk
  // does not settle.
  FaceHandle locate(FaceHandle parent, const Vec3& p) {
    std::array<VertexHandle, 3> v;
    std::array<HalfedgeHandle, 3> side;
    FaceHandle& start = last_piece_[parent.idx()];
    FaceHandle f = start.is_valid() ? start : parent;
    const std::vector<FaceHandle>& pieces = pieces_[parent.idx()];
    const int limit = 64 + static_cast<int>(std::sqrt(double(pieces.size())));
    for (int step = 0; step < limit; ++step) {
      const std::array<double, 3> l = barycentric(f, p, v, side);
      // Step across an edge whose coordinate is negative, staying inside parent:
      // the most negative one, or on odd steps the first in turn, which breaks cycles.
      int next = -1;
      HalfedgeHandle across;
      for (int k = 0; k < 3; ++k) {
        const int i = (k + step) % 3;
        if (l[i] >= -1e-12 || (next >= 0 && (step % 2 == 1 || l[i] >= l[next]))) continue;
        const HalfedgeHandle h = mesh_.opposite_halfedge_handle(side[i]);
        const FaceHandle g = mesh_.face_handle(h);
        if (!g.is_valid() || mesh_.property(face_t0_, g) != parent.idx()) continue;
        next = i;
        across = h;
      }
      if (next < 0) return start = f;
      f = mesh_.face_handle(across);
    }
    FaceHandle best = parent;
    double best_min = -std::numeric_limits<double>::max();
    for (FaceHandle g : pieces) {
      const std::array<double, 3> l = barycentric(g, p, v, side);
      const double m = std::min({l[0], l[1], l[2]});
      if (m > best_min) {
        best_min = m;
        best = g;
      }
    }
    return start = best;
  }

  // The faces a split made (appended after `first`) join the pieces of their T0 face.
  void record_pieces(std::size_t first) {
    for (std::size_t i = first; i < mesh_.n_faces(); ++i) {
      const FaceHandle g(static_cast<int>(i));
      pieces_[mesh_.property(face_t0_, g)].push_back(g);
    }
  }

  void insert_surface_points() {
    pieces_.assign(t0_corners_.size(), {});
    last_piece_.assign(t0_corners_.size(), FaceHandle());
    std::array<VertexHandle, 3> v;
    std::array<HalfedgeHandle, 3> side;
    for (const GeneratedPoint& gp : points_.points) {
      record_pieces(faces_seen_);
      faces_seen_ = mesh_.n_faces();
      if (gp.kind != PointKind::surface) continue;
      const auto& c = t0_corners_[gp.face.idx()];
      const Vec3 p = gp.bary[0] * c[0] + gp.bary[1] * c[1] + gp.bary[2] * c[2];
      const FaceHandle f = locate(gp.face, p);
      std::array<double, 3> l = barycentric(f, p, v, side);
      for (double& x : l) x = std::max(x, 0.0);
      const double sum = l[0] + l[1] + l[2];
      for (double& x : l) x = sum > 0 ? x / sum : 1.0 / 3;

      double longest = 0, area2 = 0;
      std::array<double, 3> opposite_length;  // length of the edge opposite vertex i
      for (int i = 0; i < 3; ++i) {
        opposite_length[i] = (mesh_.point(v[(i + 1) % 3]) - mesh_.point(v[(i + 2) % 3])).norm();
        longest = std::max(longest, opposite_length[i]);
      }
      area2 = ((mesh_.point(v[1]) - mesh_.point(v[0])) % (mesh_.point(v[2]) - mesh_.point(v[0]))).norm();
      const double eps = options_.snap * longest;
      const Vec3 q = l[0] * mesh_.point(v[0]) + l[1] * mesh_.point(v[1]) + l[2] * mesh_.point(v[2]);
      int nearest = 0;
      for (int i = 1; i < 3; ++i)
        if ((q - mesh_.point(v[i])).sqrnorm() < (q - mesh_.point(v[nearest])).sqrnorm()) nearest = i;
      if ((q - mesh_.point(v[nearest])).norm() <= eps) {
        snap_to(v[nearest], gp.label);
        continue;
      }
      // Distance to the edge opposite vertex i: l[i] times the height over it.
      int edge = 0;
      for (int i = 1; i < 3; ++i)
        if (l[i] * area2 / opposite_length[i] < l[edge] * area2 / opposite_length[edge]) edge = i;
      const double edge_distance = opposite_length[edge] > 0 ? l[edge] * area2 / opposite_length[edge] : 0;
      const HalfedgeHandle h = side[edge];
      if (edge_distance <= eps && !is_feature_edge(model_, mesh_.edge_handle(h))) {
        // The foot of the perpendicular (the point moves by edge_distance only).
        const Vec3 a = mesh_.point(v[(edge + 1) % 3]), b = mesh_.point(v[(edge + 2) % 3]);
        const double t = std::clamp(((q - a) | (b - a)) / (b - a).sqrnorm(), options_.snap, 1 - options_.snap);
        adopt(split_edge_at(model_, h, t), gp.label);
        continue;
      }
      if (edge_distance <= eps && opposite_length[edge] > 0 && area2 > 0) {
        // Next to a feature edge, which surface points never split: keep it a
        // triangle of height eps at least, moving the point by at most eps.
        const double min_l = std::min(1.0 / 3, eps * opposite_length[edge] / area2);
        const double scale = (1 - min_l) / (1 - l[edge]);
        for (int i = 0; i < 3; ++i) l[i] = i == edge ? min_l : l[i] * scale;
      }
      adopt(split_face_at(model_, f, Vec3(l[0], l[1], l[2])), gp.label);
    }
  }

  // Whether T0 edge e lies inside a plane of T0: between two faces of one
  // surface in one plane, no curve. Such an edge is no crease: its points are
  // like those inside its faces, which are no witnesses either.
  bool in_one_plane(EdgeHandle e) const {
    if (mesh_.is_boundary(e) || model_.is_curve(e)) return false;
    const FaceHandle f = mesh_.face_handle(mesh_.halfedge_handle(e, 0)), g = mesh_.face_handle(mesh_.halfedge_handle(e, 1));
    if (model_.surface(f) != model_.surface(g)) return false;
    const Vec3& n = t0_normals_[f.idx()];
    const double tolerance = kFlatTolerance * diagonal_;
    const VertexHandle d = mesh_.to_vertex_handle(mesh_.next_halfedge_handle(mesh_.halfedge_handle(e, 1)));
    return (n | t0_normals_[g.idx()]) > 0 && std::abs((mesh_.point(d) - t0_corners_[f.idx()][0]) | n) <= tolerance;
  }

  // T0 edges are witnesses too, sampled at most kWitnessSpacing times the
  // distance bar apart: where T1 cuts across a crease of T0, the crease is
  // furthest from T1 between T0's vertices. Each sample goes to the face of T1
  // (so far T0 cut by the points) it lies on. Edges inside a plane are no
  // creases and are not in t0_edges_ (on B0, most of the witnesses the swaps
  // would hand on).
  void place_edge_witnesses() {
    constexpr double kWitnessSpacing = 1.5;
    constexpr int kMaxSamplesPerEdge = 64;  // a bound on the work for long edges
    record_pieces(faces_seen_);
    faces_seen_ = mesh_.n_faces();
    face_witnesses_.assign(mesh_.n_faces(), {});
    const double spacing = kWitnessSpacing * collapse_.max_distance;
    for (const T0Edge& e : t0_edges_) {
      const double length = (e.b - e.a).norm();
      const int n = std::clamp(static_cast<int>(std::ceil(length / spacing)), 2, kMaxSamplesPerEdge);
      for (int i = 1; i < n; ++i) {
        const Vec3 x = e.a + (double(i) / n) * (e.b - e.a);
        face_witnesses_[locate(e.face, x).idx()].push_back(static_cast<int>(witnesses_.size()));
        witnesses_.push_back(x);
      }
    }
  }

  // Original model vertices left, by role: curve ones first (Algorithm 2).
  std::vector<VertexHandle> originals(VertexRole role) const {
    std::vector<VertexHandle> list;
    std::vector<char> seen(model_.num_model_vertices, 0);
    for (auto v : mesh_.vertices()) {
      if (v.deleted() || !is_original(v) || seen[model_.model_vertex(v)]) continue;
      seen[model_.model_vertex(v)] = 1;
      const VertexRole r = vertex_role(model_, v);
      if (r == role) list.push_back(v);
    }
    return list;
  }

  int count_left() const {
    std::vector<char> seen(model_.num_model_vertices, 0);
    int n = 0;
    for (auto v : mesh_.vertices())
      if (!v.deleted() && is_original(v) && !seen[model_.model_vertex(v)]) {
        seen[model_.model_vertex(v)] = 1;
        ++n;
      }
    return n;
  }

  void count_originals() { report_.originals = count_left(); }

  void remove_originals() {
    for (int pass = 0; pass < options_.max_passes; ++pass) {
      if (count_left() == 0) break;
      ++report_.passes;
      int removed = 0;
      for (VertexRole role : {VertexRole::curve, VertexRole::surface})
        for (VertexHandle v : originals(role))
          if (!mesh_.status(v).deleted() && collapse(v)) ++removed;
      report_.collapses += removed;
      if (removed == 0 && pass > 0) break;
      report_.swaps += delaunay_swaps();
      report_.swaps += unlock_swaps();
    }
    report_.originals_removed = report_.originals - count_left();
    report_.originals_kept_curve =
        static_cast<int>(originals(VertexRole::curve).size() + originals(VertexRole::fixed).size());
    report_.originals_kept_surface = count_left() - report_.originals_kept_curve;
  }

  // Swaps that lower the valence of the originals that are left: a vertex
  // with fewer triangles has fewer ways to fail a collapse (at valence 3 it
  // only replaces its fan by one triangle).
  int unlock_swaps() {
    int swaps = 0;
    for (VertexRole role : {VertexRole::curve, VertexRole::surface})
      for (VertexHandle v : originals(role)) {
        const int limit = static_cast<int>(mesh_.valence(v));
        for (int round = 0; round < limit && mesh_.valence(v) > 3; ++round) {
          EdgeHandle chosen;
          for (auto h : mesh_.voh_range(v))
            if (swap_ok(model_, h.edge(), options_.swap, reference_, fit_)) {
              chosen = h.edge();
              break;
            }
          if (!chosen.is_valid()) break;
          swap(chosen);
          ++swaps;
        }
      }
    return swaps;
  }

  int monochromatic_around(VertexHandle v, int label) const {
    int n = 0;
    for (auto f : mesh_.vf_range(v)) {
      bool same = true;
      for (auto u : mesh_.fv_range(f))
        if (u != v && model_.label(u) != label) same = false;
      n += same ? 1 : 0;
    }
    return n;
  }

  void label_kept_originals() {
    for (VertexRole role : {VertexRole::curve, VertexRole::surface, VertexRole::fixed})
      for (VertexHandle v : originals(role)) {
        if (model_.is_corner(v) && model_.label(v) != Model::kNone) continue;
        int mono[2] = {0, 0};
        model_.for_each_copy(v, [&](VertexHandle c) {
          mono[0] += monochromatic_around(c, 0);
          mono[1] += monochromatic_around(c, 1);
        });
        model_.set_label(v, mono[1] < mono[0] ? 1 : 0);
      }
  }

  double swap_gain(EdgeHandle e) const {
    const auto [a, b, c, d] = swap_quad(e);
    const auto cost = [&](VertexHandle x, VertexHandle y, VertexHandle z) {
      return pairing_cost({mesh_.point(x), mesh_.point(y), mesh_.point(z)},
                          {model_.label(x), model_.label(y), model_.label(z)});
    };
    return cost(a, b, c) + cost(b, a, d) - cost(a, d, c) - cost(d, b, c);
  }

  // The opposite vertices c (of halfedge 0) and d (of halfedge 1) of edge e = (a, b).
  std::array<VertexHandle, 4> swap_quad(EdgeHandle e) const {
    const HalfedgeHandle h = mesh_.halfedge_handle(e, 0), g = mesh_.halfedge_handle(e, 1);
    return {mesh_.from_vertex_handle(h), mesh_.to_vertex_handle(h),
            mesh_.to_vertex_handle(mesh_.next_halfedge_handle(h)), mesh_.to_vertex_handle(mesh_.next_halfedge_handle(g))};
  }

  // Swaps sound edges while `gain` of the swap is positive, each edge at most
  // max_swaps_per_edge times (the bound); the edges around a swapped one are
  // looked at again. Returns the swaps.
  template <class Gain>
  int swap_while(const SwapCheck& check, const Gain& gain) {
    std::vector<int> swaps_of(mesh_.n_edges(), 0);
    std::vector<char> queued(mesh_.n_edges(), 0);
    std::deque<EdgeHandle> queue;
    for (auto e : mesh_.edges())
      if (!e.deleted()) {
        queue.push_back(e);
        queued[e.idx()] = 1;
      }
    int total = 0;
    while (!queue.empty()) {
      const EdgeHandle e = queue.front();
      queue.pop_front();
      queued[e.idx()] = 0;
      if (swaps_of[e.idx()] >= options_.max_swaps_per_edge || is_feature_edge(model_, e)) continue;
      if (gain(e) <= kMinSwapGain || !swap_ok(model_, e, check, reference_, fit_)) continue;
      swap(e);
      ++swaps_of[e.idx()];
      ++total;
      for (int side = 0; side < 2; ++side)
        for (auto k : mesh_.fh_range(mesh_.face_handle(mesh_.halfedge_handle(e, side))))
          if (!queued[k.edge().idx()]) {
            queued[k.edge().idx()] = 1;
            queue.push_back(k.edge());
          }
    }
    return total;
  }

  // A Delaunay swap raises the smallest angle of the pair: no shape bound.
  int delaunay_swaps() {
    SwapCheck check = options_.swap;
    check.min_quality = 0;
    return swap_while(check, [this](EdgeHandle e) {
      const auto q = swap_quad(e);
      const Vec3 &a = mesh_.point(q[0]), &b = mesh_.point(q[1]), &c = mesh_.point(q[2]), &d = mesh_.point(q[3]);
      return clearly_delaunay(a, b, c, d) ? 0.0 : delaunay_excess(a, b, c, d);
    });
  }

  // The gain in right-angled triangles (an angle within 90 +- 15 degrees, the
  // issue's measure of T1) of swapping e where both diagonals of the pair's
  // quad join same-label vertices (labels x y x y around it), else none:
  // pairing removes either diagonal and makes the same quad, so such a swap
  // changes T1 only, never the quads. Not next to a curve: there pairing
  // splits a fan whose one interior edge would make a flat quad, and the
  // diagonal decides whether a fan has one.
  double diagonal_gain(EdgeHandle e) const {
    const auto [a, b, c, d] = swap_quad(e);
    const int la = model_.label(a), lc = model_.label(c);
    if (la != model_.label(b) || lc != model_.label(d) || la == lc) return 0;
    for (VertexHandle v : {a, b, c, d})
      if (vertex_role(model_, v) != VertexRole::surface) return 0;
    const auto right = [&](VertexHandle x, VertexHandle y, VertexHandle z) {
      return has_right_angle({mesh_.point(x), mesh_.point(y), mesh_.point(z)}) ? 1.0 : 0.0;
    };
    return right(a, d, c) + right(d, b, c) - right(a, b, c) - right(b, a, d);
  }

  // Swaps for pairing first; then, with the pairs settled, the diagonal of
  // each x y x y quad that makes more right-angled triangles.
  int quality_swaps() {
    const int pairing = swap_while(options_.swap, [this](EdgeHandle e) { return swap_gain(e); });
    return pairing + swap_while(options_.swap, [this](EdgeHandle e) { return diagonal_gain(e); });
  }

  RemeshResult finish() {
    compact(model_);
    update_curves(model_);
    model_.stage_records.clear();
    RemeshResult result;
    result.report = report_;
    result.t0_face.resize(mesh_.n_vertices());
    for (auto v : mesh_.vertices()) result.t0_face[v.idx()] = mesh_.property(vertex_t0_, v);
    mesh_.remove_property(original_);
    mesh_.remove_property(vertex_t0_);
    mesh_.remove_property(face_t0_);
    mesh_.remove_property(flat_on_t0_);
    return result;
  }

  Model& model_;
  TriMesh& mesh_;
  const PointSet& points_;
  const RemeshOptions& options_;
  CollapseOptions collapse_;
  OpenMesh::VPropHandleT<char> original_;  // a T0 vertex still to be removed
  OpenMesh::VPropHandleT<int> vertex_t0_;  // the T0 face the vertex lies on
  OpenMesh::FPropHandleT<int> face_t0_;    // the T0 face this triangle was cut from (or began as)
  OpenMesh::FPropHandleT<char> flat_on_t0_;  // the triangle lies on T0, in the plane of its T0 face (see in_flat_t0)
  std::vector<std::array<Vec3, 3>> t0_corners_;
  std::vector<Vec3> t0_normals_;
  std::vector<Vec3> t0_centre_;     // per T0 face: its centroid ...
  std::vector<double> t0_radius_;   // ... and the radius of the sphere about it that holds it
  std::vector<std::vector<FaceHandle>> pieces_;  // per T0 face: the faces cut from it (while inserting)
  std::vector<FaceHandle> last_piece_;           // per T0 face: where its last point fell
  std::size_t faces_seen_ = 0;                   // faces already in pieces_
  std::vector<char> t0_folded_;  // per T0 face: next to a fold-back of T0 (mark_folded_t0)
  std::vector<std::array<int, 3>> t0_adjacent_;  // per T0 face: its neighbours across its edges (-1: none)
  std::optional<TriangleTree> t0_tree_;
  static constexpr std::uint64_t kKeyBase = std::uint64_t(1) << 21;  // a triangle's key: 3 vertex indices below it
  mutable FitCache fit_known_;  // triangle key (in circulator order) -> fits
  struct T0Edge {
    Vec3 a, b;
    FaceHandle face;  // a face of T0 on it
  };
  std::vector<T0Edge> t0_edges_;  // the edges of T0 whose points are witnesses: all but those inside a plane
  std::vector<char> t0_planar_;   // per T0 vertex: all its edges inside a plane, so that it is no witness either
  std::vector<Vec3> witnesses_;                  // positions of the removed originals
  std::vector<std::vector<int>> face_witnesses_;  // per face: the witnesses it holds
  // Scratch of swap and collapse, kept for the capacity: the faces they
  // replace and the witnesses they hand on.
  std::vector<FaceHandle> faces_;
  std::vector<int> moving_;
  struct Piece {  // a face a change left, with its corners and ball
    FaceHandle face;
    std::array<Vec3, 3> corner;
    Sphere sphere;
  };
  std::vector<Piece> left_;                    // scratch of hand_over
  mutable std::vector<Sphere> after_spheres_;  // scratch of change_fits: balls of a change's new triangles
  ReferenceNormal reference_;
  ChangeFit fit_;
  double cos_fit_ = 0;
  double diagonal_ = 0;
  RemeshReport report_;
};

}  // namespace

RemeshResult remesh_to_points(Model& model, const PointSet& points, const RemeshOptions& options) {
  return Remesher(model, points, options).run();
}

}  // namespace lq

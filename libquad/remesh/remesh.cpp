#include "remesh/remesh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <limits>
#include <string>

#include "core/error.hpp"
#include "quality/triangle_tree.hpp"
#include "remesh/flip.hpp"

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

class Remesher {
 public:
  Remesher(Model& model, const PointSet& points, const RemeshOptions& options)
      : model_(model), mesh_(model.mesh), points_(points), options_(options) {
    mesh_.add_property(original_);
    mesh_.add_property(vertex_t0_);
    mesh_.add_property(face_t0_);
    Vec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
    for (auto v : mesh_.vertices()) {
      lo.minimize(mesh_.point(v));
      hi.maximize(mesh_.point(v));
      mesh_.property(original_, v) = 1;
      const auto f = *mesh_.vf_range(v).begin();
      mesh_.property(vertex_t0_, v) = f.is_valid() ? f.idx() : -1;
    }
    diagonal_ = mesh_.n_vertices() ? (hi - lo).norm() : 0;
    t0_corners_.resize(mesh_.n_faces());
    t0_normals_.resize(mesh_.n_faces());
    for (auto f : mesh_.faces()) {
      mesh_.property(face_t0_, f) = f.idx();
      int k = 0;
      for (auto u : mesh_.fv_range(f)) t0_corners_[f.idx()][k++] = mesh_.point(u);
      const auto& c = t0_corners_[f.idx()];
      t0_normals_[f.idx()] = ((c[1] - c[0]) % (c[2] - c[0])).normalize_cond();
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
    fit_ = [this](const std::array<Vec3, 3>& p, const std::array<VertexHandle, 3>& v) { return fits_t0(p, v); };
    cos_fit_ = std::cos(options.collapse.max_reference_angle * kDegree);
    collapse_ = options.collapse;
    collapse_.max_distance = options.max_distance_rel * diagonal_;
  }

  RemeshResult run() {
    validate_points();
    report_.points = static_cast<int>(points_.points.size());
    insert_corner_and_curve_points();
    insert_surface_points();
    count_originals();
    report_.swaps += delaunay_flips(model_, {}, fit_);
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

  // Whether a triangle (corners p, vertices v) lies within the distance bar of
  // T0 at its centroid and within the reference angle of the T0 face nearest
  // to it there. That face is sought from the T0 faces of its vertices by
  // steps to a nearer neighbour (T0 can be finer than T1), so the distance is
  // an upper bound.
  bool fits_t0(const std::array<Vec3, 3>& p, const std::array<VertexHandle, 3>& v) const {
    constexpr int kMaxSteps = 32;
    const Vec3 centroid = (p[0] + p[1] + p[2]) / 3;
    double best = std::numeric_limits<double>::infinity();
    int nearest = -1;
    for (VertexHandle u : v) {
      const int f = mesh_.property(vertex_t0_, u);
      if (f < 0) continue;
      const double d = t0_face_distance(centroid, f);
      if (d < best) best = d, nearest = f;
    }
    for (int step = 0; step < kMaxSteps && nearest >= 0; ++step) {
      int next = -1;
      for (int g : t0_adjacent_[nearest]) {
        if (g < 0) continue;
        const double d = t0_face_distance(centroid, g);
        if (d < best) best = d, next = g;
      }
      if (next < 0) break;
      nearest = next;
    }
    if (nearest < 0) return true;
    if (best > collapse_.max_distance) return false;
    const Vec3 n = ((p[1] - p[0]) % (p[2] - p[0])).normalize_cond();
    return (n | t0_normals_[nearest]) >= cos_fit_;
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
          if (!mesh_.status(v).deleted() && collapse_vertex(model_, v, collapse_, reference_, fit_)) ++removed;
      report_.collapses += removed;
      if (removed == 0 && pass > 0) break;
      report_.swaps += delaunay_flips(model_, {}, fit_);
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
          mesh_.flip(chosen);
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
    const HalfedgeHandle h = mesh_.halfedge_handle(e, 0), g = mesh_.halfedge_handle(e, 1);
    const VertexHandle a = mesh_.from_vertex_handle(h), b = mesh_.to_vertex_handle(h);
    const VertexHandle c = mesh_.to_vertex_handle(mesh_.next_halfedge_handle(h));
    const VertexHandle d = mesh_.to_vertex_handle(mesh_.next_halfedge_handle(g));
    const auto cost = [&](VertexHandle x, VertexHandle y, VertexHandle z) {
      return pairing_cost({mesh_.point(x), mesh_.point(y), mesh_.point(z)},
                          {model_.label(x), model_.label(y), model_.label(z)});
    };
    return cost(a, b, c) + cost(b, a, d) - cost(a, d, c) - cost(d, b, c);
  }

  int quality_swaps() {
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
      if (swap_gain(e) <= 1e-6 || !swap_ok(model_, e, options_.swap, reference_, fit_)) continue;
      mesh_.flip(e);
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
  std::vector<std::array<Vec3, 3>> t0_corners_;
  std::vector<Vec3> t0_normals_;
  std::vector<std::vector<FaceHandle>> pieces_;  // per T0 face: the faces cut from it (while inserting)
  std::vector<FaceHandle> last_piece_;           // per T0 face: where its last point fell
  std::size_t faces_seen_ = 0;                   // faces already in pieces_
  std::vector<std::array<int, 3>> t0_adjacent_;  // per T0 face: its neighbours across its edges (-1: none)
  ReferenceNormal reference_;
  ReferenceFit fit_;
  double cos_fit_ = 0;
  double diagonal_ = 0;
  RemeshReport report_;
};

}  // namespace

RemeshResult remesh_to_points(Model& model, const PointSet& points, const RemeshOptions& options) {
  return Remesher(model, points, options).run();
}

}  // namespace lq

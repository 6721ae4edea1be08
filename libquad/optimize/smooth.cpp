#include "optimize/smooth.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "optimize/projection.hpp"
#include "quality/triangle_tree.hpp"

namespace lq {
namespace {

constexpr int kNone = QuadModel::kNone;
// A quad whose sj is this close to 0 is flat or degenerate up to rounding: it
// counts as inverted, so that no move can collapse a quad onto a line.
constexpr double kFlatSj = 1e-6;
using Quad = std::array<VertexHandle, 4>;

// Verdict's quad scaled Jacobian (quality/quality.hpp), but with the principal
// normal turned to agree with `reference`: a quad folded over the surface has
// all its corners negative instead of looking valid. -1 when degenerate.
// With `own`, also the value against the quad's own normal (a zero
// reference): turning the normal negates every corner's term exactly, so the
// minimum one way is the negated maximum the other.
double oriented_scaled_jacobian(const std::array<Vec3, 4>& p, const Vec3& reference, double* own = nullptr) {
  if (own) *own = -1;
  Vec3 n = OpenMesh::cross((p[1] - p[0]) + (p[2] - p[3]), (p[2] - p[1]) + (p[3] - p[0]));
  const double len = n.norm();
  if (!(len > 0)) return -1;
  n /= len;
  const bool turned = OpenMesh::dot(n, reference) < 0;
  // Side k runs from p[k] to p[k + 1]; each length is taken once.
  std::array<Vec3, 4> side;
  std::array<double, 4> length;
  for (int k = 0; k < 4; ++k) {
    side[k] = p[(k + 1) % 4] - p[k];
    length[k] = side[k].norm();
  }
  double low = std::numeric_limits<double>::max(), high = -low;
  for (int k = 0; k < 4; ++k) {
    const int before = (k + 3) % 4;
    const double lengths = length[k] * length[before];
    if (!(lengths > 0)) return -1;
    const double term = OpenMesh::dot(OpenMesh::cross(side[k], -side[before]), n) / lengths;
    low = std::min(low, term);
    high = std::max(high, term);
  }
  if (own) *own = low;
  return turned ? -high : low;
}

// How a vertex may move.
enum class Freedom { Fixed, Curve, Surface };

struct Mobility {
  Freedom freedom = Freedom::Fixed;
  int id = kNone;  // curve id (Curve) or surface id (Surface)
};

class Smoother {
 public:
  Smoother(QuadModel& quads, const Model& t0, const T0Projector& projector, const SmoothOptions& options,
           SmoothReport& report)
      : quads_(quads), mesh_(quads.mesh), projector_(projector), options_(options), report_(report) {
    offset_allowance_ = options.fix_offset_rel * bbox_diagonal(t0.mesh);
    closeness_ = options.max_offset_rel * bbox_diagonal(t0.mesh);
    fit_allowance_ = options.fit_offset_rel * bbox_diagonal(t0.mesh);
    work_budget_ = static_cast<long>(options.work_per_quad) * static_cast<long>(mesh_.n_faces());
    for (auto f : mesh_.faces())
      if (mesh_.valence(f) != 4)
        throw InputError("smooth: face " + std::to_string(f.idx()) + " has " +
                         std::to_string(mesh_.valence(f)) + " sides; the input must be all-quad");
    if (mesh_.n_faces() == 0) throw InputError("smooth: the quad mesh has no face");
    orient_surfaces();
  }

  double global_min_sj() {
    double sj = std::numeric_limits<double>::max();
    for (auto f : mesh_.faces()) sj = std::min(sj, face_sj(f));
    return sj;
  }
  int count_inverted() {
    int n = 0;
    for (auto f : mesh_.faces()) n += face_sj(f) <= 0;
    return n;
  }
  long evaluations() const { return evaluations_; }

  void laplacian_pass();
  void merge_doublets();
  void fix_flat_quads(bool last);
  void untangle(bool valid_only = false);
  void rotate_edges();
  void split_low_quads();
  void jump_out_of_tangles(bool low = false);
  void collapse_low_quads(bool last);
  void fit_far_quads(const Model& t0);

  // Positions and projection hints, to revert a whole pass.
  struct Snapshot {
    std::vector<Vec3> points;
    std::vector<int> hints;
  };
  Snapshot snapshot() const {
    Snapshot s{std::vector<Vec3>(mesh_.n_vertices()), hints_};
    for (auto v : mesh_.vertices()) s.points[v.idx()] = mesh_.point(v);
    return s;
  }
  void restore(const Snapshot& s) {
    for (auto v : mesh_.vertices()) {
      mesh_.set_point(v, s.points[v.idx()]);
      touch(v);
    }
    hints_ = s.hints;
    update_reference_normals();
  }
  // Recomputes the reference normals of the faces a change reached since
  // their last computation (the others would project the same centroid again).
  void update_reference_normals() {
    for (auto f : mesh_.faces())
      if (reference_stale(f)) set_reference_normal(f);
  }

 private:
  // The corners of f, as fv_range gives them. The walk is bounded: a face
  // that is not a quad (a repair broke the mesh) throws instead of overflowing.
  Quad quad(FaceHandle f) const {
    Quad q;
    const HalfedgeHandle first = mesh_.halfedge_handle(f);
    int sides = 0;
    bool closed = false;
    if (!mesh_.status(f).deleted())
      for (HalfedgeHandle h = first; !closed && sides < 4 && mesh_.face_handle(h) == f; closed = h == first) {
        q[sides++] = mesh_.to_vertex_handle(h);
        h = mesh_.next_halfedge_handle(h);
      }
    if (!closed || sides != 4)
      throw MeshingError("smooth: face " + std::to_string(f.idx()) + " is not a quad after a local repair");
    return q;
  }
  double face_sj(FaceHandle f) {
    const Quad q = quad(f);
    return oriented_scaled_jacobian({mesh_.point(q[0]), mesh_.point(q[1]), mesh_.point(q[2]), mesh_.point(q[3])},
                                    reference_[f.idx()]);
  }
  Vec3 principal_normal(FaceHandle f) const {
    const Quad q = quad(f);
    const Vec3 p[4] = {mesh_.point(q[0]), mesh_.point(q[1]), mesh_.point(q[2]), mesh_.point(q[3])};
    return OpenMesh::cross((p[1] - p[0]) + (p[2] - p[3]), (p[2] - p[1]) + (p[3] - p[0]));
  }
  Vec3 centroid(FaceHandle f) const {
    Vec3 c(0, 0, 0);
    for (auto v : mesh_.fv_range(f)) c += mesh_.point(v);
    return c / 4;
  }
  // Change ticks, by model vertex: the last change of v's position, of a face
  // at v or of such a face's reference normal (changed_), and when the
  // optimisation of v last found no better position (stuck_, 0 for never).
  long& changed(VertexHandle v) {
    const auto n = static_cast<std::size_t>(quads_.num_model_vertices);
    if (changed_.size() < n) changed_.resize(n, 0), stuck_.resize(n, 0);
    return changed_[quads_.model_vertex(v)];
  }
  void touch(VertexHandle v) { changed(v) = ++tick_; }
  void touch_face(FaceHandle f) {
    for (auto v : mesh_.fv_range(f)) touch(v);
  }
  bool reference_stale(FaceHandle f) {
    if (f.idx() >= static_cast<int>(reference_tick_.size())) return true;
    for (auto v : mesh_.fv_range(f))
      if (changed(v) > reference_tick_[f.idx()]) return true;
    return false;
  }
  // Whether optimising v again would try exactly what failed last time:
  // nothing it depends on (its faces, their vertices and normals) changed since.
  bool still_stuck(VertexHandle v, const std::vector<FaceHandle>& faces) {
    changed(v);
    const long since = stuck_[quads_.model_vertex(v)];
    if (since == 0) return false;
    for (FaceHandle f : faces)
      for (auto w : mesh_.fv_range(f))
        if (changed(w) > since) return false;
    return true;
  }
  int& hint(VertexHandle v) {
    if (v.idx() >= static_cast<int>(hints_.size())) hints_.resize(mesh_.n_vertices(), -1);
    return hints_[v.idx()];
  }

  // The reference orientation of a face: the normal of the T0 triangle nearest
  // its centroid, turned by its surface's orientation (zero when its surface
  // is not in T0: then sj is measured against the quad's own normal).
  void set_reference_normal(FaceHandle f) {
    if (f.idx() >= static_cast<int>(reference_.size())) {
      reference_.resize(mesh_.n_faces(), Vec3(0, 0, 0));
      face_hints_.resize(mesh_.n_faces(), -1);
      offsets_.resize(mesh_.n_faces(), 0.0);
      reference_tick_.resize(mesh_.n_faces(), -1);
      projected_.resize(mesh_.n_faces(), std::nullopt);
    }
    const int surface = quads_.surface(f);
    Vec3 reference(0, 0, 0);
    if (projector_.has_surface(surface)) {
      int& h = face_hints_[f.idx()];
      // A first search starts at the triangle of the first neighbour by
      // handle that has one (see project()).
      if (h < 0) {
        FaceHandle first;
        for (auto g : mesh_.ff_range(f))
          if (g.idx() < static_cast<int>(face_hints_.size()) && face_hints_[g.idx()] >= 0 &&
              quads_.surface(g) == surface && (!first.is_valid() || g < first))
            first = g;
        if (first.is_valid()) h = face_hints_[first.idx()];
      }
      // A centroid projected last time lands on the same triangle again (the
      // search from it finds nothing strictly nearer): only moved ones are.
      const Vec3 c = centroid(f);
      if (projected_[f.idx()] != c) {
        offsets_[f.idx()] = (projector_.onto_surface(c, surface, h) - c).norm();
        projected_[f.idx()] = c;
      }
      auto it = orientation_.find(surface);
      reference = projector_.triangle_normal(h) * (it == orientation_.end() ? 1.0 : it->second);
    }
    if (reference != reference_[f.idx()]) {
      reference_[f.idx()] = reference;
      touch_face(f);
    }
    reference_tick_[f.idx()] = tick_;
  }
  // T0 and the quads may be wound oppositely: each surface takes the majority
  // orientation of its quads against T0.
  void orient_surfaces() {
    update_reference_normals();
    std::map<int, int> votes;
    for (auto f : mesh_.faces())
      votes[quads_.surface(f)] += OpenMesh::dot(principal_normal(f), reference_[f.idx()]) >= 0 ? 1 : -1;
    for (const auto& [surface, vote] : votes) orientation_[surface] = vote >= 0 ? 1.0 : -1.0;
    update_reference_normals();
  }

  Mobility mobility(VertexHandle v) const;
  std::vector<FaceHandle> faces_around(VertexHandle v) const {
    std::vector<FaceHandle> faces;
    quads_.for_each_copy(v, [&](VertexHandle c) {
      for (auto f : mesh_.vf_range(c)) faces.push_back(f);
    });
    return faces;
  }
  // How tangled some faces are, worst first: their number of inverted quads
  // (Verdict's sj <= 0, against the quad's own normal), of quads folded over
  // T0 (sj <= 0 only against T0's normal, which can be off where T0 is noisy),
  // then their minimum sj against T0. Raising the minimum alone can trade one
  // badly inverted quad for several slightly inverted ones.
  struct Tangle {
    int inverted = 0, folded = 0;
    double min_sj = std::numeric_limits<double>::max();
    bool better_than(const Tangle& other) const {
      if (inverted != other.inverted) return inverted < other.inverted;
      if (folded != other.folded) return folded < other.folded;
      return min_sj > other.min_sj + 1e-12;
    }
    void add(const std::array<Vec3, 4>& p, const Vec3& reference) {
      double own;
      const double sj = oriented_scaled_jacobian(p, reference, &own);
      if (sj <= kFlatSj) (own <= kFlatSj ? inverted : folded)++;
      min_sj = std::min(min_sj, sj);
    }
  };
  // The quads around one moving vertex, their corners read once: a trial
  // position only rewrites the corners that are copies of the vertex.
  struct Neighbourhood {
    std::vector<std::array<Vec3, 4>> corners;
    std::vector<std::array<bool, 4>> moving;
    std::vector<Vec3> references;
    std::size_t first = 0;  // better_at starts at the quad that ended its last call
  };
  Neighbourhood neighbourhood(VertexHandle v, const std::vector<FaceHandle>& faces) const {
    Neighbourhood n;
    const int model = quads_.model_vertex(v);
    for (FaceHandle f : faces) {
      const Quad q = quad(f);
      std::array<Vec3, 4> corners;
      std::array<bool, 4> moving;
      for (int i = 0; i < 4; ++i) {
        corners[i] = mesh_.point(q[i]);
        moving[i] = quads_.model_vertex(q[i]) == model;
      }
      n.corners.push_back(corners);
      n.moving.push_back(moving);
      n.references.push_back(reference_[f.idx()]);
    }
    return n;
  }
  bool out_of_work() const { return evaluations_ >= work_budget_; }
  Tangle tangle_at(Neighbourhood& n, const Vec3& p) {
    evaluations_ += static_cast<long>(n.corners.size());
    Tangle t;
    for (std::size_t f = 0; f < n.corners.size(); ++f) t.add(corners_at(n, f, p), n.references[f]);
    return t;
  }
  // Whether the tangle at p is better than `best`, and then that tangle in t.
  // Each quad only makes a tangle worse (one more inverted or folded, or a
  // lower minimum), so the first prefix of quads that is not better decides
  // no, and the quad that ended it goes first next time (the worst one of
  // most trials): the answer is tangle_at's, which counts the same work.
  bool better_at(Neighbourhood& n, const Vec3& p, const Tangle& best, Tangle& t) {
    evaluations_ += static_cast<long>(n.corners.size());
    t = Tangle{};
    const std::size_t size = n.corners.size();
    for (std::size_t k = 0; k < size; ++k) {
      const std::size_t f = (n.first + k) % size;
      t.add(corners_at(n, f, p), n.references[f]);
      if (!t.better_than(best)) {
        n.first = f;
        return false;
      }
    }
    return t.better_than(best);  // no quad: as tangle_at
  }
  const std::array<Vec3, 4>& corners_at(Neighbourhood& n, std::size_t f, const Vec3& p) const {
    for (int i = 0; i < 4; ++i)
      if (n.moving[f][i]) n.corners[f][i] = p;
    return n.corners[f];
  }
  Tangle tangle(const std::vector<FaceHandle>& faces) {
    Tangle t;
    for (FaceHandle f : faces) {
      const Quad q = quad(f);
      t.add({mesh_.point(q[0]), mesh_.point(q[1]), mesh_.point(q[2]), mesh_.point(q[3])}, reference_[f.idx()]);
    }
    return t;
  }
  // The largest distance of the faces' centroids to T0, or `floor` when that
  // is larger. A move may not raise it above both closeness_ and what it was:
  // moves that raise the quality by lifting quads off the surface are not
  // taken. A face whose distance to its hint triangle is within the running
  // maximum cannot raise it (the search from that hint finds no farther
  // point) and goes without a search.
  double max_offset(const std::vector<FaceHandle>& faces, double floor) const {
    double offset = floor;
    for (FaceHandle f : faces) {
      const int surface = quads_.surface(f);
      if (!projector_.has_surface(surface)) continue;
      int hint = face_hints_[f.idx()];  // a trial: the face's own hint stays
      const Vec3 c = centroid(f);
      if (projector_.triangle_distance(c, surface, hint) <= offset) continue;
      offset = std::max(offset, (projector_.onto_surface(c, surface, hint) - c).norm());
    }
    return offset;
  }
  // How far the faces are from T0, both ways: the largest distance of their
  // samples to T0 (T0Projector::quad_offset) and of the T0 witnesses they
  // hold to the nearest of them, or fit_allowance_ when that is larger (the
  // fit tells apart only distances beyond it). Stops early once above `limit`.
  double far_offset(const std::vector<FaceHandle>& faces,
                    double limit = std::numeric_limits<double>::max()) const {
    double offset = fit_allowance_;
    for (FaceHandle f : faces) {
      const int surface = quads_.surface(f);
      if (projector_.has_surface(surface)) offset = face_offset(f, surface, offset);
      if (offset > limit) return offset;
    }
    // A witness within the running maximum of one of the faces (its holder
    // first, likely the nearest) cannot raise it: the others go unmeasured.
    for (FaceHandle f : faces)
      for (int w : held_[f.idx()]) {
        double nearest = quad_distance(witnesses_[w], f);
        for (auto g = faces.begin(); nearest > offset && g != faces.end(); ++g)
          if (*g != f) nearest = std::min(nearest, quad_distance(witnesses_[w], *g));
        offset = std::max(offset, nearest);
        if (offset > limit) return offset;
      }
    return offset;
  }
  // The distance of f to `surface` of T0, or floor when larger (T0Projector::quad_offset).
  double face_offset(FaceHandle f, int surface, double floor) const {
    const Quad q = quad(f);
    int hint = face_hints_[f.idx()];  // a trial: the face's own hint stays
    if (f.idx() >= static_cast<int>(sample_triangles_.size()))
      sample_triangles_.resize(mesh_.n_faces(), {-1, -1, -1, -1, -1, -1});
    return projector_.quad_offset({mesh_.point(q[0]), mesh_.point(q[1]), mesh_.point(q[2]), mesh_.point(q[3])}, surface,
                                  hint, floor, sample_triangles_[f.idx()]);
  }
  // The distance of p to quad f: the farther of its two splits' distances.
  double quad_distance(const Vec3& p, FaceHandle f) const {
    const Quad q = quad(f);
    const Vec3 c[4] = {mesh_.point(q[0]), mesh_.point(q[1]), mesh_.point(q[2]), mesh_.point(q[3])};
    auto to = [&](int a, int b, int d) { return (closest_point_on_triangle(p, c[a], c[b], c[d]) - p).norm(); };
    return std::max(std::min(to(0, 1, 2), to(0, 2, 3)), std::min(to(1, 2, 3), to(1, 3, 0)));
  }
  // The face of `faces` nearest to p, and its distance.
  std::pair<FaceHandle, double> nearest_quad(const Vec3& p, const std::vector<FaceHandle>& faces) const {
    std::pair<FaceHandle, double> best{FaceHandle(), std::numeric_limits<double>::max()};
    for (FaceHandle f : faces)
      if (const double d = quad_distance(p, f); d < best.second) best = {f, d};
    return best;
  }
  // Witnesses of T0 (its vertices, where the quads cut corners off T0's
  // bumps and tips), each held by a quad near it.
  void hold_witnesses(const Model& t0) {
    const TriangleTree tree(mesh_);
    std::vector<char> seen(static_cast<std::size_t>(t0.num_model_vertices), 0);
    held_.assign(mesh_.n_faces(), {});
    witnesses_.clear();
    FaceHandle hint;
    for (auto v : t0.mesh.vertices()) {
      if (v.deleted() || std::exchange(seen[t0.model_vertex(v)], 1)) continue;
      const Vec3 p = t0.mesh.point(v);
      hint = tree.closest(p, hint).face;
      held_[hint.idx()].push_back(static_cast<int>(witnesses_.size()));
      witnesses_.push_back(p);
    }
  }
  // The witnesses that some faces hold go to the nearest of them (after a move).
  void rehold(const std::vector<FaceHandle>& faces) {
    std::vector<int> ids;
    for (FaceHandle f : faces) {
      ids.insert(ids.end(), held_[f.idx()].begin(), held_[f.idx()].end());
      held_[f.idx()].clear();
    }
    for (int w : ids) held_[nearest_quad(witnesses_[w], faces).first.idx()].push_back(w);
  }
  double local_min_sj(const std::vector<FaceHandle>& faces) {
    double sj = std::numeric_limits<double>::max();
    for (FaceHandle f : faces) sj = std::min(sj, face_sj(f));
    return sj;
  }
  std::vector<VertexHandle> curve_neighbours(VertexHandle v, int curve) const;
  bool laplacian_target(VertexHandle v, const Mobility& m, Vec3& target) const;
  Vec3 project(VertexHandle v, const Mobility& m, const Vec3& p) {
    if (m.freedom == Freedom::Curve) return projector_.onto_curve(p, m.id, hint(v));
    int& h = hint(v);
    // A first search starts at the triangle of v's first face by handle (a
    // box search around it instead of a nearest-boxes one; not by the
    // halfedge order, which differs between a mesh read back from a file and
    // the one the pipeline holds).
    if (h < 0) {
      FaceHandle first;
      for (auto f : mesh_.vf_range(v))
        if (!first.is_valid() || f < first) first = f;
      if (first.is_valid() && first.idx() < static_cast<int>(face_hints_.size())) h = face_hints_[first.idx()];
    }
    return projector_.onto_surface(p, m.id, h);
  }
  // Moves v (all copies) to the projection of p if the sj rule allows it.
  bool try_move(VertexHandle v, const Mobility& m, const Vec3& p, const std::vector<FaceHandle>& faces,
                const Tangle& before);
  bool optimize_vertex(VertexHandle v);
  double mean_edge_length(VertexHandle v) const;
  std::vector<Vec3> search_directions(VertexHandle v, const Mobility& m, const std::vector<FaceHandle>& faces) const;
  bool fit_vertex(VertexHandle v, double floor);
  bool try_jump(const std::vector<VertexHandle>& movers);

  std::vector<FaceHandle> replace_faces(const std::vector<FaceHandle>& old_faces, const std::vector<Quad>& new_quads,
                                        int surface);
  std::vector<FaceHandle> add_quads(const std::vector<Quad>& quads, const std::vector<int>& surfaces,
                                    const std::map<std::pair<int, int>, int>& curve_of);
  // An edge by its two vertex indices, smaller first.
  std::pair<int, int> edge_key(HalfedgeHandle h) const {
    const int a = mesh_.from_vertex_handle(h).idx(), b = mesh_.to_vertex_handle(h).idx();
    return {std::min(a, b), std::max(a, b)};
  }
  // Whether three sides of f lie on one curve (all its corners on it).
  bool caps_curve(FaceHandle f) const {
    std::array<int, 4> ids;
    int n = 0;
    for (auto h : mesh_.fh_range(f))
      if (quads_.is_curve(mesh_.edge_handle(h))) ids[n++] = quads_.curve(mesh_.edge_handle(h));
    for (int i = 0; i < n; ++i)
      if (std::count(ids.begin(), ids.begin() + n, ids[i]) >= 3) return true;
    return false;
  }
  bool splits_fan(HalfedgeHandle h) const {
    return mesh_.is_boundary(mesh_.edge_handle(h)) || quads_.is_curve(mesh_.edge_handle(h));
  }
  bool hexagon_of(HalfedgeHandle shared, std::array<VertexHandle, 6>& ring) const;
  bool try_hexagon_fix(VertexHandle v, HalfedgeHandle shared, bool last);
  bool try_inner_quad_split(FaceHandle f);
  bool try_rotate_edge(HalfedgeHandle shared);
  bool try_diagonal_collapse(FaceHandle f, VertexHandle gone, bool with_ring);
  // A doublet: an interior surface vertex v with two quads (v, a, x, b) and
  // (v, b, y, a) of one surface; both become the quad (a, x, b, y).
  bool doublet(VertexHandle v, std::array<FaceHandle, 2>& faces, Quad& merged) const;
  // The face of the halfedge a->b, invalid when there is none: a repair that
  // is undone rebuilds its faces under new handles, the same quads in the same
  // orientation, so callers that try again find their face by two corners.
  FaceHandle face_from(VertexHandle a, VertexHandle b) const {
    const HalfedgeHandle h = mesh_.find_halfedge(a, b);
    return h.is_valid() ? mesh_.face_handle(h) : FaceHandle();
  }
  // Whether v can lose one edge: an interior vertex must keep three (two would
  // be a doublet), one on a curve or boundary two.
  bool keeps_enough_edges(VertexHandle v) const {
    bool on_curve = false;
    for (auto h : mesh_.voh_range(v)) on_curve = on_curve || splits_fan(h);
    return mesh_.valence(v) >= (on_curve ? 3u : 4u);
  }

  QuadModel& quads_;
  PolyMesh& mesh_;
  const T0Projector& projector_;
  const SmoothOptions& options_;
  SmoothReport& report_;
  std::vector<int> hints_;        // per quad vertex: t0 triangle (surface) or t0 edge (curve)
  std::map<int, Vec3> anchors_;   // per optimised vertex: where its first optimisation started
  std::vector<Vec3> reference_;   // per face: unit reference normal, or zero
  std::vector<int> face_hints_;   // per face: t0 triangle nearest its centroid
  std::vector<double> offsets_;   // per face: distance of its centroid to T0
  std::vector<std::optional<Vec3>> projected_;  // per face: the centroid offsets_ and face_hints_ are for
  // per face: the T0 triangles its samples last found, bounds only (a cache, hence mutable)
  mutable std::vector<T0Projector::SampleTriangles> sample_triangles_;
  std::vector<Vec3> witnesses_;   // T0 vertices, one per model vertex (fit_far_quads)
  std::vector<std::vector<int>> held_;  // per face: the witnesses it holds
  std::map<int, double> orientation_;  // per surface: +1 or -1
  std::vector<long> reference_tick_;   // per face: tick_ when its reference normal was computed
  std::vector<long> changed_, stuck_;  // see changed()
  double offset_allowance_ = 0;        // options_.fix_offset_rel times T0's bounding-box diagonal
  double closeness_ = 0;               // options_.max_offset_rel times T0's bounding-box diagonal
  double fit_allowance_ = 0;           // options_.fit_offset_rel times T0's bounding-box diagonal
  long evaluations_ = 0;               // quads counted by tangle_at and better_at so far
  long work_budget_ = 0;               // evaluations after which only tangles are worked on
  long tick_ = 0;
};

// Corners never move; a curve vertex slides on its one curve; a vertex on two
// curves, on an unmarked open boundary, on copies without a curve (a
// non-manifold point), or whose curve or surface T0 lacks, stays put.
Mobility Smoother::mobility(VertexHandle v) const {
  if (quads_.is_corner(v)) return {};
  std::set<int> curves;
  bool unmarked_boundary = false, has_face = false;
  quads_.for_each_copy(v, [&](VertexHandle c) {
    for (auto h : mesh_.voh_range(c)) {
      const EdgeHandle e = mesh_.edge_handle(h);
      if (quads_.is_curve(e)) curves.insert(quads_.curve(e));
      else if (mesh_.is_boundary(e)) unmarked_boundary = true;
    }
    if (mesh_.vf_range(c).begin() != mesh_.vf_range(c).end()) has_face = true;
  });
  if (!has_face || unmarked_boundary || curves.size() > 1) return {};
  if (curves.size() == 1) {
    const int curve = *curves.begin();
    if (!projector_.has_curve(curve)) return {};
    return {Freedom::Curve, curve};
  }
  if (quads_.has_copies(v)) return {};
  const int surface = quads_.surface(*mesh_.vf_range(v).begin());
  if (!projector_.has_surface(surface)) return {};
  return {Freedom::Surface, surface};
}

// The neighbours of v along `curve`, one per model vertex, over all sheets.
std::vector<VertexHandle> Smoother::curve_neighbours(VertexHandle v, int curve) const {
  std::vector<VertexHandle> result;
  std::set<int> seen;
  quads_.for_each_copy(v, [&](VertexHandle c) {
    for (auto h : mesh_.voh_range(c))
      if (quads_.curve(mesh_.edge_handle(h)) == curve &&
          seen.insert(quads_.model_vertex(mesh_.to_vertex_handle(h))).second)
        result.push_back(mesh_.to_vertex_handle(h));
  });
  return result;
}

// The centre of the opposite-label neighbours (paper 5.2): in a bipartite quad
// mesh these are the quad-edge neighbours. On a curve: its two curve neighbours.
bool Smoother::laplacian_target(VertexHandle v, const Mobility& m, Vec3& target) const {
  std::vector<VertexHandle> neighbours;
  if (m.freedom == Freedom::Curve) {
    neighbours = curve_neighbours(v, m.id);
    if (neighbours.size() != 2) return false;  // a curve end that is not a corner
  } else {
    for (auto w : mesh_.vv_range(v)) neighbours.push_back(w);
    if (neighbours.empty()) return false;
  }
  target = Vec3(0, 0, 0);
  for (VertexHandle w : neighbours) target += mesh_.point(w);
  target /= static_cast<double>(neighbours.size());
  return true;
}

// The sj rule: no quad may end flat or inverted, and the local minimum may only drop
// when it stays above the floor. A tangled neighbourhood (one flat or inverted) accepts
// any move that makes it less tangled.
bool Smoother::try_move(VertexHandle v, const Mobility& m, const Vec3& p, const std::vector<FaceHandle>& faces,
                        const Tangle& before) {
  const Vec3 old_point = mesh_.point(v);
  const int old_hint = hint(v);
  const Vec3 new_point = project(v, m, p);
  quads_.set_point(v, new_point);
  const Tangle after = tangle(faces);
  // Half an allowance more than before: the first pass pulls vertices that
  // are off T0 onto it. The old offset is only measured when the new one is
  // above closeness_ (most moves stay within it).
  const auto near_enough = [&] {
    const double offset = max_offset(faces, closeness_);
    if (offset <= closeness_) return true;
    quads_.set_point(v, old_point);
    const double old_offset = max_offset(faces, 0.5 * closeness_);  // at most that adds up to closeness_
    quads_.set_point(v, new_point);
    return offset <= old_offset + 0.5 * closeness_;
  };
  const bool accept = (before.min_sj <= kFlatSj ? after.better_than(before)
                                                : after.min_sj > kFlatSj && (after.min_sj >= before.min_sj || after.min_sj >= options_.sj_floor)) &&
                      near_enough();
  if (!accept) {
    quads_.set_point(v, old_point);
    hint(v) = old_hint;
  } else {
    touch(v);
  }
  return accept;
}

void Smoother::laplacian_pass() {
  update_reference_normals();
  std::vector<char> done(quads_.num_model_vertices, 0);
  for (auto v : mesh_.vertices()) {
    char& d = done[quads_.model_vertex(v)];
    if (d) continue;
    d = 1;
    const Mobility m = mobility(v);
    Vec3 target;
    if (m.freedom == Freedom::Fixed || !laplacian_target(v, m, target)) continue;
    const std::vector<FaceHandle> faces = faces_around(v);
    if (!try_move(v, m, target, faces, tangle(faces))) ++report_.moves_undone;
  }
}

// Derivative-free untangling (compass search: fewer inverted quads, then a higher minimum sj): steps
// along the tangent directions (on a curve: towards its neighbours), halving
// the step when none improves. v stays within its mean edge length of where its
// first optimisation started, so untangling cannot drag quads across the surface. Returns whether v moved.
bool Smoother::optimize_vertex(VertexHandle v) {
  const Mobility m = mobility(v);
  if (m.freedom == Freedom::Fixed) return false;
  const std::vector<FaceHandle> faces = faces_around(v);
  if (still_stuck(v, faces)) return false;
  const double radius = mean_edge_length(v);
  if (radius < 0) return false;
  double step = radius / 2;
  // Every round and repair optimises again: the bound holds from the first start.
  const Vec3 start = anchors_.emplace(v.idx(), mesh_.point(v)).first->second;
  const std::vector<Vec3> directions = search_directions(v, m, faces);
  Neighbourhood around = neighbourhood(v, faces);
  Tangle best = tangle_at(around, mesh_.point(v));
  // The offset allowed to a better trial: closeness_, or the offset where v
  // stands when that is larger (measured on the first trial beyond closeness_).
  double allowed = -1;
  bool moved = false;
  constexpr int kMaxSteps = 40;
  const double min_step = step * 1e-3;
  for (int iteration = 0; iteration < kMaxSteps && step > min_step; ++iteration) {
    bool improved = false;
    for (const Vec3& d : directions) {
      const Vec3 old_point = mesh_.point(v);
      const int old_hint = hint(v);
      const Vec3 trial = project(v, m, old_point + step * d);
      // A trial beyond the radius goes unmeasured but counts towards the
      // work budget like any other.
      Tangle t;
      const bool inside = (trial - start).norm() <= radius;
      if (!inside) evaluations_ += static_cast<long>(around.corners.size());
      if (inside && better_at(around, trial, best, t)) {
        quads_.set_point(v, trial);
        const double offset = max_offset(faces, closeness_);
        if (offset > closeness_ && allowed < 0) {
          quads_.set_point(v, old_point);
          allowed = max_offset(faces, closeness_);
          quads_.set_point(v, trial);
        }
        if (offset > std::max(closeness_, allowed)) {
          quads_.set_point(v, old_point);
          hint(v) = old_hint;
          continue;
        }
        allowed = offset;
        best = t;
        improved = moved = true;
        break;
      }
      hint(v) = old_hint;
    }
    if (!improved) step *= 0.5;
  }
  if (moved) touch(v);
  else stuck_[quads_.model_vertex(v)] = ++tick_;
  return moved;
}

// The mean length of v's edges, -1 when it has none.
double Smoother::mean_edge_length(VertexHandle v) const {
  double length = 0;
  int edges = 0;
  for (auto w : mesh_.vv_range(v)) length += (mesh_.point(w) - mesh_.point(v)).norm(), ++edges;
  return edges == 0 ? -1 : length / edges;
}

// The steps of the compass search: on a curve towards its neighbours, on a
// surface eight directions in the tangent plane of v's faces.
std::vector<Vec3> Smoother::search_directions(VertexHandle v, const Mobility& m,
                                              const std::vector<FaceHandle>& faces) const {
  std::vector<Vec3> directions;
  if (m.freedom == Freedom::Curve) {
    for (VertexHandle w : curve_neighbours(v, m.id))
      directions.push_back((mesh_.point(w) - mesh_.point(v)).normalize_cond());
    return directions;
  }
  Vec3 n(0, 0, 0);
  for (FaceHandle f : faces) n += reference_[f.idx()];
  if (!(n.norm() > 0)) {
    for (FaceHandle f : faces) n += principal_normal(f);
  }
  n.normalize_cond();
  const Vec3 seed = std::abs(n[0]) < 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
  const Vec3 t1 = OpenMesh::cross(n, seed).normalize_cond(), t2 = OpenMesh::cross(n, t1);
  for (int k = 0; k < 8; ++k) directions.push_back(std::cos(k * M_PI / 4) * t1 + std::sin(k * M_PI / 4) * t2);
  return directions;
}

// Brings v's quads closer to T0 (both ways, as far_offset measures) by a
// compass search within its mean edge length: no quad may end flat or
// inverted, nor the local minimum sj drop below both its value before and
// `floor`. Returns whether v moved.
bool Smoother::fit_vertex(VertexHandle v, double floor) {
  const Mobility m = mobility(v);
  if (m.freedom == Freedom::Fixed) return false;
  const std::vector<FaceHandle> faces = faces_around(v);
  const double radius = mean_edge_length(v);
  if (!(radius > 0)) return false;
  const Vec3 start = mesh_.point(v);
  const std::vector<Vec3> directions = search_directions(v, m, faces);
  Neighbourhood around = neighbourhood(v, faces);
  const Tangle before = tangle_at(around, start);
  auto allowed = [&](const Tangle& t) {
    return before.min_sj <= kFlatSj ? !before.better_than(t)
                                    : t.min_sj > kFlatSj && (t.min_sj >= before.min_sj || t.min_sj >= floor);
  };
  double best = far_offset(faces);
  bool moved = false;
  constexpr int kMaxSteps = 20;
  double step = radius / 4;
  const double min_step = step * 1e-2;
  for (int iteration = 0; iteration < kMaxSteps && step > min_step && best > fit_allowance_; ++iteration) {
    bool improved = false;
    for (const Vec3& d : directions) {
      const Vec3 old_point = mesh_.point(v);
      const int old_hint = hint(v);
      const Vec3 trial = project(v, m, old_point + step * d);
      if ((trial - start).norm() > radius || !allowed(tangle_at(around, trial))) {
        hint(v) = old_hint;
        continue;
      }
      quads_.set_point(v, trial);
      if (const double offset = far_offset(faces, best); offset < best) {
        best = offset;
        improved = moved = true;
        break;
      }
      quads_.set_point(v, old_point);
      hint(v) = old_hint;
    }
    if (!improved) step *= 0.5;
  }
  if (moved) {
    touch(v);
    rehold(faces);
  }
  return moved;
}

// Last, the vertices of the quads farther from T0 than the allowance, both
// ways (far_offset), are fitted, a bounded number of rounds. The moves only
// watch the quads' centroids, and the largest distances lie elsewhere: on
// the quads' triangles (their chords over a bump, a twisted quad's
// diagonals) and at T0 vertices that the quads cut off (a horn's tip). The
// fit may lower a local minimum sj down to fit_sj_floor, or to the mesh's
// minimum among valid quads where that is higher, so the minimum the stats
// report stays (a quad folded over T0 has a negative sj here: with it the
// fit took valid quads down to nothing, spot 0.069 -> 0.0001). A vertex
// that found no better place is not tried again.
void Smoother::fit_far_quads(const Model& t0) {
  update_reference_normals();
  hold_witnesses(t0);
  double lowest = std::numeric_limits<double>::max();
  for (auto f : mesh_.faces())
    if (const double sj = face_sj(f); sj > kFlatSj) lowest = std::min(lowest, sj);
  const double floor = std::max(lowest, options_.fit_sj_floor);
  std::set<int> stuck;
  // Per face (the fit moves vertices only): whether it was far, and the tick
  // when that was measured; a face none of whose corners moved since is as
  // far as it was (its samples and the witnesses it holds depend on its
  // corners alone).
  std::vector<char> far(mesh_.n_faces(), 0);
  std::vector<long> measured(mesh_.n_faces(), -1);
  auto is_far = [&](FaceHandle f) {
    bool moved = measured[f.idx()] < 0;
    for (auto v : mesh_.fv_range(f)) moved = moved || changed(v) > measured[f.idx()];
    if (moved) {
      far[f.idx()] = far_offset({f}, fit_allowance_) > fit_allowance_;
      measured[f.idx()] = tick_;
    }
    return far[f.idx()] != 0;
  };
  for (int round = 0; round < options_.untangle_rounds; ++round) {
    std::vector<VertexHandle> vertices;
    std::set<int> seen = stuck;
    for (auto f : mesh_.faces())
      if (is_far(f))
        for (auto v : mesh_.fv_range(f))
          if (seen.insert(quads_.model_vertex(v)).second) vertices.push_back(v);
    int moves = 0;
    for (VertexHandle v : vertices) {
      if (out_of_work()) return;
      if (fit_vertex(v, floor)) ++moves;
      else stuck.insert(quads_.model_vertex(v));
    }
    if (moves == 0) return;
    update_reference_normals();
  }
}

void Smoother::untangle(bool valid_only) {
  update_reference_normals();
  for (int round = 0; round < options_.untangle_rounds; ++round) {
    std::vector<VertexHandle> vertices;
    std::set<int> seen;
    for (auto f : mesh_.faces())
      if (face_sj(f) < options_.sj_floor)
        for (auto v : mesh_.fv_range(f))
          if (seen.insert(quads_.model_vertex(v)).second) vertices.push_back(v);
    if (vertices.empty()) return;
    int moves = 0;
    for (VertexHandle v : vertices) {
      // Out of work, only tangles are still optimised.
      if (valid_only && out_of_work()) {
        report_.vertices_untangled += moves;
        return;
      }
      if (valid_only || out_of_work()) {
        const Tangle around = tangle(faces_around(v));
        if ((around.inverted + around.folded > 0) == valid_only) continue;
      }
      moves += optimize_vertex(v);
    }
    report_.vertices_untangled += moves;
    if (moves == 0) return;
  }
}

// New faces take their edges' curve ids from `curve_of` (keyed by vertex
// pair), kNone for edges that were not there. Returns no face, and adds none,
// when a quad does not fit the mesh.
std::vector<FaceHandle> Smoother::add_quads(const std::vector<Quad>& quads, const std::vector<int>& surfaces,
                                            const std::map<std::pair<int, int>, int>& curve_of) {
  std::vector<FaceHandle> added;
  for (const Quad& q : quads) {
    const FaceHandle f = mesh_.add_face(std::vector<VertexHandle>(q.begin(), q.end()));
    if (!f.is_valid()) {
      for (FaceHandle g : added) mesh_.delete_face(g, false);
      return {};
    }
    added.push_back(f);
  }
  for (std::size_t i = 0; i < added.size(); ++i) {
    mesh_.property(quads_.f_surface, added[i]) = surfaces[i];
    for (auto h : mesh_.fh_range(added[i])) {
      auto it = curve_of.find(edge_key(h));
      mesh_.property(quads_.e_curve, mesh_.edge_handle(h)) = it == curve_of.end() ? kNone : it->second;
    }
    set_reference_normal(added[i]);
  }
  return added;
}

// Replaces old_faces by new_quads (all of `surface`), keeping the curve ids of
// the edges that survive; puts the old faces back when the new ones do not fit.
std::vector<FaceHandle> Smoother::replace_faces(const std::vector<FaceHandle>& old_faces,
                                                const std::vector<Quad>& new_quads, int surface) {
  std::map<std::pair<int, int>, int> curve_of;
  std::vector<Quad> old_quads;
  std::vector<int> old_surfaces;
  for (FaceHandle f : old_faces) {
    old_quads.push_back(quad(f));
    old_surfaces.push_back(quads_.surface(f));
    for (auto h : mesh_.fh_range(f))
      curve_of[edge_key(h)] = quads_.curve(mesh_.edge_handle(h));
    touch_face(f);
  }
  for (FaceHandle f : old_faces) mesh_.delete_face(f, false);
  for (const Quad& q : new_quads)
    for (VertexHandle v : q) touch(v);
  std::vector<FaceHandle> added = add_quads(new_quads, std::vector<int>(new_quads.size(), surface), curve_of);
  if (added.empty() && add_quads(old_quads, old_surfaces, curve_of).empty())
    throw MeshingError("smooth: a local repair could not restore the faces it removed");
  return added;
}

bool Smoother::doublet(VertexHandle v, std::array<FaceHandle, 2>& faces, Quad& merged) const {
  if (mesh_.valence(v) != 2 || mesh_.is_boundary(v) || mobility(v).freedom != Freedom::Surface) return false;
  const HalfedgeHandle h = mesh_.halfedge_handle(v);
  const FaceHandle f1 = mesh_.face_handle(h), f2 = mesh_.opposite_face_handle(h);
  if (f1 == f2 || quads_.surface(f1) != quads_.surface(f2)) return false;
  // f1 holds h = v->a: (v, a, x, b).
  const VertexHandle a = mesh_.to_vertex_handle(h);
  const VertexHandle x = mesh_.to_vertex_handle(mesh_.next_halfedge_handle(h));
  const VertexHandle b = mesh_.to_vertex_handle(mesh_.next_halfedge_handle(mesh_.next_halfedge_handle(h)));
  // f2 holds the opposite halfedge a->v: (a, v, b, y).
  const VertexHandle y = mesh_.from_vertex_handle(mesh_.prev_halfedge_handle(mesh_.opposite_halfedge_handle(h)));
  if (x == y || a == b) return false;
  faces = {f1, f2};
  merged = Quad{a, x, b, y};
  return true;
}

// Doublets are merged (both quads become one) and their vertex goes.
void Smoother::merge_doublets() {
  const std::size_t max_sweeps = mesh_.n_vertices();
  for (std::size_t sweep = 0; sweep < max_sweeps; ++sweep) {
    int merged = 0;
    for (auto v : mesh_.vertices()) {
      std::array<FaceHandle, 2> faces;
      Quad merged_quad;
      if (!doublet(v, faces, merged_quad)) continue;
      if (replace_faces({faces[0], faces[1]}, {merged_quad}, quads_.surface(faces[0])).empty()) continue;
      mesh_.delete_vertex(v, false);
      ++merged;
    }
    report_.doublets_removed += merged;
    if (merged == 0) return;
  }
}

// The hexagon of the two quads on either side of `shared` (not a curve, not
// on the boundary, one surface): the quad of `shared` from its end, then the
// other quad's two vertices off the shared edge. False when the quads share
// more than that edge.
bool Smoother::hexagon_of(HalfedgeHandle shared, std::array<VertexHandle, 6>& ring) const {
  const HalfedgeHandle across = mesh_.opposite_halfedge_handle(shared);
  if (mesh_.is_boundary(shared) || mesh_.is_boundary(across) || quads_.is_curve(mesh_.edge_handle(shared)))
    return false;
  if (quads_.surface(mesh_.face_handle(shared)) != quads_.surface(mesh_.face_handle(across))) return false;
  ring[0] = mesh_.to_vertex_handle(shared);
  HalfedgeHandle h = shared;
  for (int i = 1; i < 4; ++i) ring[i] = mesh_.to_vertex_handle(h = mesh_.next_halfedge_handle(h));
  h = mesh_.next_halfedge_handle(across);
  ring[4] = mesh_.to_vertex_handle(h);
  ring[5] = mesh_.to_vertex_handle(mesh_.next_halfedge_handle(h));
  return std::set<VertexHandle>(ring.begin(), ring.end()).size() == 6;
}

// A curve vertex v whose fan between two curve (or boundary) edges is a single
// quad Q = (a, v, b, c) nearly straight at v. Q and its neighbour N across the
// edge `shared` (c-a or b-c) form a hexagon H0..H5, labelled so that H1-H2 is
// a curve edge at v and v is H1 or H2. It is remeshed with two new vertices P
// (joined to H2, H4) and R (joined to H1, H5, P) into the four quads
//   (H1, H2, P, R), (H2, H3, H4, P), (P, H4, H5, R), (H0, H1, R, H5),
// which gives v a second quad: the irregular vertex moves inside, to P and R
// (valence 3). Undone unless the minimum sj of the region increases.
bool Smoother::try_hexagon_fix(VertexHandle v, HalfedgeHandle shared, bool last) {
  // ring: (a, v, b, c, d, x) when shared = c->a, (c, a, v, b, y, e) when shared = b->c.
  std::array<VertexHandle, 6> ring;
  if (!hexagon_of(shared, ring)) return false;
  if (ring[1] != v && ring[2] != v) return false;
  const FaceHandle q = mesh_.face_handle(shared), n = mesh_.opposite_face_handle(shared);
  // H = (x, a, v, b, c, d) or (a, v, b, y, e, c): H1-H2 is a curve edge at v.
  std::array<VertexHandle, 6> H;
  const int offset = ring[1] == v ? 5 : 1;
  for (int i = 0; i < 6; ++i) H[i] = ring[(i + offset) % 6];

  const double before = std::min(face_sj(q), face_sj(n));
  if (last && face_sj(q) >= options_.sj_floor) return false;
  const double old_offset = std::max(offsets_[q.idx()], offsets_[n.idx()]);
  const int surface = quads_.surface(q);
  const Vec3 p_point = (mesh_.point(H[1]) + mesh_.point(H[2]) + mesh_.point(H[4]) + mesh_.point(H[5])) / 4;
  const Vec3 r_point = (mesh_.point(H[0]) + mesh_.point(H[1]) + mesh_.point(H[4]) + mesh_.point(H[5])) / 4;
  const VertexHandle P = quads_.add_vertex(p_point), R = quads_.add_vertex(r_point);
  // Bipartite labels: P joins H2 and H4, R joins H1 and H5.
  if (quads_.label(H[2]) != kNone) {
    quads_.set_label(P, 1 - quads_.label(H[2]));
    quads_.set_label(R, quads_.label(H[2]));
  }
  const std::vector<FaceHandle> added =
      replace_faces({q, n}, {Quad{H[1], H[2], P, R}, Quad{H[2], H[3], H[4], P}, Quad{P, H[4], H[5], R},
                             Quad{H[0], H[1], R, H[5]}},
                    surface);
  if (added.empty()) {
    mesh_.delete_vertex(P, false);
    mesh_.delete_vertex(R, false);
    return false;
  }
  // On T0 from the start: optimize_vertex only projects the positions it tries.
  if (projector_.has_surface(surface)) {
    quads_.set_point(P, projector_.onto_surface(p_point, surface, hint(P)));
    quads_.set_point(R, projector_.onto_surface(r_point, surface, hint(R)));
    touch(P);
    touch(R);
  }
  constexpr int kRounds = 3;
  for (int round = 0; round < kRounds; ++round) {
    optimize_vertex(P);
    optimize_vertex(R);
  }
  // Kept when sj improves and the new quads stay as close to T0 as the old
  // ones (on a long thin pair, P and R can land far away on the surface), or,
  // in the last pass over quads still below the floor, within the allowance
  // (on a curved pair any split moves centroids a little; a quad that stays
  // flat or thin is worse).
  double new_offset = 0;
  for (FaceHandle f : added) {
    set_reference_normal(f);
    new_offset = std::max(new_offset, offsets_[f.idx()]);
  }
  const double allowed = last ? std::max(old_offset, offset_allowance_) : old_offset;
  // The last pass also wants the new quads valid against their own normals
  // (a quad folded over T0 can be valid in its own plane, and the split not).
  const Tangle after = last ? tangle(added) : Tangle{};
  if (local_min_sj(added) > before && new_offset <= allowed + 1e-12 && after.inverted == 0 && after.folded == 0)
    return true;
  // Not better than the flat quad: put Q and N back.
  const Quad hexagon_q = {ring[0], ring[1], ring[2], ring[3]}, hexagon_n = {ring[3], ring[4], ring[5], ring[0]};
  if (replace_faces(added, {hexagon_q, hexagon_n}, surface).empty()) return false;  // kept, P and R in use
  mesh_.delete_vertex(P, false);
  mesh_.delete_vertex(R, false);
  return false;
}

// A quad Q = (q0, q1, q2, q3) that no vertex move can make valid (flat at a
// curve vertex between two curve edges, its other sides curves too, so that
// no hexagon fix applies) is replaced by five quads: an inner quad
// (P0, P1, P2, P3), Pi joined to qi, and the four quads (qi, qi+1, Pi+1, Pi).
// Q's sides stay as they are (curves and their labels kept), and every qi gets
// one more quad edge, so a straight vertex gets two quads. Pi takes the label
// opposite to qi's. Undone unless the five quads are valid and their minimum
// sj is above Q's.
bool Smoother::try_inner_quad_split(FaceHandle f) {
  const int surface = quads_.surface(f);
  if (!projector_.has_surface(surface)) return false;
  const Quad q = quad(f);
  const double before = face_sj(f);
  const Vec3 centre = centroid(f);
  std::array<VertexHandle, 4> P;
  for (int i = 0; i < 4; ++i) {
    P[i] = quads_.add_vertex(centre);
    if (quads_.label(q[i]) != kNone) quads_.set_label(P[i], 1 - quads_.label(q[i]));
  }
  std::vector<Quad> split = {Quad{P[0], P[1], P[2], P[3]}};
  for (int i = 0; i < 4; ++i) split.push_back(Quad{q[i], q[(i + 1) % 4], P[(i + 1) % 4], P[i]});
  const std::vector<FaceHandle> added = replace_faces({f}, split, surface);
  auto drop_new_vertices = [&] {
    for (VertexHandle v : P) mesh_.delete_vertex(v, false);
  };
  if (added.empty()) {
    drop_new_vertices();
    return false;
  }
  // The inner quad's size: the best of a few shrinks of Q towards its centre.
  auto place = [&](double shrink) {
    for (int i = 0; i < 4; ++i) {
      quads_.set_point(P[i], projector_.onto_surface(centre + shrink * (mesh_.point(q[i]) - centre), surface, hint(P[i])));
      touch(P[i]);
    }
  };
  double best_shrink = 0.5, best_sj = -std::numeric_limits<double>::max();
  for (double shrink : {0.25, 0.4, 0.55, 0.7}) {
    place(shrink);
    if (const double sj = local_min_sj(added); sj > best_sj) best_sj = sj, best_shrink = shrink;
  }
  place(best_shrink);
  constexpr int kRounds = 3;
  for (int round = 0; round < kRounds; ++round)
    for (VertexHandle v : P) optimize_vertex(v);
  for (FaceHandle g : added) set_reference_normal(g);
  // Valid against T0's normals and against their own (a quad can agree with
  // T0 and still be a bow tie in its own plane).
  const Tangle after = tangle(added);
  if (after.inverted == 0 && after.folded == 0 && after.min_sj > before) return true;
  if (replace_faces(added, {q}, surface).empty()) return true;  // kept: Q does not fit back
  drop_new_vertices();
  return false;
}

// The last resort for quads still below the floor (flat ones, whose sj is 0
// up to rounding, included): the inner-quad split.
void Smoother::split_low_quads() {
  update_reference_normals();
  std::vector<FaceHandle> low;
  for (auto f : mesh_.faces())
    if (face_sj(f) < options_.sj_floor) low.push_back(f);
  // Out of work, only flat and inverted quads are still split.
  for (FaceHandle f : low)
    if (!mesh_.status(f).deleted() && face_sj(f) < (out_of_work() ? kFlatSj : options_.sj_floor))
      report_.inner_splits += try_inner_quad_split(f);
}

// Moves `movers` to the centres of their neighbours (in turn), optimises
// them from there, and keeps the result when the quads around them end with
// fewer inverted, then folded, quads and no lower minimum sj; otherwise puts
// them back. Returns whether it kept the move. When those quads are all
// valid (a quad that an earlier jump untangled, or a low one), they must stay
// valid and their minimum sj must rise: it is then the same against T0 and
// against the quads' own normals.
bool Smoother::try_jump(const std::vector<VertexHandle>& movers) {
  std::set<FaceHandle> region;
  for (VertexHandle v : movers)
    for (FaceHandle g : faces_around(v)) region.insert(g);
  const std::vector<FaceHandle> faces(region.begin(), region.end());
  const Tangle before = tangle(faces);
  std::vector<Vec3> old_points;
  std::vector<int> old_hints;
  for (VertexHandle v : movers) {
    old_points.push_back(mesh_.point(v));
    old_hints.push_back(hint(v));
    const Mobility m = mobility(v);
    if (Vec3 centre; laplacian_target(v, m, centre)) quads_.set_point(v, project(v, m, centre));
    touch(v);
  }
  for (VertexHandle v : movers) optimize_vertex(v);
  const Tangle after = tangle(faces);
  const bool untangles = after.inverted < before.inverted ||
                         (after.inverted == before.inverted && after.folded < before.folded);
  const bool valid = before.inverted + before.folded == 0;
  if (valid ? after.better_than(before) : untangles && after.min_sj >= before.min_sj) return true;
  for (std::size_t i = 0; i < movers.size(); ++i) {
    quads_.set_point(movers[i], old_points[i]);
    hint(movers[i]) = old_hints[i];
    touch(movers[i]);
  }
  return false;
}

// Last, each quad still at sj <= 0 has its free vertices jump to the centres
// of their neighbours, all at once and else one by one: a position the
// compass search may not reach, since every small step from a tangle can keep
// a quad inverted, and a quad collapsed onto a line stays flat whichever
// single corner moves (the other three stay collinear). A jump never lowers
// the minimum sj around it, so the global minimum never drops. With `low`,
// the same for the valid quads below the floor, among valid quads: a thin
// quad whose worst angles two corners share (a needle along a curve) stays
// as it is under any single step of one of them.
void Smoother::jump_out_of_tangles(bool low) {
  update_reference_normals();
  auto candidate = [&](FaceHandle f) {
    const double sj = face_sj(f);
    return low ? sj > kFlatSj && sj < options_.sj_floor : sj <= 0;
  };
  // Per face (jumps change no topology): the tick after its low jumps last
  // all failed; they are tried again only when a vertex of the quads around
  // its corners changed since, as they would fail the same way.
  std::vector<long> failed(low ? mesh_.n_faces() : 0, 0);
  for (int round = 0; round < options_.untangle_rounds; ++round) {
    std::vector<FaceHandle> candidates;
    for (auto f : mesh_.faces())
      if (candidate(f)) candidates.push_back(f);
    int jumps = 0;
    for (FaceHandle f : candidates) {
      if (mesh_.status(f).deleted() || !candidate(f)) continue;
      std::vector<VertexHandle> movers;
      for (auto v : mesh_.fv_range(f))
        if (mobility(v).freedom != Freedom::Fixed) movers.push_back(v);
      // Low quads among tangles are left alone: there a jump that raises the
      // minimum around one corner took the place of moves that raised it
      // more (cow: 0.033 -> 0.0038).
      if (low && out_of_work()) {
        report_.vertices_untangled += jumps;
        return;
      }
      if (low) {
        std::set<FaceHandle> region;
        for (VertexHandle v : movers)
          for (FaceHandle g : faces_around(v)) region.insert(g);
        const long since = failed[f.idx()];
        bool changed_since = since == 0;
        for (FaceHandle g : region)
          for (auto w : mesh_.fv_range(g)) changed_since = changed_since || changed(w) > since;
        if (!changed_since) continue;
        const Tangle around = tangle(std::vector<FaceHandle>(region.begin(), region.end()));
        if (around.inverted + around.folded > 0) continue;
      }
      if (movers.size() > 1 && try_jump(movers)) {
        ++jumps;
        continue;
      }
      const int kept = jumps;
      for (VertexHandle v : movers) jumps += try_jump({v});
      if (low && jumps == kept) failed[f.idx()] = tick_;
    }
    report_.vertices_untangled += jumps;
    if (jumps == 0) return;
    update_reference_normals();
  }
}

// A quad that no move untangles (a bow tie among tiny features of T0, a flat
// quad between curves whose labels are all forced) goes by the collapse of a
// diagonal: its corner `gone` (a free surface vertex) merges into the opposite
// corner `kept`, which has its label, so the mesh stays all-quad and
// bipartite. The faces around `gone` take `kept` in its place; `kept` stays
// where it is when it cannot move, else takes the best of its place, gone's
// and their midpoint, and is optimised from there. Kept when the faces around
// the merged vertex are less tangled than those of the two corners were; for
// a tangled quad `with_ring`, else when optimising the ring (the other corners
// of those faces) and kept again leaves the faces around them all less
// tangled (on a strip of slivers kept alone cannot open the quads beside it).
// Else undone.
bool Smoother::try_diagonal_collapse(FaceHandle f, VertexHandle gone, bool with_ring) {
  const Quad q = quad(f);
  const int gone_corner = static_cast<int>(std::find(q.begin(), q.end(), gone) - q.begin());
  const VertexHandle kept = q[(gone_corner + 2) % 4];
  const VertexHandle side_a = q[(gone_corner + 1) % 4], side_b = q[(gone_corner + 3) % 4];
  if (mobility(gone).freedom != Freedom::Surface || quads_.has_copies(kept)) return false;
  const Tangle own = tangle({f});
  const bool tangled = own.inverted + own.folded > 0;
  // The side corners keep one edge of the two they had to the diagonal; for a
  // tangled quad, a free interior one with three becomes a doublet and is
  // merged away, its third neighbour losing an edge too.
  std::vector<VertexHandle> doublets;
  for (VertexHandle side : {side_a, side_b}) {
    if (keeps_enough_edges(side)) continue;
    if (!tangled || mesh_.valence(side) != 3 || mesh_.is_boundary(side) ||
        mobility(side).freedom != Freedom::Surface)
      return false;
    for (auto w : mesh_.vv_range(side))
      if (w != gone && w != kept && !keeps_enough_edges(w)) return false;
    doublets.push_back(side);
  }
  // kept takes gone's edges but the two to the sides, and loses one per doublet.
  if (!doublets.empty()) {
    bool on_curve = false;
    for (auto h : mesh_.voh_range(kept)) on_curve = on_curve || splits_fan(h);
    if (mesh_.valence(kept) + mesh_.valence(gone) - 2 - doublets.size() < (on_curve ? 2u : 3u)) return false;
  }
  // A neighbour of both corners (besides the side ones) would get two edges to kept.
  for (auto w : mesh_.vv_range(gone))
    if (w != side_a && w != side_b && mesh_.find_halfedge(kept, w).is_valid()) return false;
  std::vector<FaceHandle> old_faces = {f};
  std::vector<Quad> old_quads = {q}, new_quads;
  for (FaceHandle g : mesh_.vf_range(gone)) {
    if (g == f) continue;
    Quad merged = quad(g);
    old_faces.push_back(g);
    old_quads.push_back(merged);
    std::replace(merged.begin(), merged.end(), gone, kept);
    if (std::set<VertexHandle>(merged.begin(), merged.end()).size() != 4) return false;
    new_quads.push_back(merged);
  }
  std::set<FaceHandle> region(old_faces.begin(), old_faces.end());
  for (FaceHandle g : faces_around(kept)) region.insert(g);
  std::set<VertexHandle> ring;
  for (FaceHandle g : region)
    for (auto v : mesh_.fv_range(g))
      if (v != gone && v != kept) ring.insert(v);
  const Tangle before = tangle(std::vector<FaceHandle>(region.begin(), region.end()));
  std::set<FaceHandle> wide_region = region;
  for (VertexHandle v : ring)
    for (FaceHandle g : faces_around(v)) wide_region.insert(g);
  const Tangle wide_before = tangle(std::vector<FaceHandle>(wide_region.begin(), wide_region.end()));
  std::vector<std::pair<Vec3, int>> ring_places;
  for (VertexHandle v : ring) ring_places.emplace_back(mesh_.point(v), hint(v));
  const Vec3 gone_point = mesh_.point(gone), kept_point = mesh_.point(kept);
  const int kept_hint = hint(kept);
  const int surface = quads_.surface(f);
  if (replace_faces(old_faces, new_quads, surface).empty()) return false;
  // Each doublet merge, to undo in reverse: its two quads and the merged one.
  std::vector<std::pair<std::vector<Quad>, Quad>> merges;
  // Puts the old faces back (found by their corners: undoing a merge renews
  // handles); false when they do not fit, which keeps the new ones.
  auto undo = [&] {
    for (auto it = merges.rbegin(); it != merges.rend(); ++it)
      if (replace_faces({face_from(it->second[0], it->second[1])}, it->first, surface).empty()) return false;
    std::vector<FaceHandle> added;
    for (const Quad& n : new_quads) added.push_back(face_from(n[0], n[1]));
    return !replace_faces(added, old_quads, surface).empty();
  };
  // The corners that the kept collapse leaves without a face.
  auto drop_isolated = [&] {
    for (VertexHandle v : doublets)
      if (!mesh_.halfedge_handle(v).is_valid()) mesh_.delete_vertex(v, false);
    mesh_.delete_vertex(gone, false);
  };
  // Gives the collapse up: the old faces back, or, when they do not fit, the
  // collapse kept. Returns whether it is kept.
  auto give_up = [&] {
    if (!undo()) {
      drop_isolated();
      return true;
    }
    for (FaceHandle g : faces_around(kept)) set_reference_normal(g);
    return false;
  };
  for (VertexHandle side : doublets) {
    std::array<FaceHandle, 2> pair;
    Quad merged_quad;
    const std::vector<Quad> pair_quads = doublet(side, pair, merged_quad) ? std::vector<Quad>{quad(pair[0]), quad(pair[1])}
                                                                         : std::vector<Quad>{};
    if (pair_quads.empty() || replace_faces({pair[0], pair[1]}, {merged_quad}, surface).empty()) return give_up();
    merges.emplace_back(pair_quads, merged_quad);
  }
  // No quad may end with all its corners on one curve: on a straight curve it
  // is flat whichever way they slide (part.msh at 1e6 scale).
  const std::vector<FaceHandle> merged = faces_around(kept);
  const auto caps = [&](FaceHandle g) { return caps_curve(g); };
  if (std::any_of(merged.begin(), merged.end(), caps) ||
      std::any_of(merges.begin(), merges.end(),
                  [&](const auto& merge) { return caps(face_from(merge.second[0], merge.second[1])); }))
    return give_up();

  const Mobility m = mobility(kept);
  constexpr int kRounds = 3;
  if (m.freedom != Freedom::Fixed) {
    Neighbourhood around = neighbourhood(kept, merged);
    Vec3 best_point = kept_point;
    Tangle best = tangle_at(around, kept_point);
    for (const Vec3& p : {gone_point, 0.5 * (gone_point + kept_point)}) {
      const Vec3 trial = project(kept, m, p);
      if (const Tangle t = tangle_at(around, trial); t.better_than(best)) best = t, best_point = trial;
    }
    quads_.set_point(kept, best_point);
    touch(kept);
    for (FaceHandle g : merged) set_reference_normal(g);
    for (int round = 0; round < kRounds; ++round) optimize_vertex(kept);
  }
  for (FaceHandle g : merged) set_reference_normal(g);
  bool accept = tangle(merged).better_than(before);
  // The faces around the ring, after the merge.
  std::vector<FaceHandle> wide_merged;
  if (!accept && tangled && with_ring) {
    std::set<FaceHandle> faces(merged.begin(), merged.end());
    for (VertexHandle v : ring)
      for (FaceHandle g : faces_around(v)) faces.insert(g);
    wide_merged.assign(faces.begin(), faces.end());
    for (int round = 0; round < kRounds; ++round) {
      for (VertexHandle v : ring) optimize_vertex(v);
      optimize_vertex(kept);
    }
    for (FaceHandle g : wide_merged) set_reference_normal(g);
    accept = tangle(wide_merged).better_than(wide_before);
  }
  if (accept) {
    drop_isolated();
    return true;
  }
  quads_.set_point(kept, kept_point);
  hint(kept) = kept_hint;
  touch(kept);
  auto place = ring_places.begin();
  for (VertexHandle v : ring) {
    quads_.set_point(v, place->first);
    hint(v) = place->second;
    touch(v);
    ++place;
  }
  if (give_up()) return true;
  for (FaceHandle g : wide_merged)
    if (!mesh_.status(g).deleted()) set_reference_normal(g);
  return false;
}

// Diagonal collapses at every quad still tangled (inverted, or folded over
// T0) or below collapse_below (a needle: two opposite corners nearly on each
// other), its shorter diagonal first, a bounded number of sweeps. The `last`
// pass, after the inner-quad split and the jumps, takes only the quads still
// tangled, and optimises their rings too: earlier, the ring would trade
// tangles that the split and the jumps fix better for thin valid quads.
void Smoother::collapse_low_quads(bool last) {
  update_reference_normals();
  auto tangled = [&](FaceHandle f) {
    const Tangle t = tangle({f});
    return t.inverted + t.folded > 0 || (!last && t.min_sj < options_.collapse_below);
  };
  for (int round = 0; round < options_.untangle_rounds; ++round) {
    std::vector<FaceHandle> candidates;
    for (auto f : mesh_.faces())
      if (tangled(f)) candidates.push_back(f);
    int collapsed = 0;
    for (FaceHandle f : candidates) {
      if (mesh_.status(f).deleted() || !tangled(f)) continue;
      const Quad q = quad(f);
      const int shorter = (mesh_.point(q[0]) - mesh_.point(q[2])).sqrnorm() <=
                                  (mesh_.point(q[1]) - mesh_.point(q[3])).sqrnorm()
                              ? 0
                              : 1;
      for (int gone : {shorter, shorter + 2, 1 - shorter, 3 - shorter}) {
        const FaceHandle current = face_from(q[0], q[1]);
        if (!current.is_valid()) break;
        if (try_diagonal_collapse(current, q[gone], last)) {
          ++collapsed;
          break;
        }
      }
    }
    report_.diagonals_collapsed += collapsed;
    if (collapsed == 0) return;
  }
}

// The quads Q and N on either side of `shared` form a hexagon H0..H5 (H0 the
// end of shared, Q = H0..H3, N = H3, H4, H5, H0). Its other two splits into
// two quads, along H1-H4 or H2-H5, keep every edge joining opposite labels
// (the diagonal joins hexagon vertices three apart) and the curves (the
// diagonal is never one). The least tangled split replaces the pair when it is
// less tangled than the pair; its vertices are then optimised again.
bool Smoother::try_rotate_edge(HalfedgeHandle shared) {
  std::array<VertexHandle, 6> H;
  if (!hexagon_of(shared, H)) return false;
  const FaceHandle q = mesh_.face_handle(shared), n = mesh_.opposite_face_handle(shared);
  // The old diagonal's ends lose an edge each.
  if (!keeps_enough_edges(H[0]) || !keeps_enough_edges(H[3])) return false;

  Vec3 normal = reference_[q.idx()] + reference_[n.idx()];
  if (!(normal.norm() > 0)) normal = principal_normal(q) + principal_normal(n);
  auto split_tangle = [&](int k) {
    Tangle t;
    for (int start : {k, k + 3}) {
      std::array<Vec3, 4> p;
      for (int i = 0; i < 4; ++i) p[i] = mesh_.point(H[(start + i) % 6]);
      t.add(p, normal);
    }
    return t;
  };
  int best = 0;
  Tangle best_tangle = split_tangle(0);
  for (int k : {1, 2}) {
    // The diagonal must be a new edge, or the two quads would share two edges.
    if (mesh_.find_halfedge(H[k], H[k + 3]).is_valid()) continue;
    if (const Tangle t = split_tangle(k); t.better_than(best_tangle)) best = k, best_tangle = t;
  }
  if (best == 0) return false;
  auto quad_from = [&](int start) { return Quad{H[start % 6], H[(start + 1) % 6], H[(start + 2) % 6], H[(start + 3) % 6]}; };
  const std::vector<FaceHandle> added = replace_faces({q, n}, {quad_from(best), quad_from(best + 3)}, quads_.surface(q));
  if (added.empty()) return false;
  for (VertexHandle v : H) optimize_vertex(v);
  return true;
}

// Edge rotations at every quad still inverted (sj <= 0), a bounded number of sweeps.
void Smoother::rotate_edges() {
  update_reference_normals();
  for (int round = 0; round < options_.untangle_rounds; ++round) {
    std::vector<FaceHandle> low;
    for (auto f : mesh_.faces())
      if (!mesh_.status(f).deleted() && face_sj(f) <= 0) low.push_back(f);
    int rotated = 0;
    for (FaceHandle f : low) {
      if (mesh_.status(f).deleted() || face_sj(f) > 0) continue;
      // Sides by their corners: a rotation that does not fit rebuilds the pair.
      const Quad q = quad(f);
      for (int k = 0; k < 4; ++k) {
        const HalfedgeHandle h = mesh_.find_halfedge(q[k], q[(k + 1) % 4]);
        if (h.is_valid() && try_rotate_edge(h)) {
          ++rotated;
          break;
        }
      }
    }
    report_.edges_rotated += rotated;
    if (rotated == 0) return;
  }
}

// With last, only lone quads still below the floor, with the offset allowance.
void Smoother::fix_flat_quads(bool last) {
  update_reference_normals();
  const double cos_flat = std::cos(options_.flat_angle * M_PI / 180);
  // out = v->b in Q and in = a->v must both bound v's fan for Q to be alone in it.
  // The split does not move v, so corners take it too; but the first pass
  // leaves a quad reflex at a corner (inverted) to the edge rotations, which
  // fix it without new vertices.
  auto is_flat = [&](HalfedgeHandle out) {
    if (!out.is_valid() || mesh_.is_boundary(out) || !splits_fan(out)) return false;
    const HalfedgeHandle in = mesh_.prev_halfedge_handle(out);
    if (!splits_fan(in)) return false;
    const Vec3 p = mesh_.point(mesh_.from_vertex_handle(out));
    const Vec3 to_b = mesh_.point(mesh_.to_vertex_handle(out)) - p;
    const Vec3 to_a = mesh_.point(mesh_.from_vertex_handle(in)) - p;
    const double lengths = to_a.norm() * to_b.norm();
    const bool reflex = OpenMesh::dot(OpenMesh::cross(to_b, to_a), reference_[mesh_.face_handle(out).idx()]) < 0;
    const bool corner = quads_.is_corner(mesh_.from_vertex_handle(out));
    return lengths > 0 && ((reflex && (last || !corner)) || OpenMesh::dot(to_a, to_b) / lengths <= cos_flat);
  };
  const std::size_t n = mesh_.n_vertices();
  for (std::size_t i = 0; i < n; ++i) {
    const VertexHandle v(static_cast<int>(i));
    if (mesh_.status(v).deleted()) continue;
    // Candidates by their far vertex b: a failed attempt rebuilds Q, which
    // renews v's halfedges.
    std::vector<VertexHandle> candidates;
    for (auto out : mesh_.voh_range(v))
      if (is_flat(out)) candidates.push_back(mesh_.to_vertex_handle(out));
    for (VertexHandle b : candidates) {
      const HalfedgeHandle out = mesh_.find_halfedge(v, b);
      if (!is_flat(out)) continue;
      // The neighbour across c->a (before a->v) or across b->c (after v->b).
      const HalfedgeHandle c_to_a = mesh_.prev_halfedge_handle(mesh_.prev_halfedge_handle(out));
      if (try_hexagon_fix(v, c_to_a, last)) {
        ++report_.flat_boundary_fixed;
        continue;
      }
      const HalfedgeHandle b_to_c = mesh_.next_halfedge_handle(mesh_.find_halfedge(v, b));
      if (try_hexagon_fix(v, b_to_c, last)) ++report_.flat_boundary_fixed;
    }
  }
}

}  // namespace

void smooth_quads(QuadModel& quads, const Model& t0, const SmoothOptions& options, SmoothReport* report,
                  const T0Projector* projector) {
  if (options.iterations < 0) throw InputError("smooth: iterations must be >= 0");
  if (options.work_per_quad < 0) throw InputError("smooth: work_per_quad must be >= 0");
  SmoothReport local;
  SmoothReport& r = report ? *report : local;
  r = SmoothReport{};
  std::optional<T0Projector> own;
  Smoother smoother(quads, t0, projector ? *projector : own.emplace(t0), options, r);
  r.sj_min_before = smoother.global_min_sj();
  if (options.cleanup) {
    smoother.merge_doublets();
    smoother.fix_flat_quads(false);
  }
  if (options.iterations > 0) smoother.laplacian_pass();
  for (int pass = 1; pass < options.iterations; ++pass) {
    const double before = smoother.global_min_sj();
    const Smoother::Snapshot saved = smoother.snapshot();
    smoother.laplacian_pass();
    if (smoother.global_min_sj() < before) {
      smoother.restore(saved);
      ++r.passes_reverted;
      break;  // passes are deterministic: the next one would do the same
    }
  }
  if (options.cleanup) {
    smoother.untangle();
    smoother.rotate_edges();
    smoother.untangle();
    smoother.jump_out_of_tangles();
    smoother.collapse_low_quads(false);
    smoother.split_low_quads();
    smoother.jump_out_of_tangles();
    smoother.collapse_low_quads(true);
    smoother.fix_flat_quads(true);
    smoother.untangle(true);
    smoother.jump_out_of_tangles(true);
    smoother.fit_far_quads(t0);
  }
  smoother.update_reference_normals();
  r.sj_min_after = smoother.global_min_sj();
  r.inverted_after = smoother.count_inverted();
  r.evaluations = smoother.evaluations();
  compact(quads);  // always: callers then regularize, which wants a compact model
}

}  // namespace lq

#include "optimize/regularize.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <optional>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "optimize/projection.hpp"
#include "quality/quality.hpp"

namespace lq {
namespace {

constexpr int kNone = QuadModel::kNone;
constexpr double kFlat = 1e-9;  // |sj| below this is a flat quad, not an inverted one
constexpr double kPrecheckMargin = 0.1;  // sj a try may miss by before its last relaxation is projected
using Quad = std::array<VertexHandle, 4>;

// Whether the few handles of an operation are all different (no allocation:
// this runs for every candidate).
template <std::size_t N>
bool distinct(const std::array<VertexHandle, N>& handles) {
  for (std::size_t i = 0; i < N; ++i)
    for (std::size_t j = i + 1; j < N; ++j)
      if (handles[i] == handles[j]) return false;
  return true;
}

// The faces of a vertex between two cuts (curve, boundary or surface change
// edges), or all of them for an interior vertex, and the count that is regular
// there: 4 inside, the fan angle over 90 degrees (at least 1) on a cut.
struct Fan {
  int faces = 0;
  int ideal = 4;
  int weight = 1;  // of its deviation in the ranking of operations
  // The weighted deviation change when the fan gains `change` faces.
  int delta(int change) const { return weight * (std::abs(faces + change - ideal) - std::abs(faces - ideal)); }
};

// A candidate operation: its deviation change and how to apply it.
struct Candidate {
  enum Kind { Rotate, Collapse, Split } kind;
  explicit Candidate(Kind k) : kind(k) {}
  int delta = 0;
  HalfedgeHandle h;  // Rotate: the shared halfedge; Split: first fan edge
  int k = 0;         // Rotate: new diagonal H[k]-H[k+3]; Split: fan size m; Collapse: gone's valence
  FaceHandle f;      // Collapse: the quad
  int gone = 0;      // Collapse: corner index merged into the opposite one
  // The operation by vertex indices, which an undo keeps (it renews faces and halfedges).
  std::array<int, 4> key{};
};

class Regularizer {
 public:
  Regularizer(QuadModel& quads, const Model& t0, const T0Projector& projector, const RegularizeOptions& options,
              RegularizeReport& report)
      : quads_(quads), mesh_(quads.mesh), projector_(projector), options_(options), report_(report) {
    for (auto f : mesh_.faces())
      if (mesh_.valence(f) != 4)
        throw InputError("regularize: face " + std::to_string(f.idx()) + " has " +
                         std::to_string(mesh_.valence(f)) + " sides; the input must be all-quad");
    mark_creases();
    mark_interior();
    orient_surfaces();
    // A vertex's first T0 search starts at the triangle of its first face by
    // handle (not by the halfedge order, which differs between a mesh read
    // back from a file and the one the pipeline holds).
    hints_.assign(mesh_.n_vertices(), -1);
    for (auto v : mesh_.vertices()) {
      FaceHandle first;
      for (auto f : mesh_.vf_range(v))
        if (!first.is_valid() || f < first) first = f;
      if (first.is_valid()) hints_[v.idx()] = face_t0(first).triangle;
    }
    offset_allowance_ = options.offset_rel * bbox_diagonal(t0.mesh);
    floor_ = options.sj_floor;
    if (options.keep_min) {
      double global = std::numeric_limits<double>::max();
      for (auto f : mesh_.faces()) global = std::min(global, face_sj(f));
      floor_ = std::max(floor_, global);
    }
  }
  ~Regularizer() { mesh_.remove_property(crease_); }

  // One pass over the irregular vertices; returns the operations accepted.
  int sweep();
  int irregular_interior() const {
    int n = 0;
    for (auto v : mesh_.vertices())
      if (!mesh_.is_isolated(v) && interior(v)) n += mesh_.valence(v) != 4;
    return n;
  }
  int deviation() const {
    int sum = 0;
    for (auto v : mesh_.vertices()) {
      if (mesh_.is_isolated(v)) continue;
      if (interior(v)) {
        sum += std::abs(static_cast<int>(mesh_.valence(v)) - 4);
        continue;
      }
      // One fan per cut outgoing halfedge that starts it (the face on its left).
      for (auto h : mesh_.voh_range(v))
        if (!mesh_.is_boundary(h) && cuts(h)) {
          const Fan f = fan(v, mesh_.face_handle(h));
          sum += std::abs(f.faces - f.ideal);
        }
    }
    return sum;
  }
  bool topology_changed() const { return topology_changed_; }

 private:
  Quad quad(FaceHandle f) const {
    Quad q;
    int i = 0;
    for (auto v : mesh_.fv_range(f)) {
      if (i == 4) throw MeshingError("regularize: a face has more than four sides");
      q[i++] = v;
    }
    if (i != 4) throw MeshingError("regularize: a face has fewer than four sides");
    return q;
  }
  bool cuts(HalfedgeHandle h) const {
    const EdgeHandle e = mesh_.edge_handle(h);
    if (mesh_.is_boundary(e) || quads_.is_curve(e)) return true;
    if (mesh_.property(crease_, e)) return true;
    return quads_.surface(mesh_.face_handle(h)) != quads_.surface(mesh_.opposite_face_handle(h));
  }
  // No operation adds or removes a cut at a vertex (their edges join vertices
  // without cuts), so whether a vertex is interior is decided once; a split's
  // new vertex is interior like the vertex it comes from.
  // Likewise whether it is free: interior, no corner and on a surface T0 has
  // (the vertices that relax and may go).
  bool interior(VertexHandle v) const { return interior_[v.idx()]; }
  bool free(VertexHandle v) const { return free_[v.idx()] && !mesh_.is_isolated(v); }
  void mark_interior() {
    interior_.assign(mesh_.n_vertices(), 0);
    free_.assign(mesh_.n_vertices(), 0);
    face_count_.assign(mesh_.n_vertices(), 0);
    for (auto v : mesh_.vertices()) {
      bool inside = !quads_.has_copies(v) && !mesh_.is_boundary(v);
      for (auto h : mesh_.voh_range(v)) inside = inside && !cuts(h);
      interior_[v.idx()] = inside;
      free_[v.idx()] = inside && !quads_.is_corner(v) && !mesh_.is_isolated(v) &&
                       projector_.has_surface(quads_.surface(*mesh_.vf_range(v).begin()));
    }
    for (auto f : mesh_.faces())
      for (auto v : mesh_.fv_range(f)) ++face_count_[v.idx()];
  }
  // The valence of an interior vertex (its faces make one closed fan), kept
  // up to date by the edits: OpenMesh's walks the edges at every call.
  int valence(VertexHandle v) const { return face_count_[v.idx()]; }
  void remove_face(FaceHandle f) {
    for (auto v : mesh_.fv_range(f)) --face_count_[v.idx()];
    mesh_.delete_face(f, false);
  }
  // The halfedge a -> b, invalid when there is none: OpenMesh's
  // find_halfedge, walked with the kernel's inline calls (the candidates ask
  // it for every diagonal).
  HalfedgeHandle halfedge(VertexHandle a, VertexHandle b) const {
    const HalfedgeHandle first = mesh_.halfedge_handle(a);
    if (!first.is_valid()) return first;
    HalfedgeHandle h = first;
    do {
      if (mesh_.to_vertex_handle(h) == b) return h;
      h = mesh_.next_halfedge_handle(mesh_.opposite_halfedge_handle(h));
    } while (h != first);
    return HalfedgeHandle();
  }
  HalfedgeHandle outgoing(VertexHandle v, FaceHandle f) const {
    for (auto h : mesh_.fh_range(f))
      if (mesh_.from_vertex_handle(h) == v) return h;
    return HalfedgeHandle();
  }
  // The angle at v of the face of outgoing halfedge h.
  double corner_angle(HalfedgeHandle h) const {
    const Vec3 p = mesh_.point(mesh_.from_vertex_handle(h));
    const Vec3 u = mesh_.point(mesh_.to_vertex_handle(h)) - p;
    const Vec3 w = mesh_.point(mesh_.from_vertex_handle(mesh_.prev_halfedge_handle(h))) - p;
    return std::atan2(OpenMesh::cross(u, w).norm(), OpenMesh::dot(u, w));
  }
  // The fan of v that holds its face f: walked both ways from f up to a cut.
  Fan fan(VertexHandle v, FaceHandle f) const {
    if (interior(v)) return {valence(v), 4, options_.interior_weight};
    const HalfedgeHandle start = outgoing(v, f);
    Fan result;
    double angle = 0;
    // Forwards: across the edge of the incoming halfedge, up to a cut.
    HalfedgeHandle h = start;
    bool closed = false;
    while (true) {
      ++result.faces;
      angle += corner_angle(h);
      const HalfedgeHandle in = mesh_.prev_halfedge_handle(h);
      if (cuts(in)) break;
      h = mesh_.opposite_halfedge_handle(in);
      if ((closed = h == start)) break;  // copies of a non-manifold point, no cut on this sheet
    }
    // Backwards: across the edge of the outgoing halfedge, up to a cut.
    for (h = start; !closed && !cuts(h);) {
      h = mesh_.next_halfedge_handle(mesh_.opposite_halfedge_handle(h));
      ++result.faces;
      angle += corner_angle(h);
    }
    result.ideal = std::max(1, static_cast<int>(std::lround(angle / (M_PI / 2))));
    return result;
  }
  bool irregular(VertexHandle v) const {
    if (mesh_.is_isolated(v)) return false;
    if (interior(v)) return valence(v) != 4;
    // Each fan once: from the cut outgoing halfedge that starts it (the face
    // on its left), or the one closed fan of a sheet without a cut.
    bool cut = false;
    for (auto h : mesh_.voh_range(v)) {
      if (mesh_.is_boundary(h) || !cuts(h)) continue;
      cut = true;
      const Fan fn = fan(v, mesh_.face_handle(h));
      if (fn.faces != fn.ideal) return true;
    }
    if (cut) return false;
    const Fan fn = fan(v, *mesh_.vf_range(v).begin());
    return fn.faces != fn.ideal;
  }

  // Orientation: the T0 normal at the face centroid, turned by its surface's
  // sign. The T0 normal and distance are kept per face for its last two
  // centroids: an undone try restores the positions, and with them the older one.
  Vec3 reference_normal(FaceHandle f) {
    const int surface = quads_.surface(f);
    const double sign = surface >= 0 && surface < static_cast<int>(sign_.size()) ? sign_[surface] : 0;
    if (sign == 0) return Vec3(0, 0, 0);
    Vec3 c(0, 0, 0);
    for (auto v : mesh_.fv_range(f)) c += mesh_.point(v);
    c /= 4;
    FaceT0& t = face_t0(f);
    if (!t.now.at(c)) {
      if (t.before.at(c)) {
        std::swap(t.now, t.before);
      } else {
        t.before = t.now;
        projector_.onto_surface(c, surface, t.triangle);  // the centroid's T0 triangle, for its normal
        t.now = FaceT0::Entry();
        t.now.known = true;
        t.now.centroid = c;
        t.now.triangle = t.triangle;
        t.now.normal = projector_.triangle_normal(t.triangle);
      }
    }
    return t.now.normal * sign;
  }
  // The distance of f to T0 (T0Projector::quad_offset) at its current
  // centroid, or the allowance when larger (the check tells apart only
  // distances beyond it), measured once per centroid and only when asked:
  // the regions of the tries hold a few of the faces.
  double offset(FaceHandle f) {
    reference_normal(f);
    FaceT0& t = face_t0(f);
    FaceT0::Entry& now = t.now;
    if (!now.known) return 0;  // a surface T0 lacks
    if (now.offset < 0) {
      const Quad q = quad(f);
      int hint = now.triangle;
      now.offset = projector_.quad_offset({mesh_.point(q[0]), mesh_.point(q[1]), mesh_.point(q[2]), mesh_.point(q[3])},
                                          quads_.surface(f), hint, offset_allowance_, t.samples);
    }
    return now.offset;
  }
  Vec3 principal_normal(const Quad& q) const {
    const Vec3 p[4] = {mesh_.point(q[0]), mesh_.point(q[1]), mesh_.point(q[2]), mesh_.point(q[3])};
    return OpenMesh::cross((p[1] - p[0]) + (p[2] - p[3]), (p[2] - p[1]) + (p[3] - p[0]));
  }
  // Creases are judged once, on the input: the operations never create one
  // (their new edges join vertices without a cut), and moves must not make one.
  void mark_creases() {
    mesh_.add_property(crease_);
    const double cos_feature = std::cos(options_.feature_angle * M_PI / 180);
    for (auto e : mesh_.edges()) {
      bool crease = false;
      if (options_.feature_angle < 180 && !mesh_.is_boundary(e)) {
        const HalfedgeHandle h = mesh_.halfedge_handle(e, 0);
        const Vec3 nf = principal_normal(quad(mesh_.face_handle(h))),
                   ng = principal_normal(quad(mesh_.opposite_face_handle(h)));
        crease = OpenMesh::dot(nf, ng) < cos_feature * nf.norm() * ng.norm();
      }
      mesh_.property(crease_, e) = crease;
    }
  }
  // T0 and the quads may be wound oppositely: each surface takes the majority
  // orientation of its quads against T0. Each face's first T0 search starts
  // at the triangle of a neighbour found before: a box search around it
  // instead of a nearest-boxes one.
  void orient_surfaces() {
    for (auto f : mesh_.faces()) sign_.resize(std::max<int>(sign_.size(), quads_.surface(f) + 1), 0);
    for (int surface = 0; surface < static_cast<int>(sign_.size()); ++surface)
      sign_[surface] = projector_.has_surface(surface) ? 1 : 0;
    std::map<int, int> votes;
    for (auto f : mesh_.faces()) {
      for (auto g : mesh_.ff_range(f))
        if (face_t0(g).triangle >= 0 && quads_.surface(g) == quads_.surface(f)) {
          face_t0(f).triangle = face_t0(g).triangle;
          break;
        }
      votes[quads_.surface(f)] += OpenMesh::dot(principal_normal(quad(f)), reference_normal(f)) >= 0 ? 1 : -1;
    }
    for (const auto& [surface, vote] : votes)
      if (surface >= 0 && sign_[surface] != 0) sign_[surface] = vote >= 0 ? 1 : -1;
  }
  // Whether a quad's principal normal is against T0's at its centroid.
  bool folded(FaceHandle f) { return OpenMesh::dot(principal_normal(quad(f)), reference_normal(f)) < 0; }
  // Verdict's sj, or -1 for a quad folded over T0.
  double face_sj(FaceHandle f) {
    if (folded(f)) return -1;
    const Quad q = quad(f);
    return scaled_jacobian(mesh_.point(q[0]), mesh_.point(q[1]), mesh_.point(q[2]), mesh_.point(q[3]));
  }
  // The minimum sj of some faces and their largest distance to T0 (quad_offset).
  struct RegionQuality {
    double min_sj = std::numeric_limits<double>::max();
    double offset = 0;
  };
  RegionQuality quality(const std::vector<FaceHandle>& faces) {
    RegionQuality q;
    for (FaceHandle f : faces) {
      q.min_sj = std::min(q.min_sj, face_sj(f));
      q.offset = std::max(q.offset, offset(f));
    }
    return q;
  }
  std::vector<FaceHandle> faces_around(const std::vector<VertexHandle>& vertices) const {
    std::vector<FaceHandle> faces;
    for (VertexHandle v : vertices)
      if (!mesh_.status(v).deleted())
        for (auto f : mesh_.vf_range(v)) faces.push_back(f);
    return sorted_unique(std::move(faces));
  }
  // The T0 triangle nearest a face's centroid (a search hint) and, for its
  // last two centroids, the T0 normal (in T0's orientation) and distance there.
  struct FaceT0 {
    struct Entry {
      bool known = false;
      Vec3 centroid, normal;
      int triangle = -1;  // the T0 triangle nearest the centroid
      double offset = -1;  // offset(): distance of the quad to T0 (its corners moved
                           // when its centroid did, up to exact coincidence); -1 until asked
      bool at(const Vec3& c) const { return known && centroid == c; }
    };
    int triangle = -1;
    Entry now, before;
    T0Projector::SampleTriangles samples{-1, -1, -1, -1, -1, -1};  // see quad_offset
  };
  FaceT0& face_t0(FaceHandle f) {
    if (f.idx() >= static_cast<int>(face_t0_.size())) face_t0_.resize(mesh_.n_faces());
    return face_t0_[f.idx()];
  }
  int& hint(VertexHandle v) {
    if (v.idx() >= static_cast<int>(hints_.size())) hints_.resize(mesh_.n_vertices(), -1);
    return hints_[v.idx()];
  }

  void candidates_at(VertexHandle v, std::vector<Candidate>& out) const;
  bool rotation(HalfedgeHandle shared, std::array<VertexHandle, 6>& H) const;
  // The edit machinery: replace faces, move vertices, check, keep or undo.
  struct EdgeMarks {
    int curve = kNone;
    bool crease = false;
  };
  // The new faces are known by their corners: undoing a later edit renews
  // the handles of the faces it restores.
  struct Edit {
    std::vector<Quad> old_quads, new_quads;
    std::vector<int> old_surfaces;
    std::vector<FaceT0> old_t0;  // the old faces' T0 normals, valid again once they are back
    std::vector<std::pair<std::pair<int, int>, EdgeMarks>> marks;  // per edge of the old faces, once
    std::vector<std::pair<VertexHandle, Vec3>> old_points;
    std::vector<std::pair<VertexHandle, int>> old_hints;
    std::vector<VertexHandle> new_vertices;
    VertexHandle gone;  // isolated by the edit, deleted when it is kept
    int seed = -1;      // T0 triangle hint of the first replaced face
    RegionQuality before;  // minimum sj and offset around the touched vertices and their neighbours, before
  };
  std::pair<int, int> edge_key(HalfedgeHandle h) const {
    const int a = mesh_.from_vertex_handle(h).idx(), b = mesh_.to_vertex_handle(h).idx();
    return {std::min(a, b), std::max(a, b)};
  }
  std::vector<FaceHandle> add_quads(const std::vector<Quad>& quads, const std::vector<int>& surfaces, int seed,
                                    const std::vector<std::pair<std::pair<int, int>, EdgeMarks>>& marks);
  bool replace(Edit& edit, const std::vector<FaceHandle>& old_faces, const std::vector<Quad>& new_quads);
  // Moves v to p, onto its T0 surface when `project`.
  void move(Edit& edit, VertexHandle v, const Vec3& p, bool project = true);
  void restore_moves(Edit& edit, std::size_t from);
  void undo(Edit& edit);
  void undo(std::vector<Edit>& edits) {
    for (auto it = edits.rbegin(); it != edits.rend(); ++it) undo(*it);
  }
  bool finish(std::vector<Edit>& edits, const std::vector<VertexHandle>& touched, const RegionQuality& before);
  bool perform(const Candidate& c, Edit& edit, std::vector<VertexHandle>& touched, bool measure_before);
  bool apply(const Candidate& c);
  bool apply_pair(const Candidate& first);
  static bool is_doublet(const Candidate& c) { return c.kind == Candidate::Collapse && c.k == 2; }
  void count(const Candidate& c);
  void resolve(Candidate& c) const;
  // The vertices and their neighbours. Regions are sorted vectors: they are
  // made for every try, and sets cost more in allocations than the checks.
  template <class Vertices>
  std::vector<VertexHandle> region_of(const Vertices& vertices) const {
    std::vector<VertexHandle> region(vertices.begin(), vertices.end());
    for (VertexHandle v : vertices)
      for (auto w : mesh_.vv_range(v)) region.push_back(w);
    return sorted_unique(std::move(region));
  }
  template <class Handle>
  static std::vector<Handle> sorted_unique(std::vector<Handle> handles) {
    std::sort(handles.begin(), handles.end());
    handles.erase(std::unique(handles.begin(), handles.end()), handles.end());
    return handles;
  }

  QuadModel& quads_;
  PolyMesh& mesh_;
  const T0Projector& projector_;
  const RegularizeOptions& options_;
  RegularizeReport& report_;
  std::vector<int> hints_;       // per vertex: t0 triangle of its last projection
  std::vector<FaceT0> face_t0_;  // per face
  std::vector<double> sign_;  // per surface id: its orientation against T0, +1 or -1; 0 where T0 has no such surface
  double offset_allowance_ = 0;          // options_.offset_rel times T0's bounding-box diagonal
  double floor_ = 0;                     // sj_floor, or the starting minimum sj when higher (keep_min)
  std::vector<char> dirty_;              // per vertex: worth trying (again) in the next sweep
  std::vector<char> interior_, free_;    // per vertex, see interior() and free()
  std::vector<int> face_count_;          // per vertex, see valence()
  OpenMesh::EPropHandleT<bool> crease_;  // edges sharper than feature_angle at the start
  bool topology_changed_ = false;
};

// The hexagon H0..H5 of the quads on either side of `shared` (H0 its end, the
// quad of `shared` H0..H3, the other H3, H4, H5, H0), when both are on one
// surface, shared is no cut and the six vertices are distinct.
bool Regularizer::rotation(HalfedgeHandle shared, std::array<VertexHandle, 6>& H) const {
  if (cuts(shared)) return false;
  H[0] = mesh_.to_vertex_handle(shared);
  HalfedgeHandle h = shared;
  for (int i = 1; i < 4; ++i) H[i] = mesh_.to_vertex_handle(h = mesh_.next_halfedge_handle(h));
  h = mesh_.next_halfedge_handle(mesh_.opposite_halfedge_handle(shared));
  H[4] = mesh_.to_vertex_handle(h);
  H[5] = mesh_.to_vertex_handle(mesh_.next_halfedge_handle(h));
  return distinct(H);
}

// Every operation that involves v, with its deviation change: rotations of the
// edges of v's quads, collapses of their diagonals (a doublet goes by the
// collapse of its valence-2 vertex into the opposite corner of one of its
// quads) and v's split.
void Regularizer::candidates_at(VertexHandle v, std::vector<Candidate>& out) const {
  const bool v_interior = interior(v);
  const int n = valence(v);
  std::vector<EdgeHandle> edges;  // seen: the edges v's quads share
  // A fan at a cut is asked for by several candidates: each is walked once
  // here (an interior one is just the kept valence).
  std::vector<std::pair<std::pair<VertexHandle, FaceHandle>, Fan>> fans;
  const auto fan = [&](VertexHandle u, FaceHandle f) {
    if (interior(u)) return this->fan(u, f);
    const std::pair<VertexHandle, FaceHandle> key(u, f);
    for (const auto& known : fans)
      if (known.first == key) return known.second;
    fans.emplace_back(key, this->fan(u, f));
    return fans.back().second;
  };
  // Whether u keeps enough faces when its fan at f loses one: three at an
  // interior vertex (two is a doublet), one in a fan at a cut.
  const auto can_lose_face = [&](VertexHandle u, FaceHandle f) { return fan(u, f).faces >= (interior(u) ? 4 : 2); };
  for (auto f : mesh_.vf_range(v)) {
    for (auto h : mesh_.fh_range(f)) {
      const EdgeHandle e = mesh_.edge_handle(h);
      if (std::find(edges.begin(), edges.end(), e) != edges.end()) continue;
      edges.push_back(e);
      std::array<VertexHandle, 6> H;
      if (!rotation(h, H)) continue;
      const FaceHandle q = mesh_.face_handle(h), other = mesh_.opposite_face_handle(h);
      if (!can_lose_face(H[0], q) || !can_lose_face(H[3], q)) continue;
      const int lose = fan(H[0], q).delta(-1) + fan(H[3], q).delta(-1);
      for (int k : {1, 2}) {
        if (halfedge(H[k], H[k + 3]).is_valid()) continue;
        Candidate c(Candidate::Rotate);
        c.h = h;
        c.k = k;
        c.key = {Candidate::Rotate, H[0].idx(), H[3].idx(), H[k].idx()};
        c.delta = lose + fan(H[k], q).delta(1) + fan(H[k + 3], other).delta(1);
        out.push_back(c);
      }
    }
    const Quad q = quad(f);
    for (int i = 0; i < 4; ++i) {
      const VertexHandle gone = q[i], kept = q[(i + 2) % 4], b = q[(i + 1) % 4], d = q[(i + 3) % 4];
      if (!free(gone) || halfedge(gone, kept).is_valid()) continue;
      if (!can_lose_face(b, f) || !can_lose_face(d, f)) continue;
      const int gone_valence = valence(gone);
      Candidate c(Candidate::Collapse);
      c.f = f;
      c.gone = i;
      c.k = gone_valence;
      c.key = {Candidate::Collapse, gone.idx(), kept.idx(), 0};
      c.delta = -options_.interior_weight * std::abs(gone_valence - 4) + fan(kept, f).delta(gone_valence - 2) + fan(b, f).delta(-1) +
                fan(d, f).delta(-1);
      out.push_back(c);
    }
  }
  if (v_interior && n >= 5 && free(v)) {
    // Outgoing halfedges in rotation order; face(h[i]) lies between edges h[i] and h[i+1].
    std::vector<HalfedgeHandle> h = {mesh_.halfedge_handle(v)};
    for (int i = 1; i < n; ++i) h.push_back(mesh_.opposite_halfedge_handle(mesh_.prev_halfedge_handle(h.back())));
    // Fans of m <= n - m faces; with m == n - m, i and i + m give the same split.
    for (int m = 2; 2 * m <= n; ++m)
      for (int i = 0; i < n && !(2 * m == n && i >= m); ++i) {
        const int j = (i + m) % n;
        const VertexHandle b = mesh_.to_vertex_handle(h[i]), d = mesh_.to_vertex_handle(h[j]);
        Candidate c(Candidate::Split);
        c.h = h[i];
        c.k = m;
        c.key = {Candidate::Split, v.idx(), b.idx(), d.idx()};
        c.delta = options_.interior_weight * (std::abs(m + 1 - 4) + std::abs(n - m + 1 - 4) - std::abs(n - 4)) +
                  fan(b, mesh_.face_handle(h[i])).delta(1) + fan(d, mesh_.face_handle(h[j])).delta(1);
        out.push_back(c);
      }
  }
}

// New faces take their edges' marks from `marks` (none for new edges) and
// start their T0 searches at the triangle `seed`, one of a face they replace.
std::vector<FaceHandle> Regularizer::add_quads(const std::vector<Quad>& quads, const std::vector<int>& surfaces, int seed,
                                               const std::vector<std::pair<std::pair<int, int>, EdgeMarks>>& marks) {
  std::vector<FaceHandle> added;
  for (const Quad& q : quads) {
    const FaceHandle f = mesh_.add_face(q.data(), q.size());
    if (!f.is_valid()) {
      for (FaceHandle g : added) remove_face(g);
      return {};
    }
    for (VertexHandle v : q) ++face_count_[v.idx()];
    added.push_back(f);
  }
  for (std::size_t i = 0; i < added.size(); ++i) {
    mesh_.property(quads_.f_surface, added[i]) = surfaces[i];
    face_t0(added[i]) = FaceT0();
    face_t0(added[i]).triangle = seed;
    for (auto h : mesh_.fh_range(added[i])) {
      const EdgeHandle e = mesh_.edge_handle(h);
      const auto key = edge_key(h);
      const auto it = std::find_if(marks.begin(), marks.end(), [&](const auto& m) { return m.first == key; });
      mesh_.property(quads_.e_curve, e) = it == marks.end() ? kNone : it->second.curve;
      mesh_.property(crease_, e) = it != marks.end() && it->second.crease;
    }
  }
  return added;
}

// Replaces old_faces by new_quads (on the first old face's surface), keeping
// the curve ids of surviving edges. False, with the old faces back, when the
// new ones do not fit.
bool Regularizer::replace(Edit& edit, const std::vector<FaceHandle>& old_faces, const std::vector<Quad>& new_quads) {
  const int surface = quads_.surface(old_faces.front());
  for (FaceHandle f : old_faces) {
    edit.old_quads.push_back(quad(f));
    edit.old_surfaces.push_back(quads_.surface(f));
    edit.old_t0.push_back(face_t0(f));
    for (auto h : mesh_.fh_range(f)) {
      const auto key = edge_key(h);
      if (std::none_of(edit.marks.begin(), edit.marks.end(), [&](const auto& m) { return m.first == key; }))
        edit.marks.push_back({key, {quads_.curve(mesh_.edge_handle(h)), mesh_.property(crease_, mesh_.edge_handle(h))}});
    }
  }
  for (FaceHandle f : old_faces) remove_face(f);
  topology_changed_ = true;
  edit.seed = face_t0(old_faces.front()).triangle;
  if (!add_quads(new_quads, std::vector<int>(new_quads.size(), surface), edit.seed, edit.marks).empty()) {
    edit.new_quads = new_quads;
    return true;
  }
  undo(edit);
  return false;
}

void Regularizer::move(Edit& edit, VertexHandle v, const Vec3& p, bool project) {
  edit.old_points.push_back({v, mesh_.point(v)});
  edit.old_hints.push_back({v, hint(v)});
  mesh_.set_point(v, project ? projector_.onto_surface(p, quads_.surface(*mesh_.vf_range(v).begin()), hint(v)) : p);
}

// Takes back the moves of an edit from the `from`-th on, last first.
void Regularizer::restore_moves(Edit& edit, std::size_t from) {
  while (edit.old_points.size() > from) {
    mesh_.set_point(edit.old_points.back().first, edit.old_points.back().second);
    hint(edit.old_hints.back().first) = edit.old_hints.back().second;
    edit.old_points.pop_back();
    edit.old_hints.pop_back();
  }
}

void Regularizer::undo(Edit& edit) {
  restore_moves(edit, 0);
  for (const Quad& q : edit.new_quads) remove_face(mesh_.face_handle(halfedge(q[0], q[1])));
  const std::vector<FaceHandle> restored = add_quads(edit.old_quads, edit.old_surfaces, edit.seed, edit.marks);
  if (restored.empty()) throw MeshingError("regularize: an undone operation could not restore its faces");
  for (std::size_t i = 0; i < restored.size(); ++i) face_t0(restored[i]) = edit.old_t0[i];
  for (VertexHandle v : edit.new_vertices) mesh_.delete_vertex(v, false);
}

// Relaxes the free vertices of the region (touched and their neighbours) and
// keeps the edit when the region is unfolded, its minimum sj is at least
// min(before, floor_) and its quads (their samples) stay within the allowance of
// T0 or no farther than before. Only the last relaxation projects onto T0 (the
// moves are a fraction of an edge: the region stays near it in between), and
// the plain sj of the region's quads is checked before the fold and offset
// checks, which project their centroids: most operations fail it.
bool Regularizer::finish(std::vector<Edit>& edits, const std::vector<VertexHandle>& touched,
                         const RegionQuality& before) {
  const std::vector<VertexHandle> region = region_of(touched);
  std::vector<VertexHandle> movers;
  for (VertexHandle v : region)
    if (!mesh_.status(v).deleted() && free(v)) movers.push_back(v);
  const std::vector<FaceHandle> faces = faces_around(region);
  const double required = std::min(before.min_sj, floor_);
  const auto plain_sj_passes = [&](double margin) {
    for (FaceHandle f : faces) {
      const Quad q = quad(f);
      const double sj = scaled_jacobian(mesh_.point(q[0]), mesh_.point(q[1]), mesh_.point(q[2]), mesh_.point(q[3]));
      if (sj <= -margin || sj < required - margin) return false;
    }
    return true;
  };
  const auto relax = [&](bool project) {
    for (VertexHandle v : movers) {
      Vec3 centre(0, 0, 0);
      int neighbours = 0;
      for (auto w : mesh_.vv_range(v)) centre += mesh_.point(w), ++neighbours;
      move(edits.back(), v, centre / neighbours, project);
    }
  };
  bool kept = true;
  if (options_.relax_iterations > 0) {
    for (int iteration = 1; iteration < options_.relax_iterations; ++iteration) relax(false);
    // The last iteration is first made without projection: a try whose plain
    // sj is then clearly short is undone before any T0 search. Projection
    // moves a vertex by a small fraction of an edge: on the dev models no kept
    // try was within kPrecheckMargin of failing this.
    const std::size_t unprojected = edits.back().old_points.size();
    relax(false);
    kept = plain_sj_passes(kPrecheckMargin);
    restore_moves(edits.back(), unprojected);
    if (kept) relax(true);
  }
  kept = kept && plain_sj_passes(0);
  // Fold and offset face by face (the sj bound holds now): the first failure
  // ends the check before the remaining centroids are projected. Newest
  // faces first: the edits' own faces, which have the highest handles, are
  // the likeliest to fail.
  const double limit = std::max(before.offset, offset_allowance_);
  for (auto f = faces.rbegin(); kept && f != faces.rend(); ++f)
    kept = !folded(*f) && offset(*f) <= limit;
  if (kept) {
    for (const Edit& edit : edits)
      if (edit.gone.is_valid()) mesh_.delete_vertex(edit.gone, false);
    // The candidates and checks of the vertices two rings around changed.
    dirty_.resize(mesh_.n_vertices(), 1);
    for (VertexHandle v : region_of(region))
      if (!mesh_.status(v).deleted()) dirty_[v.idx()] = 1;
    return true;
  }
  undo(edits);
  ++report_.undone;
  return false;
}

// Applies c's change of topology (and the collapse's first placement),
// adding the vertices it touches; false, with nothing changed, when c does not
// fit. With measure_before, edit.before is the quality around them first
// (the second operation of a pair is checked against the first one's).
bool Regularizer::perform(const Candidate& c, Edit& edit, std::vector<VertexHandle>& touched, bool measure_before) {
  std::vector<FaceHandle> old_faces;
  std::vector<Quad> new_quads;
  std::vector<VertexHandle> mine;
  VertexHandle& gone = edit.gone;
  switch (c.kind) {
    case Candidate::Rotate: {
      std::array<VertexHandle, 6> H;
      rotation(c.h, H);
      mine.assign(H.begin(), H.end());
      old_faces = {mesh_.face_handle(c.h), mesh_.opposite_face_handle(c.h)};
      auto quad_from = [&](int s) { return Quad{H[s % 6], H[(s + 1) % 6], H[(s + 2) % 6], H[(s + 3) % 6]}; };
      new_quads = {quad_from(c.k), quad_from(c.k + 3)};
      break;
    }
    case Candidate::Collapse: {
      const Quad q = quad(c.f);
      gone = q[c.gone];
      const VertexHandle kept = q[(c.gone + 2) % 4];
      // A neighbour of both besides the side corners would get two edges to kept.
      for (auto w : mesh_.vv_range(gone))
        if (w != q[(c.gone + 1) % 4] && w != q[(c.gone + 3) % 4] && halfedge(kept, w).is_valid())
          return false;
      mine.assign(q.begin(), q.end());
      for (auto w : mesh_.vv_range(gone)) mine.push_back(w);
      old_faces.push_back(c.f);
      for (auto g : mesh_.vf_range(gone)) {
        if (g == c.f) continue;
        old_faces.push_back(g);
        Quad merged = quad(g);
        std::replace(merged.begin(), merged.end(), gone, kept);
        if (!distinct(merged)) return false;
        new_quads.push_back(merged);
      }
      break;
    }
    case Candidate::Split: {
      // v splits into v1 (the m faces from edge h to edge h + m) and v; the
      // new quad (v1, b, v, d) fills the gap between them.
      const VertexHandle v = mesh_.from_vertex_handle(c.h);
      std::vector<HalfedgeHandle> h = {c.h};
      for (int i = 0; i < c.k; ++i) h.push_back(mesh_.opposite_halfedge_handle(mesh_.prev_halfedge_handle(h.back())));
      const VertexHandle b = mesh_.to_vertex_handle(h.front()), d = mesh_.to_vertex_handle(h.back());
      Vec3 inner(0, 0, 0);
      for (int i = 1; i < c.k; ++i) inner += mesh_.point(mesh_.to_vertex_handle(h[i]));
      inner /= c.k - 1;
      const VertexHandle v1 = quads_.add_vertex((2 * mesh_.point(v) + inner) / 3);
      interior_.resize(mesh_.n_vertices(), 1);
      free_.resize(mesh_.n_vertices(), 1);
      face_count_.resize(mesh_.n_vertices(), 0);
      edit.new_vertices.push_back(v1);
      if (quads_.label(v) != kNone) quads_.set_label(v1, quads_.label(v));
      hint(v1) = hint(v);
      for (int i = 0; i < c.k; ++i) {
        const FaceHandle g = mesh_.face_handle(h[i]);
        old_faces.push_back(g);
        Quad renamed = quad(g);
        std::replace(renamed.begin(), renamed.end(), v, v1);
        new_quads.push_back(renamed);
      }
      // The first fan face holds v -> b, so the new quad runs b -> v1.
      new_quads.push_back(Quad{b, v1, d, v});
      mine = {v, b, d};
      for (auto w : mesh_.vv_range(v)) mine.push_back(w);
      break;
    }
  }
  if (measure_before) edit.before = quality(faces_around(region_of(mine)));
  if (!replace(edit, old_faces, new_quads)) return false;
  // Sorted: a pair looks for its second operation in this order.
  touched.insert(touched.end(), mine.begin(), mine.end());
  touched.insert(touched.end(), edit.new_vertices.begin(), edit.new_vertices.end());
  touched.erase(std::remove(touched.begin(), touched.end(), gone), touched.end());
  touched = sorted_unique(std::move(touched));
  if (c.kind == Candidate::Collapse) {
    const VertexHandle kept = edit.old_quads.front()[(c.gone + 2) % 4];
    if (free(kept)) move(edit, kept, (mesh_.point(kept) + mesh_.point(gone)) / 2);
  }
  return true;
}

// An operation whose region holds an inverted or folded quad would need the
// relaxation to untangle it (the check wants every quad valid): that is the
// smoothing's job, so it is not tried. A flat quad (sj 0 up to rounding) may go.
bool Regularizer::apply(const Candidate& c) {
  std::vector<Edit> edits(1);
  std::vector<VertexHandle> touched;
  if (!perform(c, edits[0], touched, true)) return false;
  if (edits[0].before.min_sj < -kFlat) {
    undo(edits);
    return false;
  }
  return finish(edits, touched, edits[0].before);
}

// A deviation-neutral operation followed by the best one it enables among the
// vertices it touched, kept when together they lower the deviation. The
// minimum sj before is the first one's: taken over a subset of the pair's
// region, it makes the check, if anything, stricter.
bool Regularizer::apply_pair(const Candidate& first) {
  std::vector<Edit> edits(1);
  std::vector<VertexHandle> touched;
  if (!perform(first, edits[0], touched, true)) return false;
  if (edits[0].before.min_sj < -kFlat) {
    undo(edits);
    return false;
  }
  std::vector<Candidate> next;
  for (VertexHandle v : touched)
    if (irregular(v)) candidates_at(v, next);  // an improving operation changes an irregular fan
  const Candidate* best = nullptr;
  for (const Candidate& c : next)
    if (!best || c.delta < best->delta) best = &c;
  if (best && first.delta + best->delta < 0) {
    edits.emplace_back();
    if (perform(*best, edits[1], touched, false)) {
      if (!finish(edits, touched, edits[0].before)) return false;
      count(first);
      count(*best);
      ++report_.pairs;
      return true;
    }
    edits.pop_back();
  }
  undo(edits);
  return false;
}

void Regularizer::count(const Candidate& c) {
  switch (c.kind) {
    case Candidate::Rotate: ++report_.edges_rotated; break;
    case Candidate::Collapse: ++(is_doublet(c) ? report_.doublets_removed : report_.diagonals_collapsed); break;
    case Candidate::Split: ++report_.vertices_split; break;
  }
}

// A candidate's handles again from its vertex indices: an undone operation
// restores topology and positions exactly, but under new face and halfedge
// handles, so the list of a vertex stays right and is made once per visit.
void Regularizer::resolve(Candidate& c) const {
  const auto vertex = [](int i) { return VertexHandle(i); };
  switch (c.kind) {
    case Candidate::Rotate: c.h = halfedge(vertex(c.key[2]), vertex(c.key[1])); break;
    case Candidate::Split: c.h = halfedge(vertex(c.key[1]), vertex(c.key[2])); break;
    case Candidate::Collapse:
      for (auto f : mesh_.vf_range(vertex(c.key[1]))) {
        const Quad q = quad(f);
        for (int i = 0; i < 4; ++i)
          if (q[i].idx() == c.key[1] && q[(i + 2) % 4].idx() == c.key[2]) c.f = f, c.gone = i;
      }
      break;
  }
}

int Regularizer::sweep() {
  std::vector<VertexHandle> targets;
  for (auto v : mesh_.vertices())
    if (irregular(v)) targets.push_back(v);
  int accepted = 0;
  dirty_.resize(mesh_.n_vertices(), 1);
  std::vector<Candidate> candidates;
  for (VertexHandle v : targets) {
    // A vertex where everything failed is tried again only when an operation nearby was kept.
    if (!dirty_[v.idx()]) continue;
    dirty_[v.idx()] = 0;
    if (mesh_.status(v).deleted() || !irregular(v)) continue;
    candidates.clear();
    candidates_at(v, candidates);
    std::stable_sort(candidates.begin(), candidates.end(),
                     [](const Candidate& a, const Candidate& b) { return a.delta < b.delta; });
    // Best first: single operations that lower the deviation (a doublet's may
    // keep it), then deviation-neutral ones as lookahead pairs; one budget of tries.
    std::vector<char> tried(candidates.size(), 0);
    bool done = false;
    int n = 0;
    for (std::size_t i = 0; i < candidates.size() && !done && n < options_.max_candidates; ++i) {
      Candidate& c = candidates[i];
      if (c.delta > (is_doublet(c) ? 0 : -1)) continue;
      tried[i] = 1, ++n;
      resolve(c);
      if ((done = apply(c))) count(c);
    }
    for (std::size_t i = 0; i < candidates.size() && options_.lookahead && !done && n < options_.max_candidates; ++i) {
      Candidate& c = candidates[i];
      if (tried[i] || c.delta > 0) continue;
      ++n;
      resolve(c);
      done = apply_pair(c);
    }
    accepted += done;
  }
  return accepted;
}

}  // namespace

RegularizeReport regularize_quads(QuadModel& quads, const Model& t0, const RegularizeOptions& options,
                                  const T0Projector* projector) {
  if (options.sweeps < 0 || options.relax_iterations < 0 || options.max_candidates < 0)
    throw InputError("regularize: sweeps, relax_iterations and max_candidates must be >= 0");
  RegularizeReport report;
  std::optional<T0Projector> own;
  Regularizer regularizer(quads, t0, projector ? *projector : own.emplace(t0), options, report);
  report.irregular_before = regularizer.irregular_interior();
  report.deviation_before = regularizer.deviation();
  for (int sweep = 0; sweep < options.sweeps; ++sweep)
    if (regularizer.sweep() == 0) break;
  report.irregular_after = regularizer.irregular_interior();
  report.deviation_after = regularizer.deviation();
  if (regularizer.topology_changed()) compact(quads);
  return report;
}

}  // namespace lq

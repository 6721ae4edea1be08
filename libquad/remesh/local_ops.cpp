#include "remesh/local_ops.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <vector>

#include "quality/triangle_tree.hpp"

namespace lq {
namespace {

constexpr double kDegree = M_PI / 180.0;

Vec3 unit_normal(const Vec3& a, const Vec3& b, const Vec3& c) { return ((b - a) % (c - a)).normalize_cond(); }

// 4 sqrt(3) area / sum of squared edge lengths: 1 for an equilateral triangle, 0 degenerate.
double shape_quality(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double sum2 = (b - a).sqrnorm() + (c - b).sqrnorm() + (a - c).sqrnorm();
  if (sum2 <= 0) return 0;
  return 2 * std::sqrt(3.0) * ((b - a) % (c - a)).norm() / sum2;
}

Vec3 face_normal(const TriMesh& mesh, FaceHandle f) {
  auto h = mesh.halfedge_handle(f);
  const Vec3& a = mesh.point(mesh.from_vertex_handle(h));
  const Vec3& b = mesh.point(mesh.to_vertex_handle(h));
  const Vec3& c = mesh.point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h)));
  return unit_normal(a, b, c);
}

bool is_feature(const Model& model, HalfedgeHandle h) { return is_feature_edge(model, model.mesh.edge_handle(h)); }

// A triangle of the fan of v0 as it is after v0 moves onto v1.
struct ChangedFace {
  FaceHandle face;
  Vec3 normal_before, normal_after;
  std::array<Vec3, 3> corner;          // positions after
  std::array<VertexHandle, 3> vertex;  // vertices after
};

// The cheap half of the test of collapsing h (from v0 onto v1, one sheet):
// no curve pieces merge, no edge joins what another sheet joins, and every
// changed triangle (in `changed`, as it would be) keeps its shape, normal and
// reference by `options`; `quality` gets the worst shape among them.
bool collapse_shape_ok(const Model& model, HalfedgeHandle h, const CollapseOptions& options,
                       const ReferenceNormal& reference, std::vector<ChangedFace>& changed, double& quality) {
  const TriMesh& mesh = model.mesh;
  const VertexHandle v0 = mesh.from_vertex_handle(h), v1 = mesh.to_vertex_handle(h);
  const HalfedgeHandle o = mesh.opposite_halfedge_handle(h);
  // A triangle (v0, v1, x) disappears and its edges v0-x and v1-x become one:
  // two feature edges would merge two curve pieces into one edge.
  if (!mesh.is_boundary(h) && is_feature(model, mesh.prev_halfedge_handle(h)) &&
      is_feature(model, mesh.next_halfedge_handle(h)))
    return false;
  if (!mesh.is_boundary(o) && is_feature(model, mesh.next_halfedge_handle(o)) &&
      is_feature(model, mesh.prev_halfedge_handle(o)))
    return false;

  // The edges v0-x become v1-x: none may join what another sheet already joins.
  for (auto x : mesh.vv_range(v0))
    if (x != v1 && joined_elsewhere(model, v1, x) && !mesh.find_halfedge(v1, x).is_valid()) return false;

  const FaceHandle removed[2] = {mesh.face_handle(h), mesh.face_handle(o)};
  const Vec3 p0 = mesh.point(v0), p1 = mesh.point(v1);
  const double cos_change = std::cos(options.max_normal_change * kDegree);
  const double cos_reference = std::cos(options.max_reference_angle * kDegree);

  changed.clear();
  quality = 1;
  double distance2 = std::numeric_limits<double>::infinity();
  for (auto f : mesh.vf_range(v0)) {
    if (f == removed[0] || f == removed[1]) continue;
    Vec3 before[3];
    std::array<Vec3, 3> after;
    std::array<VertexHandle, 3> corner;
    int k = 0;
    for (auto u : mesh.fv_range(f)) {
      before[k] = mesh.point(u);
      after[k] = u == v0 ? p1 : before[k];
      corner[k] = u == v0 ? v1 : u;
      ++k;
    }
    // Below min_quality only when no worse than before: a needle the fan
    // already has (a point cut next to a T0 vertex) would otherwise refuse
    // every candidate but the two that remove it.
    const double q = shape_quality(after[0], after[1], after[2]);
    if (q < options.min_quality && q < shape_quality(before[0], before[1], before[2])) return false;
    quality = std::min(quality, q);
    const Vec3 n0 = unit_normal(before[0], before[1], before[2]);
    const Vec3 n1 = unit_normal(after[0], after[1], after[2]);
    if ((n0 | n1) < cos_change) return false;
    if (reference) {
      const Vec3 r = reference(f);
      if (r.sqrnorm() > 0 && (n1 | r) < cos_reference) return false;
    }
    if (options.max_distance > 0)
      distance2 = std::min(distance2, (closest_point_on_triangle(p0, after[0], after[1], after[2]) - p0).sqrnorm());
    changed.push_back({f, n0, n1, after, corner});
  }
  return options.max_distance <= 0 || distance2 <= options.max_distance * options.max_distance;
}

// The changed triangles of one sheet of a candidate, kept from its shape test.
struct ChangedSpan {
  const ChangedFace* first;
  const ChangedFace* last;
  const ChangedFace* begin() const { return first; }
  const ChangedFace* end() const { return last; }
};

// The rest of the test, for a candidate whose shape test gave `changed`:
// OpenMesh's link test (it costs more than the shape test, and most candidates
// fail that or lose to a better one), no fold, and the fit. `change` is
// scratch space for the fit.
bool collapse_rest_ok(const Model& model, HalfedgeHandle h, const CollapseOptions& options, const ChangeFit& fit,
                      ChangedSpan changed, LocalChange& change) {
  const TriMesh& mesh = model.mesh;
  const VertexHandle v0 = mesh.from_vertex_handle(h);
  const FaceHandle removed[2] = {mesh.face_handle(h), mesh.face_handle(mesh.opposite_halfedge_handle(h))};
  const double cos_fold = std::cos(options.max_fold_angle * kDegree);
  // is_collapse_ok is not const in OpenMesh, but only reads.
  if (!const_cast<TriMesh&>(mesh).is_collapse_ok(h)) return false;

  auto normals_of = [&](FaceHandle f, Vec3& before, Vec3& after) {
    for (const ChangedFace& c : changed)
      if (c.face == f) {
        before = c.normal_before;
        after = c.normal_after;
        return;
      }
    before = after = face_normal(mesh, f);
  };
  // No fold: across every non-feature edge of a changed triangle, the neighbour
  // it has after the collapse keeps its normal close, or at least no further than before.
  for (const ChangedFace& c : changed) {
    for (auto k : mesh.fh_range(c.face)) {
      if (is_feature(model, k)) continue;
      HalfedgeHandle across = mesh.opposite_halfedge_handle(k);
      FaceHandle g = mesh.face_handle(across);
      if (g == removed[0] || g == removed[1]) {
        // k is v0-x of a vanishing (v0, v1, x): the neighbour becomes the face beyond v1-x.
        HalfedgeHandle v1x;
        for (auto r : mesh.fh_range(g))
          if (r.from() != v0 && r.to() != v0) v1x = r;
        if (!v1x.is_valid() || is_feature(model, v1x)) continue;
        g = mesh.face_handle(mesh.opposite_halfedge_handle(v1x));
      }
      if (!g.is_valid()) continue;
      Vec3 g_before, g_after;
      normals_of(g, g_before, g_after);
      const double dot_after = c.normal_after | g_after;
      if (dot_after < cos_fold && dot_after < (c.normal_before | g_before) - 1e-9) return false;
    }
  }
  if (!fit) return true;
  change.before.clear();
  change.after.clear();
  for (auto f : mesh.vf_range(v0)) change.before.push_back(f);
  for (const ChangedFace& c : changed) change.after.push_back({c.corner, c.vertex});
  change.removed = v0;
  return fit(change);
}

// The halfedge from the copy c to a copy of model vertex `target` along a feature edge; invalid when none.
HalfedgeHandle feature_halfedge_to(const Model& model, VertexHandle c, int target) {
  for (auto h : model.mesh.voh_range(c))
    if (model.model_vertex(h.to()) == target && is_feature(model, h)) return h;
  return HalfedgeHandle();
}

// Collapses h and keeps the curve id on the edges that merge at its triangles.
void collapse_keeping_curves(Model& model, HalfedgeHandle h) {
  TriMesh& mesh = model.mesh;
  const VertexHandle v1 = mesh.to_vertex_handle(h);
  std::pair<VertexHandle, int> merged[2];
  int n = 0;
  for (HalfedgeHandle side : {h, mesh.opposite_halfedge_handle(h)}) {
    if (mesh.is_boundary(side)) continue;
    const HalfedgeHandle next = mesh.next_halfedge_handle(side), prev = mesh.prev_halfedge_handle(side);
    const VertexHandle x = mesh.to_vertex_handle(next);
    const int curve = model.is_curve(mesh.edge_handle(next)) ? model.curve(mesh.edge_handle(next))
                                                               : model.curve(mesh.edge_handle(prev));
    merged[n++] = {x, curve};
  }
  mesh.collapse(h);
  for (int i = 0; i < n; ++i) {
    const HalfedgeHandle k = mesh.find_halfedge(v1, merged[i].first);
    if (k.is_valid()) mesh.property(model.e_curve, mesh.edge_handle(k)) = merged[i].second;
  }
}

}  // namespace

bool joined_elsewhere(const Model& model, VertexHandle a, VertexHandle b) {
  if (!model.has_copies(a) && !model.has_copies(b)) return false;  // then only a-b itself can join them
  const int mb = model.model_vertex(b);
  bool joined = false;
  model.for_each_copy(a, [&](VertexHandle c) {
    for (auto n : model.mesh.vv_range(c))
      if (model.model_vertex(n) == mb && !(c == a && n == b)) joined = true;
  });
  return joined;
}

VertexHandle split_face_at(Model& model, FaceHandle f, const Vec3& bary) {
  TriMesh& mesh = model.mesh;
  Vec3 p(0, 0, 0);
  int k = 0;
  for (auto u : mesh.fv_range(f)) p += bary[k++] * mesh.point(u);
  const VertexHandle v = model.add_vertex(p);
  mesh.split_copy(f, v);
  for (auto e : mesh.ve_range(v)) mesh.property(model.e_curve, e) = Model::kNone;
  return v;
}

VertexHandle split_edge_at(Model& model, HalfedgeHandle h, double t) {
  TriMesh& mesh = model.mesh;
  const EdgeHandle e = mesh.edge_handle(h);
  const Vec3 p = (1 - t) * mesh.point(mesh.from_vertex_handle(h)) + t * mesh.point(mesh.to_vertex_handle(h));
  if (!model.is_curve(e)) {
    // Inside a sheet: the new edges copy e (no curve), the new faces their halves.
    const VertexHandle v = model.add_vertex(p);
    mesh.split_copy(e, v);
    return v;
  }
  // core's split_edge cuts every sheet and sets f:surface and e:curve; the other
  // face properties come from the face each new one was cut from, found by the
  // vertex opposite the split edge.
  const VertexHandle a = mesh.from_vertex_handle(h);
  const int mb = model.model_vertex(mesh.to_vertex_handle(h));
  std::unordered_map<int, FaceHandle> face_opposite;  // opposite vertex idx -> face
  model.for_each_copy(a, [&](VertexHandle ac) {
    for (auto k : mesh.voh_range(ac)) {
      if (model.model_vertex(k.to()) != mb) continue;
      for (HalfedgeHandle side : {HalfedgeHandle(k), HalfedgeHandle(mesh.opposite_halfedge_handle(k))})
        if (!mesh.is_boundary(side))
          face_opposite[mesh.to_vertex_handle(mesh.next_halfedge_handle(side)).idx()] = mesh.face_handle(side);
    }
  });
  const VertexHandle v = split_edge(model, e, p);
  model.for_each_copy(v, [&](VertexHandle c) {
    for (auto k : mesh.voh_range(c)) {
      if (mesh.is_boundary(k)) continue;
      // The face of k is (c, end, x) or (c, x, end), x the opposite vertex.
      auto found = face_opposite.find(mesh.to_vertex_handle(mesh.next_halfedge_handle(k)).idx());
      if (found == face_opposite.end()) found = face_opposite.find(mesh.to_vertex_handle(k).idx());
      if (found != face_opposite.end() && found->second != mesh.face_handle(k))
        mesh.copy_all_properties(found->second, mesh.face_handle(k), false);
    }
  });
  return v;
}

VertexRole vertex_role(const Model& model, VertexHandle v) {
  if (model.is_corner(v)) return VertexRole::fixed;
  const TriMesh& mesh = model.mesh;
  bool any_feature = false, fixed = false;
  int curve = Model::kNone - 1;  // unset
  model.for_each_copy(v, [&](VertexHandle c) {
    int features = 0;
    for (auto h : mesh.voh_range(c)) {
      if (!is_feature(model, h)) continue;
      ++features;
      const int id = model.curve(h);  // kNone for an open boundary that is no curve
      if (curve == Model::kNone - 1) curve = id;
      else if (id != curve) fixed = true;
    }
    if (features != 0 && features != 2) fixed = true;
    any_feature = any_feature || features > 0;
  });
  if (fixed) return VertexRole::fixed;
  if (any_feature) return VertexRole::curve;
  if (model.has_copies(v)) return VertexRole::fixed;
  // Without feature edges every triangle around v must be on one surface.
  int surface = Model::kNone - 1;
  for (auto f : mesh.vf_range(v)) {
    if (surface == Model::kNone - 1) surface = model.surface(f);
    else if (model.surface(f) != surface) return VertexRole::fixed;
  }
  return VertexRole::surface;
}

bool collapse_vertex(Model& model, VertexHandle v, const CollapseOptions& options, const ReferenceNormal& reference,
                     const ChangeFit& fit) {
  TriMesh& mesh = model.mesh;
  if (mesh.status(v).deleted()) return false;
  const VertexRole role = vertex_role(model, v);
  if (role == VertexRole::fixed) return false;

  // Candidates: one halfedge per sheet, all towards the same model vertex;
  // candidate i is sheets[first[i]] .. sheets[first[i + 1] - 1]. The scratch
  // is kept between calls for its capacity (collapses are tried again and again).
  thread_local std::vector<HalfedgeHandle> sheets;
  thread_local std::vector<std::size_t> first;
  sheets.clear();
  first.assign(1, 0);
  if (role == VertexRole::surface) {
    for (auto h : mesh.voh_range(v)) {
      sheets.push_back(h);
      first.push_back(sheets.size());
    }
  } else {
    for (auto h : mesh.voh_range(v)) {
      if (!is_feature(model, h)) continue;
      const int target = model.model_vertex(h.to());
      bool complete = true;
      model.for_each_copy(v, [&](VertexHandle c) {
        const HalfedgeHandle k = c == v ? HalfedgeHandle(h) : feature_halfedge_to(model, c, target);
        if (k.is_valid()) sheets.push_back(k);
        else complete = false;
      });
      if (!complete) sheets.resize(first.back());
      else first.push_back(sheets.size());
    }
  }
  const std::size_t candidates = first.size() - 1;

  // The cheap test first for every candidate, then the rest, best shape first:
  // the first that passes is the one with the best worst triangle (the first
  // of equals), and the costly tests run for no candidate that would lose.
  // The changed triangles of every sheet that passed are kept (sheet j's in
  // kept[kept_range[j].first, .second)) for the rest of its test.
  thread_local std::vector<ChangedFace> changed, kept;
  thread_local std::vector<std::pair<std::size_t, std::size_t>> kept_range;
  thread_local std::vector<std::pair<double, std::size_t>> order;  // (worst shape over the sheets, candidate)
  kept.clear();
  kept_range.assign(sheets.size(), {0, 0});
  order.clear();
  for (std::size_t i = 0; i < candidates; ++i) {
    double worst = 1;
    bool ok = true;
    for (std::size_t j = first[i]; j < first[i + 1]; ++j) {
      double q = 0;
      ok = collapse_shape_ok(model, sheets[j], options, reference, changed, q);
      if (!ok) break;
      worst = std::min(worst, q);
      kept_range[j] = {kept.size(), kept.size() + changed.size()};
      kept.insert(kept.end(), changed.begin(), changed.end());
    }
    if (ok) order.push_back({worst, i});
  }
  // Equal shapes in candidate order, as a stable sort would leave them (std::sort allocates nothing).
  std::sort(order.begin(), order.end(),
            [](const auto& a, const auto& b) { return a.first > b.first || (a.first == b.first && a.second < b.second); });
  std::size_t best = candidates;
  thread_local LocalChange change;
  for (const auto& [worst, i] : order) {
    bool ok = true;
    for (std::size_t j = first[i]; j < first[i + 1] && ok; ++j)
      ok = collapse_rest_ok(model, sheets[j], options, fit,
                            {kept.data() + kept_range[j].first, kept.data() + kept_range[j].second}, change);
    if (ok) {
      best = i;
      break;
    }
  }
  if (best == candidates) return false;
  for (std::size_t j = first[best]; j < first[best + 1]; ++j) collapse_keeping_curves(model, sheets[j]);
  return true;
}

bool swap_ok(const Model& model, EdgeHandle e, const SwapCheck& check, const ReferenceNormal& reference,
             const ChangeFit& fit) {
  const TriMesh& mesh = model.mesh;
  if (is_feature_edge(model, e)) return false;
  const HalfedgeHandle h = mesh.halfedge_handle(e, 0), g = mesh.halfedge_handle(e, 1);
  const FaceHandle fh = mesh.face_handle(h), fg = mesh.face_handle(g);
  if (model.surface(fh) != model.surface(fg)) return false;
  if (!mesh.is_flip_ok(e)) return false;
  const VertexHandle vc = mesh.to_vertex_handle(mesh.next_halfedge_handle(h));
  const VertexHandle vd = mesh.to_vertex_handle(mesh.next_halfedge_handle(g));
  if (joined_elsewhere(model, vc, vd)) return false;
  const Vec3& a = mesh.point(mesh.from_vertex_handle(h));
  const Vec3& b = mesh.point(mesh.to_vertex_handle(h));
  const Vec3& c = mesh.point(vc);
  const Vec3& d = mesh.point(vd);
  // (a, b, c) and (b, a, d) become (a, d, c) and (d, b, c).
  if (shape_quality(a, d, c) < check.min_quality || shape_quality(d, b, c) < check.min_quality) return false;
  const Vec3 mean = (unit_normal(a, b, c) + unit_normal(b, a, d)).normalize_cond();
  const Vec3 n1 = unit_normal(a, d, c), n2 = unit_normal(d, b, c);
  const double cos_change = std::cos(check.max_normal_change * kDegree);
  if ((n1 | mean) < cos_change || (n2 | mean) < cos_change) return false;
  if (reference) {
    const double cos_reference = std::cos(check.max_reference_angle * kDegree);
    for (FaceHandle f : {fh, fg}) {
      const Vec3 r = reference(f);
      if (r.sqrnorm() > 0 && ((n1 | r) < cos_reference || (n2 | r) < cos_reference)) return false;
    }
  }
  if (!fit) return true;
  const VertexHandle va = mesh.from_vertex_handle(h), vb = mesh.to_vertex_handle(h);
  thread_local LocalChange change;  // kept for its capacity: most swap tests reach the fit
  change.before.assign({fh, fg});
  change.after.assign({{{a, d, c}, {va, vd, vc}}, {{d, b, c}, {vd, vb, vc}}});
  change.removed = VertexHandle();
  return fit(change);
}

}  // namespace lq

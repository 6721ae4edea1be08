#include "remesh/flip.hpp"

#include <cmath>
#include <deque>

namespace lq {
namespace {

double angle_at(const Vec3& apex, const Vec3& a, const Vec3& b) {
  const Vec3 u = a - apex, v = b - apex;
  return std::atan2((u % v).norm(), u | v);
}

Vec3 unit_normal(const Vec3& a, const Vec3& b, const Vec3& c) { return ((b - a) % (c - a)).normalize_cond(); }

}  // namespace

int delaunay_flips(Model& model, const FlipOptions& options, const ReferenceFit& fit) {
  TriMesh& mesh = model.mesh;
  const double min_cos = std::cos(options.max_normal_angle * M_PI / 180.0);
  std::vector<int> flips(mesh.n_edges(), 0);
  std::vector<char> queued(mesh.n_edges(), 1);
  std::deque<EdgeHandle> queue;
  for (auto e : mesh.edges())
    if (!e.deleted()) queue.push_back(e);
  int total = 0;
  while (!queue.empty()) {
    const EdgeHandle e = queue.front();
    queue.pop_front();
    queued[e.idx()] = 0;
    if (mesh.is_boundary(e) || model.is_curve(e) || flips[e.idx()] >= options.max_flips_per_edge) continue;
    const HalfedgeHandle h = mesh.halfedge_handle(e, 0), g = mesh.halfedge_handle(e, 1);
    const VertexHandle a = mesh.from_vertex_handle(h), b = mesh.to_vertex_handle(h);
    const VertexHandle c = mesh.to_vertex_handle(mesh.next_halfedge_handle(h));
    const VertexHandle d = mesh.to_vertex_handle(mesh.next_halfedge_handle(g));
    const Vec3 &pa = mesh.point(a), &pb = mesh.point(b), &pc = mesh.point(c), &pd = mesh.point(d);
    if (angle_at(pc, pa, pb) + angle_at(pd, pb, pa) <= M_PI * (1 + 1e-9)) continue;
    // The swap replaces (a, b, c) and (b, a, d) by (a, d, c) and (d, b, c).
    const Vec3 n = (unit_normal(pa, pb, pc) + unit_normal(pb, pa, pd)).normalize_cond();
    const Vec3 n1 = unit_normal(pa, pd, pc), n2 = unit_normal(pd, pb, pc);
    if ((unit_normal(pa, pb, pc) | unit_normal(pb, pa, pd)) < min_cos) continue;
    if ((n1 | n) < min_cos || (n2 | n) < min_cos) continue;
    if (!mesh.is_flip_ok(e) || joined_elsewhere(model, c, d)) continue;
    if (fit && (!fit({pa, pd, pc}, {a, d, c}) || !fit({pd, pb, pc}, {d, b, c}))) continue;
    mesh.flip(e);
    ++flips[e.idx()];
    ++total;
    // The four edges around the swapped one may now be non-Delaunay.
    for (HalfedgeHandle k : {mesh.next_halfedge_handle(h), mesh.prev_halfedge_handle(h),
                             mesh.next_halfedge_handle(g), mesh.prev_halfedge_handle(g)}) {
      const EdgeHandle ke = mesh.edge_handle(k);
      if (!queued[ke.idx()]) {
        queued[ke.idx()] = 1;
        queue.push_back(ke);
      }
    }
  }
  return total;
}

}  // namespace lq

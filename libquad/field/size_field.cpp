#include "field/size_field.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <limits>
#include <queue>
#include <sstream>

#include "core/box_tree.hpp"
#include "core/error.hpp"
#include "core/records.hpp"
#include "field/geometry.hpp"

namespace lq {
namespace {

using namespace box_tree;

using field_geometry::Geometry;
using field_geometry::is_feature;
using field_geometry::unit_or;


double uniform_size(const Model& model, const SizeOptions& options, const Geometry& g) {
  if (options.size > 0) return options.size;
  if (options.quads > 0) {
    double area = 0;
    for (double a : g.face_area) area += a;
    return std::sqrt(area / options.quads);
  }
  return options.size_rel * bbox_diagonal(model.mesh);
}

void check_options(const Model& model, const SizeOptions& options) {
  auto fail = [](const std::string& cause) { throw InputError("size field: " + cause); };
  if (!(options.size >= 0) || !(options.size_rel >= 0) || options.quads < 0)
    fail("the requested size must be positive");
  if (options.prescribed.empty() && options.size == 0 && options.size_rel == 0 && options.quads == 0)
    fail("no size requested");
  if (!options.prescribed.empty()) {
    if (options.prescribed.size() != static_cast<std::size_t>(model.num_model_vertices))
      fail(std::to_string(options.prescribed.size()) + " prescribed sizes for " +
           std::to_string(model.num_model_vertices) + " vertices");
    for (double h : options.prescribed)
      if (!(h > 0) || !std::isfinite(h)) fail("a prescribed size is not a positive number");
  }
  if (options.points_per_turn < 1) fail("points per turn must be at least 1");
  if (!(options.gradation == 0 || options.gradation >= 1)) fail("the gradation must be 0 (off) or at least 1");
  if (!(options.size_min >= 0) || !(options.size_max >= 0)) fail("size clamps must be positive");
  if (options.size_max > 0 && options.size_min > options.size_max) fail("size-min is larger than size-max");
}

// Per vertex: the largest normal curvature towards a neighbour, the angle
// between the two vertex normals over their distance (exact on a sphere or a
// cylinder, whatever the triangle shapes). Only pairs of vertices off the
// curves take part, since a curve vertex's normal mixes the surfaces that
// meet there; a curve vertex takes the largest value of its neighbours. Then
// the median over the vertex and its neighbours, so that one noisy normal of
// a scan does not shrink the size around it.
std::vector<double> surface_curvature(const Model& model, const Geometry& g) {
  const TriMesh& mesh = model.mesh;
  std::vector<double> edge_max(mesh.n_vertices(), 0.0);
  for (auto e : mesh.edges()) {
    const VertexHandle a = e.v0(), b = e.v1();
    if (e.deleted() || g.on_feature[a.idx()] || g.on_feature[b.idx()]) continue;
    const double angle = std::acos(
        std::clamp(OpenMesh::dot(g.vertex_normal[a.idx()], g.vertex_normal[b.idx()]), -1.0, 1.0));
    const double distance = (mesh.point(a) - mesh.point(b)).norm();
    if (!(distance > 0)) continue;
    const double kappa = angle / distance;
    for (auto v : {a, b}) edge_max[v.idx()] = std::max(edge_max[v.idx()], kappa);
  }
  for (auto v : mesh.vertices())
    if (!v.deleted() && g.on_feature[v.idx()])
      for (auto u : v.vertices())
        if (!g.on_feature[u.idx()]) edge_max[v.idx()] = std::max(edge_max[v.idx()], edge_max[u.idx()]);
  std::vector<double> median(mesh.n_vertices(), 0.0), ring;
  for (auto v : mesh.vertices()) {
    if (v.deleted()) continue;
    ring.assign(1, edge_max[v.idx()]);
    for (auto u : v.vertices()) ring.push_back(edge_max[u.idx()]);
    std::nth_element(ring.begin(), ring.begin() + ring.size() / 2, ring.end());
    median[v.idx()] = ring[ring.size() / 2];
  }
  return median;
}

// Per vertex inside a curve (two feature edges, no corner): its turning angle
// over the mean length of the two edges, the curvature of the curve.
std::vector<double> curve_curvature(const Model& model) {
  const TriMesh& mesh = model.mesh;
  std::vector<double> kappa(mesh.n_vertices(), 0.0);
  for (auto v : mesh.vertices()) {
    if (v.deleted() || model.is_corner(v)) continue;
    std::vector<Vec3> ends;
    for (auto h : v.outgoing_halfedges())
      if (is_feature(model, h.edge())) ends.push_back(mesh.point(h.to()));
    if (ends.size() != 2) continue;
    const Vec3 a = mesh.point(v) - ends[0], b = ends[1] - mesh.point(v);
    const double length = 0.5 * (a.norm() + b.norm());
    if (!(length > 0)) continue;
    const double turn =
        std::acos(std::clamp(OpenMesh::dot(unit_or(a, Vec3(0, 0, 0)), unit_or(b, Vec3(0, 0, 0))), -1.0, 1.0));
    kappa[v.idx()] = turn / length;
  }
  return kappa;
}

// Distance along the ray o + s d (d unit) to triangle (a, b, c), in
// (s_min, s_max], or infinity (Moller-Trumbore).
double ray_hit(const Vec3& o, const Vec3& d, const Vec3& a, const Vec3& b, const Vec3& c, double s_min,
               double s_max) {
  const Vec3 e1 = b - a, e2 = c - a;
  const Vec3 p = OpenMesh::cross(d, e2);
  const double det = OpenMesh::dot(e1, p);
  const double none = std::numeric_limits<double>::infinity();
  if (std::fabs(det) < 1e-300) return none;
  const Vec3 t = o - a;
  const double u = OpenMesh::dot(t, p) / det;
  if (u < 0 || u > 1) return none;
  const Vec3 q = OpenMesh::cross(t, e1);
  const double v = OpenMesh::dot(d, q) / det;
  if (v < 0 || u + v > 1) return none;
  const double s = OpenMesh::dot(e2, q) / det;
  return s > s_min && s <= s_max ? s : none;
}

// h <= t / 2 where a ray from the vertex into the material (along -normal)
// meets an opposite-facing triangle at distance t (the other side of a thin
// wall). Only walls thinner than 2 h matter, so each ray is as long as that.
void bound_by_thickness(const Model& model, const Geometry& g, double diagonal, std::vector<double>& h) {
  const TriMesh& mesh = model.mesh;
  std::vector<BoxEntry> boxes;
  boxes.reserve(mesh.n_faces());
  for (auto f : mesh.faces()) {
    if (f.deleted()) continue;
    auto h0 = f.halfedge();
    boxes.emplace_back(box_around({mesh.point(h0.from()), mesh.point(h0.to()), mesh.point(h0.next().to())}), f.idx());
  }
  const BoxTree tree(boxes.begin(), boxes.end());
  const double s_min = 1e-9 * diagonal;
  for (auto v : mesh.vertices()) {
    if (v.deleted() || mesh.is_isolated(v)) continue;
    const Vec3 o = mesh.point(v);
    const Vec3 n = g.vertex_normal[v.idx()];
    const Vec3 d = -n;
    const double reach = 2 * h[v.idx()];
    const int self = model.model_vertex(v);
    double nearest = std::numeric_limits<double>::infinity();
    auto test = [&](const BoxEntry& entry) {
      const FaceHandle f(entry.second);
      if (OpenMesh::dot(g.face_normal[f.idx()], n) >= 0) return;  // not the other side of a wall
      auto h0 = mesh.halfedge_handle(f);
      const VertexHandle a = mesh.from_vertex_handle(h0), b = mesh.to_vertex_handle(h0),
                         c = mesh.to_vertex_handle(mesh.next_halfedge_handle(h0));
      for (VertexHandle x : {a, b, c})
        if (model.model_vertex(x) == self) return;  // the vertex's own faces, on any sheet
      nearest = std::min(nearest, ray_hit(o, d, mesh.point(a), mesh.point(b), mesh.point(c), s_min,
                                          std::min(reach, nearest)));
    };
    tree.query(bgi::intersects(box_around({o, o + reach * d})), boost::make_function_output_iterator(test));
    if (nearest < reach) h[v.idx()] = std::min(h[v.idx()], 0.5 * nearest);
  }
}

// h <= L / 2 on every vertex of a curve of length L.
void bound_by_curve_length(const Model& model, std::vector<double>& h) {
  const TriMesh& mesh = model.mesh;
  std::vector<double> bound(model.num_model_vertices, std::numeric_limits<double>::infinity());
  std::vector<Vec3> position(model.num_model_vertices, Vec3(0, 0, 0));
  for (auto v : mesh.vertices())
    if (!v.deleted()) position.at(model.model_vertex(v)) = mesh.point(v);
  for (const Curve& curve : model.curves) {
    double length = 0;
    for (std::size_t i = 0; i + 1 < curve.vertices.size(); ++i)
      length += (position.at(curve.vertices[i + 1]) - position.at(curve.vertices[i])).norm();
    for (int m : curve.vertices) bound.at(m) = std::min(bound.at(m), 0.5 * length);
  }
  for (auto v : mesh.vertices())
    if (!v.deleted()) h[v.idx()] = std::min(h[v.idx()], bound[model.model_vertex(v)]);
}

// Grading: the largest field below h with h_j <= h_i + (g - 1) d_ij on every
// mesh edge (copies of a vertex are joined at distance 0): Dijkstra from the
// smallest sizes, each vertex settled once.
void grade(const Model& model, double gradation, std::vector<double>& h) {
  const TriMesh& mesh = model.mesh;
  const double slope = gradation - 1;
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  for (auto v : mesh.vertices())
    if (!v.deleted()) queue.emplace(h[v.idx()], v.idx());
  std::vector<char> settled(mesh.n_vertices(), 0);
  auto relax = [&](VertexHandle u, double candidate) {
    if (candidate < h[u.idx()]) {
      h[u.idx()] = candidate;
      queue.emplace(candidate, u.idx());
    }
  };
  while (!queue.empty()) {
    // Not a structured binding: the copy lambda below captures size, which
    // C++17 allows for plain variables only (clang enforces it).
    const double size = queue.top().first;
    const int index = queue.top().second;
    queue.pop();
    if (settled[index] || size > h[index]) continue;
    settled[index] = 1;
    const VertexHandle v(index);
    for (auto u : mesh.vv_range(v)) relax(u, size + slope * (mesh.point(u) - mesh.point(v)).norm());
    model.for_each_copy(v, [&](VertexHandle c) { relax(c, size); });
  }
}

}  // namespace

SizeField::SizeField(const Model& model, std::vector<double> sizes) : size_(std::move(sizes)) {
  const TriMesh& mesh = model.mesh;
  if (size_.size() != mesh.n_vertices()) throw MeshingError("size field: one size per vertex expected");
  corners_.assign(mesh.n_faces(), {0, 0, 0});
  for (auto f : mesh.faces()) {
    if (f.deleted()) continue;
    int k = 0;
    for (auto v : f.vertices()) corners_[f.idx()][k++] = v.idx();
  }
  min_ = std::numeric_limits<double>::infinity(), max_ = 0;
  for (auto v : mesh.vertices())
    if (!v.deleted() && !mesh.is_isolated(v)) min_ = std::min(min_, size_[v.idx()]), max_ = std::max(max_, size_[v.idx()]);
  if (max_ == 0) min_ = 0;
}

SizeField compute_size_field(const Model& model, const SizeOptions& options) {
  const TriMesh& mesh = model.mesh;
  if (mesh.n_faces() == 0) throw InputError("size field: the model has no face");
  check_options(model, options);
  const Geometry g = field_geometry::geometry_of(model);
  const double diagonal = bbox_diagonal(mesh);
  const double uniform = options.prescribed.empty() ? uniform_size(model, options, g) : 0.0;
  if (options.prescribed.empty() && !(uniform > 0)) throw InputError("size field: the requested size is zero");

  std::vector<double> h(mesh.n_vertices(), uniform);
  if (!options.prescribed.empty())
    for (auto v : mesh.vertices()) h[v.idx()] = options.prescribed[model.model_vertex(v)];
  if (options.curvature) {
    const std::vector<double> surface = surface_curvature(model, g), curve = curve_curvature(model);
    const double per_turn = 2 * M_PI / options.points_per_turn;
    for (auto v : mesh.vertices()) {
      const double kappa = std::max(surface[v.idx()], curve[v.idx()]);
      if (kappa > 0) h[v.idx()] = std::min(h[v.idx()], per_turn / kappa);
    }
  }
  if (options.small_features) {
    bound_by_thickness(model, g, diagonal, h);
    bound_by_curve_length(model, h);
  }
  // Copies of a model vertex take the smallest of their sizes.
  for (auto v : mesh.vertices()) {
    double smallest = h[v.idx()];
    model.for_each_copy(v, [&](VertexHandle c) { smallest = std::min(smallest, h[c.idx()]); });
    h[v.idx()] = smallest;
  }
  if (options.gradation > 0) grade(model, options.gradation, h);
  for (double& x : h) {
    if (options.size_min > 0) x = std::max(x, options.size_min);
    if (options.size_max > 0) x = std::min(x, options.size_max);
  }
  return SizeField(model, std::move(h));
}

int curve_segments(double length, double h) {
  if (!(h > 0) || !(length > 0)) return 2;
  const double n = std::round(length / h);
  return n < 2 ? 2 : static_cast<int>(std::min(n, 1e9));
}

std::vector<double> parse_sizes(const std::vector<std::string>& lines, const Model& model, const std::string& name) {
  std::vector<double> sizes(model.num_model_vertices, 0.0);
  std::size_t next = 0;  // vertex of the next plain number
  bool records = false;
  for (std::size_t n = 0; n < lines.size(); ++n) {
    const std::string where = name + ": line " + std::to_string(n + 1);
    const std::vector<std::string> w = record_syntax::words(lines[n].substr(0, lines[n].find('#')));
    if (w.empty()) continue;
    std::size_t vertex = 0;
    double value = 0;
    if (w[0] == "size") {
      if (w.size() != 3) throw InputError(where + ": a size record is 'size V H'");
      const double id = record_syntax::number(w[1], where);
      if (id < 0 || id != std::floor(id) || id >= sizes.size()) throw InputError(where + ": no vertex " + w[1]);
      vertex = static_cast<std::size_t>(id);
      value = record_syntax::number(w[2], where);
      records = true;
    } else if (w.size() == 1 && !std::isalpha(static_cast<unsigned char>(w[0][0]))) {
      if (records) throw InputError(where + ": plain sizes mixed with size records");
      if (next >= sizes.size()) throw InputError(where + ": more sizes than the " + std::to_string(sizes.size()) + " vertices");
      vertex = next++;
      value = record_syntax::number(w[0], where);
    } else {
      continue;  // another record of the sidecar
    }
    if (!(value > 0)) throw InputError(where + ": the size must be positive");
    if (sizes[vertex] > 0) throw InputError(where + ": vertex " + std::to_string(vertex) + " has two sizes");
    sizes[vertex] = value;
  }
  for (std::size_t v = 0; v < sizes.size(); ++v)
    if (!(sizes[v] > 0)) throw InputError(name + ": no size for vertex " + std::to_string(v));
  return sizes;
}

std::vector<double> read_size_file(const std::string& path, const Model& model) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the size file");
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return parse_sizes(lines, model, path);
}

}  // namespace lq

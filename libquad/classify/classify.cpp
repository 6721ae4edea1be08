#include "classify/classify.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "core/error.hpp"

namespace lq {
namespace {

constexpr int kNone = Model::kNone;

// Compressed rows: row r is values[offsets[r] .. offsets[r + 1]).
struct Rows {
  std::vector<int> offsets{0}, values;
  int size(int r) const { return offsets[r + 1] - offsets[r]; }
  const int* begin(int r) const { return values.data() + offsets[r]; }
  const int* end(int r) const { return values.data() + offsets[r + 1]; }
  int operator()(int r, int i) const { return values[offsets[r] + i]; }
};

// One model edge per pair of model vertices joined by a mesh edge. Where
// sheets meet, several mesh edges (one per sheet side) map to the same one.
struct ModelEdges {
  std::vector<int> of_mesh_edge;         // per mesh edge: model edge id, kNone when deleted
  std::vector<std::array<int, 2>> ends;  // model vertices, ascending
  std::vector<int> num_faces;            // incident faces over all sheets
  std::vector<int> num_copies;           // mesh edges over all sheets
  int size() const { return static_cast<int>(ends.size()); }
  bool is_open_boundary(int e) const { return num_faces[e] == 1; }
  bool is_nonmanifold(int e) const { return num_faces[e] >= 3; }
  // Sheets meet here: an edge on a sheet boundary that is not an open boundary.
  bool is_seam(int e) const { return num_copies[e] >= 2; }
};

ModelEdges model_edges(const Model& model) {
  const TriMesh& mesh = model.mesh;
  ModelEdges edges;
  edges.of_mesh_edge.assign(mesh.n_edges(), kNone);
  std::unordered_map<std::uint64_t, int> id_of_pair;
  for (auto e : mesh.edges()) {
    if (e.deleted()) continue;
    int a = model.model_vertex(e.v0()), b = model.model_vertex(e.v1());
    if (a > b) std::swap(a, b);
    if (a < 0 || b >= model.num_model_vertices)
      throw MeshingError("classify: model vertex id out of range on edge " + std::to_string(e.idx()));
    // Two vertices without copies share at most this one mesh edge: only
    // edges at copied vertices need the lookup by model vertex pair.
    int id = edges.size();
    if (model.has_copies(e.v0()) || model.has_copies(e.v1())) {
      const std::uint64_t key = (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
      id = id_of_pair.emplace(key, id).first->second;
    }
    if (id == edges.size()) {
      edges.ends.push_back({a, b});
      edges.num_faces.push_back(0);
      edges.num_copies.push_back(0);
    }
    edges.of_mesh_edge[e.idx()] = id;
    edges.num_faces[id] += !e.h0().is_boundary() + !e.h1().is_boundary();
    ++edges.num_copies[id];
  }
  return edges;
}

// Per model edge: the distinct surface ids of its faces, ascending.
Rows edge_surfaces(const Model& model, const ModelEdges& edges, const std::vector<int>& face_surface) {
  Rows all;
  all.offsets.assign(edges.size() + 1, 0);
  for (int e = 0; e < edges.size(); ++e) all.offsets[e + 1] = all.offsets[e] + edges.num_faces[e];
  all.values.resize(all.offsets.back());
  std::vector<int> fill(all.offsets.begin(), all.offsets.end() - 1);
  for (auto h : model.mesh.halfedges())
    if (!h.deleted() && !h.is_boundary())
      all.values[fill[edges.of_mesh_edge[h.edge().idx()]]++] = face_surface[h.face().idx()];

  Rows distinct;
  distinct.offsets.reserve(edges.size() + 1);
  distinct.values.reserve(all.values.size());
  for (int e = 0; e < edges.size(); ++e) {
    std::vector<int>::iterator first = all.values.begin() + all.offsets[e];
    std::vector<int>::iterator last = all.values.begin() + all.offsets[e + 1];
    std::sort(first, last);
    distinct.values.insert(distinct.values.end(), first, std::unique(first, last));
    distinct.offsets.push_back(static_cast<int>(distinct.values.size()));
  }
  return distinct;
}

bool same_row(const Rows& rows, int a, int b) {
  return std::equal(rows.begin(a), rows.end(a), rows.begin(b), rows.end(b));
}

// Per model vertex: the ids of the selected model edges that end there.
Rows incident_edges(int num_vertices, const ModelEdges& edges, const std::vector<char>& selected) {
  Rows rows;
  rows.offsets.assign(num_vertices + 1, 0);
  for (int e = 0; e < edges.size(); ++e)
    if (selected[e])
      for (int v : edges.ends[e]) ++rows.offsets[v + 1];
  for (int v = 0; v < num_vertices; ++v) rows.offsets[v + 1] += rows.offsets[v];
  rows.values.resize(rows.offsets.back());
  std::vector<int> fill(rows.offsets.begin(), rows.offsets.end() - 1);
  for (int e = 0; e < edges.size(); ++e)
    if (selected[e])
      for (int v : edges.ends[e]) rows.values[fill[v]++] = e;
  return rows;
}

int other_end(const ModelEdges& edges, int e, int v) { return edges.ends[e][0] == v ? edges.ends[e][1] : edges.ends[e][0]; }

// Per face: its normal scaled by twice its area (zero when degenerate).
std::vector<Vec3> face_normals(const TriMesh& mesh) {
  std::vector<Vec3> normals(mesh.n_faces(), Vec3(0, 0, 0));
  for (auto f : mesh.faces()) {
    if (f.deleted()) continue;
    const HalfedgeHandle h = mesh.halfedge_handle(f);
    const Vec3& a = mesh.point(mesh.from_vertex_handle(h));
    const Vec3& b = mesh.point(mesh.to_vertex_handle(h));
    const Vec3& c = mesh.point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h)));
    normals[f.idx()] = (b - a) % (c - a);
  }
  return normals;
}

// True when the angle between the normals of the two faces of an interior
// mesh edge exceeds the threshold; degenerate faces never make a feature.
bool is_sharp(const TriMesh& mesh, const std::vector<Vec3>& normals, EdgeHandle e, double cos_threshold) {
  const Vec3& n0 = normals[mesh.face_handle(mesh.halfedge_handle(e, 0)).idx()];
  const Vec3& n1 = normals[mesh.face_handle(mesh.halfedge_handle(e, 1)).idx()];
  const double scale = n0.norm() * n1.norm();
  return scale > 0 && (n0 | n1) < cos_threshold * scale;
}

// Whether v (off every feature, so its fan is closed) is the tip of a cone:
// its angle defect above min_defect (radians) and v farther than min_height
// from the plane through the centroid of its link, normal to its fan. Such a
// tip stands out of any fan of points around it, so it must stay a vertex.
bool is_cone_tip(const TriMesh& mesh, const std::vector<Vec3>& normals, VertexHandle v, double min_defect,
                 double min_height) {
  const Vec3& tip = mesh.point(v);
  double angle_sum = 0;
  Vec3 normal(0, 0, 0), centroid(0, 0, 0);
  int valence = 0;
  for (auto h : mesh.voh_range(v)) {
    if (h.is_boundary()) return false;
    const Vec3 a = mesh.point(h.to()) - tip, b = mesh.point(h.next().to()) - tip;
    angle_sum += std::atan2((a % b).norm(), a | b);  // 0 for a zero-length edge: no angle
    normal += normals[h.face().idx()];
    centroid += mesh.point(h.to());
    ++valence;
  }
  if (valence < 3 || 2 * M_PI - angle_sum <= min_defect) return false;
  const double area2 = normal.norm();
  return area2 > 0 && std::abs((tip - centroid / valence) | normal) > min_height * area2;
}

// Input tags renumbered 0..n-1 in ascending tag order (names follow); false,
// leaving the outputs alone, when some face has no tag.
bool input_surfaces(const Model& model, std::vector<int>& face_surface, std::vector<std::string>& names,
                    int& num_surfaces) {
  std::vector<int> tags;
  for (auto f : model.mesh.faces()) {
    if (f.deleted()) continue;
    if (model.surface(f) < 0) return false;
    tags.push_back(model.surface(f));
  }
  if (tags.empty()) return false;
  std::sort(tags.begin(), tags.end());
  tags.erase(std::unique(tags.begin(), tags.end()), tags.end());
  for (auto f : model.mesh.faces())
    if (!f.deleted())
      face_surface[f.idx()] = static_cast<int>(std::lower_bound(tags.begin(), tags.end(), model.surface(f)) - tags.begin());
  names.clear();
  if (!model.surface_names.empty()) {
    for (int tag : tags)
      names.push_back(tag < static_cast<int>(model.surface_names.size()) ? model.surface_names[tag] : std::string());
  }
  num_surfaces = static_cast<int>(tags.size());
  return true;
}

// Creases that separate no two surfaces and are not clearly sharp are the
// facets of a coarsely sampled curved region (a scan's bumps, spot's horns,
// the sides of t13's coarse cylinders), not edges of the shape: a curve there
// only pins the quads to an arbitrary line. Each chain of such edges (edges
// joined at their vertices) is dropped when its length-weighted mean dihedral
// angle is below min_angle. crease_angle: per model edge, its dihedral angle
// in degrees when it is a crease found by the angle alone, else negative.
void drop_soft_inner_creases(const ModelEdges& edges, const Rows& surfaces_of, const std::vector<double>& crease_angle,
                             const std::vector<double>& length, double min_angle, int num_vertices,
                             std::vector<char>& feature) {
  std::vector<char> dangling(edges.size(), 0);
  for (int e = 0; e < edges.size(); ++e) dangling[e] = feature[e] && crease_angle[e] >= 0 && surfaces_of.size(e) == 1;
  const Rows incident = incident_edges(num_vertices, edges, dangling);
  std::vector<char> seen(edges.size(), 0);
  std::vector<int> chain;
  for (int start = 0; start < edges.size(); ++start) {
    if (!dangling[start] || seen[start]) continue;
    chain.assign(1, start);
    seen[start] = 1;
    double angle_length = 0, total_length = 0;
    for (std::size_t i = 0; i < chain.size(); ++i) {
      const int e = chain[i];
      angle_length += crease_angle[e] * length[e];
      total_length += length[e];
      for (int v : edges.ends[e])
        for (const int* f = incident.begin(v); f != incident.end(v); ++f)
          if (!seen[*f]) seen[*f] = 1, chain.push_back(*f);
    }
    if (total_length > 0 && angle_length < min_angle * total_length)
      for (int e : chain) feature[e] = 0;
  }
}

// Edge-connected regions across interior mesh edges that are not features,
// numbered in order of their lowest face index.
int flood_fill_surfaces(const Model& model, const ModelEdges& edges, const std::vector<char>& feature,
                        std::vector<int>& face_surface) {
  const TriMesh& mesh = model.mesh;
  int num_surfaces = 0;
  std::vector<FaceHandle> stack;
  for (auto seed : mesh.faces()) {
    if (seed.deleted() || face_surface[seed.idx()] != kNone) continue;
    face_surface[seed.idx()] = num_surfaces;
    stack.assign(1, seed);
    while (!stack.empty()) {
      const FaceHandle f = stack.back();
      stack.pop_back();
      for (auto h : mesh.fh_range(f)) {
        const auto opposite = h.opp();
        if (opposite.is_boundary() || feature[edges.of_mesh_edge[h.edge().idx()]]) continue;
        const FaceHandle g = opposite.face();
        if (face_surface[g.idx()] != kNone) continue;
        face_surface[g.idx()] = num_surfaces;
        stack.push_back(g);
      }
    }
    ++num_surfaces;
  }
  return num_surfaces;
}

// Number of independent cycles E - V + C of the open-boundary edge graph: one
// per boundary loop, also where two loops touch at a vertex.
int count_boundary_loops(int num_vertices, const ModelEdges& edges) {
  std::vector<char> open(edges.size(), 0);
  int num_edges = 0;
  for (int e = 0; e < edges.size(); ++e) num_edges += open[e] = edges.is_open_boundary(e);
  const Rows incident = incident_edges(num_vertices, edges, open);
  std::vector<char> seen(num_vertices, 0);
  std::vector<int> stack;
  int num_loop_vertices = 0, num_components = 0;
  for (int seed = 0; seed < num_vertices; ++seed) {
    if (seen[seed] || incident.size(seed) == 0) continue;
    ++num_components;
    seen[seed] = 1;
    stack.assign(1, seed);
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      ++num_loop_vertices;
      for (const int* e = incident.begin(v); e != incident.end(v); ++e) {
        const int w = other_end(edges, *e, v);
        if (!seen[w]) {
          seen[w] = 1;
          stack.push_back(w);
        }
      }
    }
  }
  return num_edges - num_loop_vertices + num_components;
}

}  // namespace

ClassifyReport classify(Model& model, const ClassifyOptions& options) {
  TriMesh& mesh = model.mesh;
  const int num_vertices = model.num_model_vertices;
  const ModelEdges edges = model_edges(model);
  ClassifyReport report;

  // Per model vertex: one copy and its position.
  std::vector<VertexHandle> copy(num_vertices);
  for (auto v : mesh.vertices()) {
    if (v.deleted()) continue;
    const int m = model.model_vertex(v);
    if (m < 0 || m >= num_vertices)
      throw MeshingError("classify: model vertex id out of range at vertex " + std::to_string(v.idx()));
    if (!copy[m].is_valid()) copy[m] = v;
  }

  // Features that do not depend on the surfaces: user lines, open boundaries,
  // seams where sheets meet (which includes every non-manifold edge).
  std::vector<int> input_curve(edges.size(), kNone);
  for (auto e : mesh.edges())
    if (!e.deleted() && model.is_curve(e)) input_curve[edges.of_mesh_edge[e.idx()]] = model.curve(e);
  std::vector<char> feature(edges.size(), 0);
  bool has_input_curves = false;
  for (int e = 0; e < edges.size(); ++e) has_input_curves |= feature[e] = input_curve[e] != kNone;
  for (int e = 0; e < edges.size(); ++e) {
    if (edges.is_open_boundary(e) || edges.is_seam(e)) feature[e] = 1;
    report.nonmanifold_edges += edges.is_nonmanifold(e);
  }

  std::vector<int> face_surface(mesh.n_faces(), kNone);
  std::vector<std::string> names;
  int num_surfaces = 0;
  report.input_surfaces =
      options.use_input_surfaces && input_surfaces(model, face_surface, names, num_surfaces);
  // Tags with curves (CAD) give the creases; tags without any say nothing about them.
  const std::vector<Vec3> normals = face_normals(mesh);
  const bool detect = !report.input_surfaces || options.detect_angle_features_in_tagged_surfaces || !has_input_curves;
  // The angles and lengths of the creases found by the angle alone, only
  // when soft inner creases are to be dropped.
  const bool drop_soft = detect && options.inner_crease_angle > options.angle;
  std::vector<double> crease_angle(drop_soft ? edges.size() : 0, -1.0), length(crease_angle.size(), 0.0);
  if (detect) {
    const double cos_angle = std::cos(options.angle * M_PI / 180.0);
    for (auto e : mesh.edges()) {
      if (e.deleted() || mesh.is_boundary(e) || !is_sharp(mesh, normals, e, cos_angle)) continue;
      const int id = edges.of_mesh_edge[e.idx()];
      if (drop_soft && !feature[id]) {
        const Vec3& n0 = normals[e.h0().face().idx()];
        const Vec3& n1 = normals[e.h1().face().idx()];
        crease_angle[id] = std::atan2((n0 % n1).norm(), n0 | n1) * 180.0 / M_PI;
        length[id] = mesh.calc_edge_length(e);
      }
      feature[id] = 1;
    }
  }
  if (!report.input_surfaces) {
    num_surfaces = flood_fill_surfaces(model, edges, feature, face_surface);
    names.clear();
  } else if (detect) {
    // Creases split the tags as they split untagged meshes: a surface is a
    // region of one tag bounded by features, named after its tag.
    const Rows tags_of = edge_surfaces(model, edges, face_surface);
    for (int e = 0; e < edges.size(); ++e)
      if (tags_of.size(e) > 1) feature[e] = 1;
    const std::vector<int> tag = face_surface;
    std::fill(face_surface.begin(), face_surface.end(), kNone);
    num_surfaces = flood_fill_surfaces(model, edges, feature, face_surface);
    if (!names.empty()) {
      std::vector<std::string> region_names(num_surfaces);
      for (auto f : mesh.faces())
        if (!f.deleted()) region_names[face_surface[f.idx()]] = names[tag[f.idx()]];
      names = std::move(region_names);
    }
  }
  // Surface boundaries; after a flood fill only seams can separate surfaces, and they already are features.
  const Rows surfaces_of = edge_surfaces(model, edges, face_surface);
  if (drop_soft)
    drop_soft_inner_creases(edges, surfaces_of, crease_angle, length, options.inner_crease_angle, num_vertices, feature);
  for (int e = 0; e < edges.size(); ++e)
    if (surfaces_of.size(e) > 1) feature[e] = 1;

  // Corners: input corners, feature degree other than 2, a change of the
  // surfaces a curve separates or of the input curve id, a sharp turn, cone
  // tips off every curve, and points where sheets touch without a curve.
  const Rows incident = incident_edges(num_vertices, edges, feature);
  std::vector<char> corner(num_vertices, 0);
  for (auto v : mesh.vertices())
    if (!v.deleted() && model.is_corner(v)) corner[model.model_vertex(v)] = 1;
  const double cos_corner = std::cos(options.corner_angle * M_PI / 180.0);
  const double cone_defect = options.cone_defect * M_PI / 180.0;
  const double cone_height = options.cone_height_rel * bbox_diagonal(mesh);
  for (int v = 0; v < num_vertices; ++v) {
    const int degree = incident.size(v);
    if (degree == 0) {
      // Off every feature a model vertex has one copy (sheets meet only at features).
      if (!corner[v] && copy[v].is_valid() && !model.has_copies(copy[v]) &&
          is_cone_tip(mesh, normals, copy[v], cone_defect, cone_height)) {
        corner[v] = 1;
        ++report.cone_corners;
      }
      continue;
    }
    if (degree != 2) {
      corner[v] = 1;
      continue;
    }
    const int e0 = incident(v, 0), e1 = incident(v, 1);
    if (!same_row(surfaces_of, e0, e1) || input_curve[e0] != input_curve[e1]) {
      corner[v] = 1;
      continue;
    }
    const Vec3 in = mesh.point(copy[v]) - mesh.point(copy[other_end(edges, e0, v)]);
    const Vec3 out = mesh.point(copy[other_end(edges, e1, v)]) - mesh.point(copy[v]);
    const double scale = in.norm() * out.norm();
    if (scale > 0 && (in | out) < cos_corner * scale) corner[v] = 1;
  }
  std::vector<char> on_feature(mesh.n_vertices(), 0);
  for (auto e : mesh.edges())
    if (!e.deleted() && feature[edges.of_mesh_edge[e.idx()]]) on_feature[e.v0().idx()] = on_feature[e.v1().idx()] = 1;
  for (auto v : mesh.vertices())
    if (!v.deleted() && model.has_copies(v) && !on_feature[v.idx()]) corner[model.model_vertex(v)] = 1;

  // Curves: walk from every corner along each unvisited feature edge until the
  // next corner; what is left are closed loops without corners. Non-corner
  // vertices have exactly two feature edges, so every walk is a simple chain.
  std::vector<int> curve_of(edges.size(), kNone);
  int num_curves = 0;
  auto walk = [&](int start, int first_edge) {
    int v = start, e = first_edge;
    for (int step = 0; step < edges.size(); ++step) {
      curve_of[e] = num_curves;
      v = other_end(edges, e, v);
      if (corner[v]) break;
      const int next = incident(v, 0) == e ? incident(v, 1) : incident(v, 0);
      if (curve_of[next] != kNone) break;  // back at the start of a loop
      e = next;
    }
    ++num_curves;
  };
  for (int v = 0; v < num_vertices; ++v)
    if (corner[v])
      for (const int* e = incident.begin(v); e != incident.end(v); ++e)
        if (curve_of[*e] == kNone) walk(v, *e);
  const int chains = num_curves;
  for (int v = 0; v < num_vertices; ++v)
    for (const int* e = incident.begin(v); e != incident.end(v); ++e)
      if (curve_of[*e] == kNone) walk(v, *e);

  // Write the properties on every sheet's copy.
  for (auto f : mesh.faces())
    if (!f.deleted()) mesh.property(model.f_surface, f) = face_surface[f.idx()];
  for (auto e : mesh.edges())
    if (!e.deleted()) mesh.property(model.e_curve, e) = curve_of[edges.of_mesh_edge[e.idx()]];
  for (auto v : mesh.vertices()) mesh.property(model.v_corner, v) = kNone;
  int num_corners = 0;
  for (int v = 0; v < num_vertices; ++v)
    if (corner[v]) model.set_corner(copy[v], num_corners++);
  model.num_surfaces = num_surfaces;
  model.surface_names = std::move(names);
  model.classified = true;
  update_curves(model);

  report.surfaces = num_surfaces;
  report.curves = num_curves;
  report.corners = num_corners;
  report.loops = num_curves - chains;
  for (int e = 0; e < edges.size(); ++e) report.feature_edges += feature[e];
  report.boundary_loops = count_boundary_loops(num_vertices, edges);
  return report;
}

}  // namespace lq

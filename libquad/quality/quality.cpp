#include "quality/quality.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace lq {
namespace {

// Newell's normal of a polygon face (unnormalised; zero for a degenerate face).
Vec3 face_normal(const PolyMesh& mesh, FaceHandle f) {
  Vec3 n(0, 0, 0);
  for (auto h : mesh.fh_range(f)) {
    const Vec3& p = mesh.point(mesh.from_vertex_handle(h));
    const Vec3& q = mesh.point(mesh.to_vertex_handle(h));
    n += OpenMesh::cross(p, q);
  }
  return n;
}

double angle_between(const Vec3& u, const Vec3& w) {
  return std::atan2(OpenMesh::cross(u, w).norm(), OpenMesh::dot(u, w));
}

// Decides which edges cut the fans of faces around a vertex (see QualityReport).
class FanCuts {
 public:
  FanCuts(const QuadModel& model, double feature_angle) : model_(model) {
    const PolyMesh& mesh = model.mesh;
    if (feature_angle >= 180) return;
    cos_feature_ = std::cos(feature_angle * M_PI / 180);
    normals_.resize(mesh.n_faces());
    for (auto f : mesh.faces()) normals_[f.idx()] = face_normal(mesh, f).normalize_cond();
  }
  bool cuts(HalfedgeHandle h) const {
    const PolyMesh& mesh = model_.mesh;
    if (cuts_model(h)) return true;
    const FaceHandle f = mesh.face_handle(h), g = mesh.opposite_face_handle(h);
    return !normals_.empty() && OpenMesh::dot(normals_[f.idx()], normals_[g.idx()]) < cos_feature_;
  }
  // A cut that every mesh of the model has: a boundary, a curve, a surface change.
  bool cuts_model(HalfedgeHandle h) const {
    const PolyMesh& mesh = model_.mesh;
    const EdgeHandle e = mesh.edge_handle(h);
    if (mesh.is_boundary(e) || model_.is_curve(e)) return true;
    return model_.surface(mesh.face_handle(h)) != model_.surface(mesh.opposite_face_handle(h));
  }

 private:
  const QuadModel& model_;
  std::vector<Vec3> normals_;  // unit face normals; empty when feature_angle is off
  double cos_feature_ = -1;
};

// Walks the outgoing halfedges of v in order (h -> opposite(prev(h))), starting
// at a cut, and closes a fan at every cut.
VertexValence judge_vertex(const PolyMesh& mesh, VertexHandle v, const FanCuts& cuts) {
  VertexValence result;
  result.valence = static_cast<int>(mesh.valence(v));
  HalfedgeHandle start;
  for (auto h : mesh.voh_range(v))
    if (cuts.cuts(h)) { start = h; break; }
  if (!start.is_valid()) {
    result.regular = result.valence == 4;
    return result;
  }

  result.interior = false;
  int fan_faces = 0;
  double fan_angle = 0;
  HalfedgeHandle fan_start = start;
  auto close_fan = [&](HalfedgeHandle end) {
    if (fan_faces > 0 && fan_faces != std::max(1, static_cast<int>(std::lround(fan_angle / (M_PI / 2)))))
      result.regular = false;
    if (fan_faces > 0 && cuts.cuts_model(fan_start) && cuts.cuts_model(end))
      result.min_fan_angle = std::min(result.min_fan_angle, fan_angle * 180 / M_PI);
    fan_faces = 0;
    fan_angle = 0;
    fan_start = end;
  };
  const Vec3& p = mesh.point(v);
  HalfedgeHandle h = start;
  for (int step = 0; step < result.valence; ++step) {
    if (step > 0 && cuts.cuts(h)) close_fan(h);
    if (!mesh.is_boundary(h)) {
      const HalfedgeHandle in = mesh.prev_halfedge_handle(h);
      fan_angle += angle_between(mesh.point(mesh.to_vertex_handle(h)) - p,
                                 mesh.point(mesh.from_vertex_handle(in)) - p);
      ++fan_faces;
    }
    h = mesh.opposite_halfedge_handle(mesh.prev_halfedge_handle(h));
  }
  close_fan(start);
  return result;
}

void measure_valence(const QuadModel& model, double feature_angle, QualityReport& report) {
  const PolyMesh& mesh = model.mesh;
  const std::vector<VertexValence> valences = vertex_valences(model, feature_angle);
  for (auto v : mesh.vertices()) {
    if (mesh.status(v).deleted() || mesh.is_isolated(v)) continue;
    const VertexValence& r = valences[v.idx()];
    if (r.interior) {
      ++report.valence_interior[r.valence];
      report.irregular_interior += !r.regular;
    } else {
      ++report.valence_boundary[r.valence];
      report.irregular_boundary += !r.regular;
      // infinite without a fan between model cuts
      if (std::isfinite(r.min_fan_angle) && !(report.min_fan_angle <= r.min_fan_angle))
        report.min_fan_angle = r.min_fan_angle;
    }
  }
}

void measure_faces(const PolyMesh& mesh, QualityReport& report) {
  std::vector<double> sj;
  for (auto f : mesh.faces()) {
    if (mesh.status(f).deleted()) continue;
    const int size = static_cast<int>(mesh.valence(f));
    ++report.faces;
    ++report.faces_by_size[size];
    if (size != 4) continue;
    sj.push_back(scaled_jacobian(mesh, f));
    report.inverted += sj.back() <= 0;
  }
  report.quads = static_cast<int>(sj.size());
  report.non_quads = report.faces - report.quads;
  if (sj.empty()) return;
  double sum = 0;
  for (double s : sj) sum += s;
  report.sj_mean = sum / sj.size();
  report.sj_min = *std::min_element(sj.begin(), sj.end());
  const std::size_t rank = std::max<std::size_t>(1, (sj.size() + 99) / 100);
  std::nth_element(sj.begin(), sj.begin() + (rank - 1), sj.end());
  report.sj_p01 = sj[rank - 1];
}

std::string json_histogram(const std::map<int, int>& histogram) {
  std::ostringstream out;
  out << '{';
  for (auto it = histogram.begin(); it != histogram.end(); ++it)
    out << (it == histogram.begin() ? "" : ", ") << '"' << it->first << "\": " << it->second;
  out << '}';
  return out.str();
}

std::string fixed(double x, int digits = 4) {
  if (!std::isfinite(x)) return "-";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, x);
  return buffer;
}

std::string text_histogram(const std::map<int, int>& counts) {
  std::string text;
  for (const auto& [key, count] : counts)
    text += (text.empty() ? "" : "  ") + std::to_string(key) + ":" + std::to_string(count);
  return text.empty() ? "-" : text;
}

}  // namespace

std::vector<VertexValence> vertex_valences(const QuadModel& model, double feature_angle) {
  const PolyMesh& mesh = model.mesh;
  const FanCuts cuts(model, feature_angle);
  std::vector<VertexValence> valences(mesh.n_vertices());
  for (auto v : mesh.vertices())
    if (!mesh.status(v).deleted() && !mesh.is_isolated(v)) valences[v.idx()] = judge_vertex(mesh, v, cuts);
  return valences;
}

double scaled_jacobian(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const Vec3 edges[4] = {b - a, c - b, d - c, a - d};
  const Vec3 normal = OpenMesh::cross((b - a) + (c - d), (c - b) + (d - a));
  const double normal_length = normal.norm();
  if (!(normal_length > 0)) return 0;
  double result = 1;
  for (int k = 0; k < 4; ++k) {
    const Vec3& before = edges[(k + 3) % 4];
    const Vec3& after = edges[k];
    const double lengths = before.norm() * after.norm();
    if (!(lengths > 0)) return 0;
    const double corner = OpenMesh::dot(OpenMesh::cross(before, after), normal) / (normal_length * lengths);
    result = std::min(result, corner);
  }
  return std::max(result, -1.0);
}

double scaled_jacobian(const PolyMesh& mesh, FaceHandle f) {
  if (mesh.valence(f) != 4) return std::numeric_limits<double>::quiet_NaN();
  Vec3 p[4];
  int i = 0;
  for (auto v : mesh.fv_range(f)) p[i++] = mesh.point(v);
  return scaled_jacobian(p[0], p[1], p[2], p[3]);
}

QualityReport measure_quality(const QuadModel& model, const QualityOptions& options) {
  QualityReport report;
  report.vertices = model.num_model_vertices;
  measure_faces(model.mesh, report);
  measure_valence(model, options.feature_angle, report);
  report.nonmanifold_edges = count_nonmanifold_edges(model);
  report.surfaces = surface_topology(model);
  return report;
}

QualityReport measure_quality(const QuadModel& model, const Model& reference, const QualityOptions& options) {
  QualityReport report = measure_quality(model, options);
  const TriangleTree quads(model.mesh), input(reference.mesh);
  report.hausdorff = hausdorff_distance(quads, input, options.hausdorff).value();
  report.hausdorff_rel = input.bbox_diagonal() > 0 ? report.hausdorff / input.bbox_diagonal()
                                                   : QualityReport::kUndefined;
  return report;
}

std::string json_number(double x, int digits) {
  if (!std::isfinite(x)) return "null";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, x);
  return buffer;
}

std::string quality_json_fields(const QualityReport& r) {
  std::ostringstream out;
  out << "\"sj_min\": " << json_number(r.sj_min) << ", \"sj_mean\": " << json_number(r.sj_mean)
      << ", \"sj_p01\": " << json_number(r.sj_p01) << ", \"inverted\": " << r.inverted
      << ", \"irregular_interior\": " << r.irregular_interior
      << ", \"irregular_boundary\": " << r.irregular_boundary
      << ", \"hausdorff_rel\": " << json_number(r.hausdorff_rel)
      << ", \"interior_vertices\": " << r.interior_vertices() << ", \"min_fan_angle\": " << json_number(r.min_fan_angle)
      << ", \"sj_bound\": " << json_number(r.sj_bound());
  return out.str();
}

std::string to_json(const QualityReport& r) {
  std::ostringstream out;
  out << "{\n  \"mesh\": {\"vertices\": " << r.vertices << ", \"faces\": " << r.faces << ", \"quads\": " << r.quads
      << ", \"non_quads\": " << r.non_quads << ", \"faces_by_size\": " << json_histogram(r.faces_by_size)
      << ", \"all_quad\": " << (r.all_quad() ? "true" : "false") << ", \"nonmanifold_edges\": " << r.nonmanifold_edges
      << "},\n  \"quality\": {" << quality_json_fields(r) << ", \"hausdorff\": " << json_number(r.hausdorff)
      << "},\n  \"valence\": {\"interior\": " << json_histogram(r.valence_interior)
      << ", \"boundary\": " << json_histogram(r.valence_boundary) << "},\n  \"surfaces\": [";
  for (std::size_t i = 0; i < r.surfaces.size(); ++i) {
    const SurfaceTopology& s = r.surfaces[i];
    out << (i ? ",\n    " : "\n    ") << "{\"surface\": " << s.surface << ", \"faces\": " << s.faces
        << ", \"euler\": " << s.euler() << ", \"boundary_loops\": " << s.boundary_loops << "}";
  }
  out << (r.surfaces.empty() ? "]\n}\n" : "\n  ]\n}\n");
  return out.str();
}

std::string to_table(const QualityReport& r) {
  std::ostringstream out;
  out << "vertices            " << r.vertices << "\n"
      << "faces               " << r.faces << "  (by corners " << text_histogram(r.faces_by_size) << ")\n"
      << "quads / non-quads   " << r.quads << " / " << r.non_quads << (r.all_quad() ? "  all-quad" : "") << "\n"
      << "scaled Jacobian     min " << fixed(r.sj_min) << "  mean " << fixed(r.sj_mean) << "  p01 "
      << fixed(r.sj_p01) << "  inverted " << r.inverted << "\n"
      << "valence interior    " << text_histogram(r.valence_interior) << "  (irregular " << r.irregular_interior
      << ")\n"
      << "valence boundary    " << text_histogram(r.valence_boundary) << "  (irregular " << r.irregular_boundary
      << ")\n";
  if (std::isfinite(r.min_fan_angle)) {
    // sj_min cannot exceed the sine of a fan narrower than a right angle.
    out << "narrowest fan       " << fixed(r.min_fan_angle, 1) << " degrees";
    if (r.min_fan_angle < 90) out << "  (sj_min at most " << fixed(r.sj_bound()) << ")";
    out << "\n";
  }
  out << "non-manifold edges  " << r.nonmanifold_edges << "\n";
  if (std::isfinite(r.hausdorff))
    out << "hausdorff           " << r.hausdorff << "  (relative " << fixed(r.hausdorff_rel, 6) << ")\n";
  out << "surface  faces  euler  loops\n";
  for (const SurfaceTopology& s : r.surfaces) {
    char line[64];
    std::snprintf(line, sizeof line, "%7d  %5d  %5d  %5d\n", s.surface, s.faces, s.euler(), s.boundary_loops);
    out << line;
  }
  return out.str();
}

}  // namespace lq

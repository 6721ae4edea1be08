// The "point" sidecar records (docs/FORMATS.md, "Point records").
#include <cmath>
#include <cstdlib>

#include "core/error.hpp"
#include "core/records.hpp"
#include "points/curve_edges.hpp"
#include "points/points.hpp"

namespace lq {
namespace {

// A non-negative integer below `bound`.
int index(const std::string& word, long long bound, const std::string& what, const std::string& where) {
  char* end = nullptr;
  const long long value = std::strtoll(word.c_str(), &end, 10);
  if (end == word.c_str() || *end != '\0' || value < 0 || value >= bound)
    throw InputError(where + ": no " + what + " " + word);
  return static_cast<int>(value);
}

int label(const std::string& word, const std::string& where) {
  if (word != "0" && word != "1") throw InputError(where + ": the label '" + word + "' is not 0 or 1");
  return word[0] - '0';
}

}  // namespace

std::vector<std::string> point_records(const PointSet& points, const Model& t0) {
  const TriMesh& mesh = t0.mesh;
  std::vector<std::string> records;
  records.reserve(points.points.size());
  for (const GeneratedPoint& p : points.points) {
    const std::string l = std::to_string(p.label);
    switch (p.kind) {
      case PointKind::corner:
        records.push_back("point corner " + std::to_string(t0.model_vertex(p.vertex)) + " " + l);
        break;
      case PointKind::curve: {
        const HalfedgeHandle h = mesh.halfedge_handle(p.edge, 0);
        records.push_back("point curve " + std::to_string(t0.model_vertex(mesh.from_vertex_handle(h))) + " " +
                          std::to_string(t0.model_vertex(mesh.to_vertex_handle(h))) + " " + record_syntax::format(p.t) +
                          " " + l);
        break;
      }
      case PointKind::surface:
        records.push_back("point surface " + std::to_string(p.face.idx()) + " " + record_syntax::format(p.bary[0]) + " " +
                          record_syntax::format(p.bary[1]) + " " + record_syntax::format(p.bary[2]) + " " + l + " " +
                          std::to_string(p.parent));
        break;
    }
  }
  return records;
}

PointSet points_from_records(const std::vector<std::string>& records, const Model& t0, const std::string& name) {
  const TriMesh& mesh = t0.mesh;
  const points_detail::CurveEdges edges(t0);
  PointSet set;
  for (std::size_t n = 0; n < records.size(); ++n) {
    const std::vector<std::string> w = record_syntax::words(records[n]);
    if (w.empty() || w[0] != "point") continue;
    const std::string where = name + ": line " + std::to_string(n + 1);
    if (w.size() < 2) throw InputError(where + ": a point record needs a kind (corner, curve, surface)");
    GeneratedPoint p;
    if (w[1] == "corner" || w[1] == "curve") {
      if (set.num_curve_points != static_cast<int>(set.points.size()))
        throw InputError(where + ": a " + w[1] + " point after the surface points");
      ++set.num_curve_points;
    }
    if (w[1] == "corner") {
      if (w.size() != 4) throw InputError(where + ": a corner point is 'point corner V L'");
      p.kind = PointKind::corner;
      p.vertex = edges.representative(index(w[2], t0.num_model_vertices, "vertex", where));
      if (!p.vertex.is_valid()) throw InputError(where + ": no vertex " + w[2]);
      p.position = mesh.point(p.vertex);
      p.label = label(w[3], where);
    } else if (w[1] == "curve") {
      if (w.size() != 6) throw InputError(where + ": a curve point is 'point curve A B T L'");
      p.kind = PointKind::curve;
      const int a = index(w[2], t0.num_model_vertices, "vertex", where);
      const int b = index(w[3], t0.num_model_vertices, "vertex", where);
      p.edge = edges.canonical(a, b);
      if (!p.edge.is_valid()) throw InputError(where + ": no curve edge " + w[2] + " " + w[3]);
      const double t = record_syntax::number(w[4], where);
      if (!(t > 0 && t < 1)) throw InputError(where + ": the edge parameter " + w[4] + " is not in (0, 1)");
      const HalfedgeHandle h = mesh.halfedge_handle(p.edge, 0);
      p.t = t0.model_vertex(mesh.from_vertex_handle(h)) == a ? t : 1 - t;
      const Vec3 from = mesh.point(mesh.from_vertex_handle(h)), to = mesh.point(mesh.to_vertex_handle(h));
      p.position = from + p.t * (to - from);
      p.curve = t0.curve(p.edge);
      p.label = label(w[5], where);
    } else if (w[1] == "surface") {
      if (w.size() != 8) throw InputError(where + ": a surface point is 'point surface F B0 B1 B2 L P'");
      p.kind = PointKind::surface;
      p.face = FaceHandle(index(w[2], mesh.n_faces(), "face", where));
      p.bary = Vec3(record_syntax::number(w[3], where), record_syntax::number(w[4], where), record_syntax::number(w[5], where));
      if (!(p.bary[0] >= 0 && p.bary[1] >= 0 && p.bary[2] >= 0) ||
          std::fabs(p.bary[0] + p.bary[1] + p.bary[2] - 1) > 1e-9)
        throw InputError(where + ": the barycentric coordinates are not non-negative with sum 1");
      p.position = point_on_face(mesh, p.face, p.bary);
      p.surface = t0.surface(p.face);
      p.label = label(w[6], where);
      p.parent = w[7] == "-1" ? -1 : index(w[7], static_cast<long long>(set.points.size()), "earlier point", where);
    } else {
      throw InputError(where + ": unknown point kind '" + w[1] + "'");
    }
    set.points.push_back(p);
  }
  return set;
}

std::vector<std::string> without_point_records(const std::vector<std::string>& records) {
  return record_syntax::without(records, {"point"});
}

}  // namespace lq

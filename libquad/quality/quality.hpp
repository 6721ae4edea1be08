// Quality and topology of a quad mesh (DESIGN.md, "Stats JSON" and "Quality
// bars"): scaled Jacobian, valence regularity, topology per surface,
// non-manifold edges, and the two-sided Hausdorff distance to the input T0.
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "core/model.hpp"
#include "quality/triangle_tree.hpp"

namespace lq {

// The quad scaled Jacobian as Verdict defines it: with edges L0 = b-a,
// L1 = c-b, L2 = d-c, L3 = a-d and the principal normal n (the unit cross
// product of the principal axes X1 = (b-a)+(c-d) and X2 = (c-b)+(d-a)), the
// minimum over the corners k of (L(k-1) x Lk) . n / (|L(k-1)| |Lk|).
// 1 for a rectangle, sin(angle) for a rhombus, <= 0 for an inverted quad;
// 0 when an edge or the principal normal has zero length.
double scaled_jacobian(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);
// The scaled Jacobian of a quad face of mesh; NaN for a face that is not a quad.
double scaled_jacobian(const PolyMesh& mesh, FaceHandle f);

struct HausdorffOptions {
  // Samples per side spread evenly by area (their spacing s = sqrt(area / samples));
  // every distinct vertex is a sample too, and so are points at spacing s along
  // edges longer than s.
  std::size_t samples = 200000;
};

struct HausdorffDistance {
  double a_to_b = 0;  // max over samples of A of the distance to B
  double b_to_a = 0;  // max over samples of B of the distance to A
  double value() const { return a_to_b > b_to_a ? a_to_b : b_to_a; }
};

// Two-sided Hausdorff distance, sampled: a lower bound of the exact one that
// converges to it as the spacing shrinks. Both trees must be non-empty.
HausdorffDistance hausdorff_distance(const TriangleTree& a, const TriangleTree& b,
                                     const HausdorffOptions& options = {});
template <class MeshA, class MeshB>
HausdorffDistance hausdorff_distance(const MeshA& a, const MeshB& b, const HausdorffOptions& options = {}) {
  return hausdorff_distance(TriangleTree(a), TriangleTree(b), options);
}

// Topology of the faces of one surface id: model vertices and model edges are
// counted once per surface, whatever sheets they lie on.
struct SurfaceTopology {
  int surface = 0;  // surface id (kNone = -1 for faces without one)
  int faces = 0, edges = 0, vertices = 0;
  // Boundary loops: connected components of the edges that have exactly one
  // face of this surface (two cycles touching at a vertex count once).
  int boundary_loops = 0;
  int euler() const { return vertices - edges + faces; }
};

// One entry per surface id present on the faces, in increasing id order.
template <class Mesh>
std::vector<SurfaceTopology> surface_topology(const ModelT<Mesh>& model);

// Model edges (pairs of model vertices) with three or more faces.
template <class Mesh>
int count_nonmanifold_edges(const ModelT<Mesh>& model);

struct QualityOptions {
  // An edge whose two face normals differ by more than this many degrees splits
  // a vertex's fan like a feature curve does (quad meshes read from a file have
  // lost their e:curve marks). 180 or more: only curves, surface changes and
  // open boundaries split fans.
  double feature_angle = 40.0;
  HausdorffOptions hausdorff;
};

// The valence judgement of one vertex copy, as QualityReport counts it.
struct VertexValence {
  int valence = 0;       // edges; 0 for a deleted or isolated vertex
  bool interior = true;  // no cut in its fan
  bool regular = true;
  // Degrees, the narrowest of its fans between model cuts (curves, boundaries,
  // surface changes); infinite without one.
  double min_fan_angle = std::numeric_limits<double>::infinity();
};
// One entry per vertex handle index (see QualityOptions::feature_angle).
std::vector<VertexValence> vertex_valences(const QuadModel& model, double feature_angle);

struct QualityReport {
  static constexpr double kUndefined = std::numeric_limits<double>::quiet_NaN();

  int vertices = 0;  // model vertices (copies counted once)
  int faces = 0, quads = 0, non_quads = 0;
  std::map<int, int> faces_by_size;  // corners -> faces
  bool all_quad() const { return faces > 0 && quads == faces; }

  // Scaled Jacobian over the quads; undefined (NaN) without quads.
  double sj_min = kUndefined, sj_mean = kUndefined;
  double sj_p01 = kUndefined;  // 1st percentile, nearest rank: the ceil(n/100)-th smallest
  int inverted = 0;            // quads with sj <= 0

  // Valence regularity, judged per vertex copy on its sheet. The faces around
  // a vertex are cut into fans by open-boundary edges, feature curves
  // (e:curve), surface changes and edges sharper than feature_angle. A vertex
  // with no cut is interior, regular at valence 4. Otherwise each fan is
  // regular when its face count is max(1, round(fan angle / 90 degrees)) and
  // the vertex is regular when all its fans are.
  std::map<int, int> valence_interior;  // edge valence -> interior vertex copies
  std::map<int, int> valence_boundary;  // edge valence -> other vertex copies
  int irregular_interior = 0, irregular_boundary = 0;
  // The narrowest fan between two curves, boundaries or surface changes
  // (degrees; undefined without one): a quad in it has a corner no wider, so
  // below 90 degrees its sine bounds sj_min. Where curves meet at a sharp
  // corner of T0, no mesh that keeps them does much better.
  double min_fan_angle = kUndefined;
  // The sine of min_fan_angle below 90 degrees, else 1 (undefined with it).
  double sj_bound() const {
    if (!std::isfinite(min_fan_angle)) return kUndefined;
    return min_fan_angle < 90 ? std::sin(min_fan_angle * M_PI / 180) : 1.0;
  }
  int interior_vertices() const {
    int n = 0;
    for (const auto& [valence, copies] : valence_interior) n += copies;
    return n;
  }

  int nonmanifold_edges = 0;
  std::vector<SurfaceTopology> surfaces;

  // With a reference T0: Hausdorff distance, absolute and over T0's bounding-box diagonal.
  double hausdorff = kUndefined, hausdorff_rel = kUndefined;
};

QualityReport measure_quality(const QuadModel& model, const QualityOptions& options = {});
// Also the Hausdorff distance to the reference surface T0.
QualityReport measure_quality(const QuadModel& model, const Model& reference,
                              const QualityOptions& options = {});

// A JSON number with `digits` significant digits; null when not finite.
std::string json_number(double x, int digits = 9);
// The members of the stats "quality" object, without braces, in DESIGN.md's
// key order: "sj_min": .., "sj_mean": .., "sj_p01": .., "inverted": ..,
// "irregular_interior": .., "irregular_boundary": .., "hausdorff_rel": ..
// (undefined values are null), then "interior_vertices" (the count the
// irregular share is taken of), "min_fan_angle" and "sj_bound".
std::string quality_json_fields(const QualityReport& report);
// The whole report as one JSON object: {"mesh": {..}, "quality": {..},
// "valence": {..}, "surfaces": [..]}.
std::string to_json(const QualityReport& report);
// The report as the table quad-stats prints, one figure a line.
std::string to_table(const QualityReport& report);

}  // namespace lq

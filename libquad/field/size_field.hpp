// Size field on T0: the target edge length h(x) per vertex, linear in each
// face (docs/algorithms/field.md).
//
// h = min(base, curvature bound, thickness bound, curve bound), then graded so
// that h_j <= h_i + (gradation - 1) d_ij along mesh edges, then clamped.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/model.hpp"

namespace lq {

struct SizeOptions {
  // Uniform base size: the first that is set of size (absolute edge length),
  // quads (h = sqrt(area / quads)), size_rel (times the bounding-box diagonal).
  double size = 0;
  double size_rel = 0.01;
  int quads = 0;
  // A prescribed base size per model vertex (e.g. read_size_file); replaces
  // the uniform size when not empty. The adaptations below still bound it.
  std::vector<double> prescribed;
  // h <= 2 pi r / points_per_turn, r the local radius of curvature of the
  // surface (from the dihedral angles) and of the curves (from their turning).
  bool curvature = true;
  int points_per_turn = 16;
  // h <= t / 2, t the thickness of thin walls (ray cast along -normal), and
  // h <= L / 2 on a curve of length L (every curve gets two segments or more).
  bool small_features = true;
  // Neighbouring sizes grow at most by this factor per size step:
  // h_j <= h_i + (gradation - 1) d_ij. 0 turns grading off; else >= 1.
  double gradation = 1.3;
  // Clamps applied last; 0 means no clamp.
  double size_min = 0, size_max = 0;
};

class SizeField {
 public:
  SizeField() = default;
  // Sizes per mesh vertex (copy); copies of a model vertex must agree.
  SizeField(const Model& model, std::vector<double> sizes);

  double at(VertexHandle v) const { return size_[v.idx()]; }
  // Linear interpolation in face f (barycentric coordinates summing to 1).
  double size_at(FaceHandle f, const Vec3& bary) const {
    const auto& c = corners_[f.idx()];
    return bary[0] * size_[c[0]] + bary[1] * size_[c[1]] + bary[2] * size_[c[2]];
  }
  const std::vector<double>& sizes() const { return size_; }
  double min() const { return min_; }
  double max() const { return max_; }

 private:
  std::vector<double> size_;              // per mesh vertex
  std::vector<std::array<int, 3>> corners_;  // per face: its vertex indices
  double min_ = 0, max_ = 0;
};

// Throws InputError for an invalid request (negative sizes, gradation in
// (0, 1), points_per_turn < 1, size_min > size_max, a prescribed field of the
// wrong length or with a non-positive value) or a model without faces.
SizeField compute_size_field(const Model& model, const SizeOptions& options);

// The minimum number of segments of a curve of length `length` under size h:
// what the points stage uses (at least 2, so that every curve keeps a point
// between its corners).
int curve_segments(double length, double h);

// Reads a prescribed size field: either records "size V H" (V a model vertex
// id, as in the sidecar) or one number per line in vertex order; '#' starts
// a comment. Returns one value per model vertex; throws InputError
// ("<path>: line N: <cause>") for a missing, repeated or non-positive value.
std::vector<double> read_size_file(const std::string& path, const Model& model);
// The same from lines already read (name used in errors).
std::vector<double> parse_sizes(const std::vector<std::string>& lines, const Model& model, const std::string& name);

}  // namespace lq

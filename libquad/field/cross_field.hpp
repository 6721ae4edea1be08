// Cross-field on T0: the smoothest unit 4-direction field aligned with every
// feature curve and boundary (docs/algorithms/field.md).
//
// Method: Knoppel, Crane, Pinkall, Schroder, "Globally optimal direction
// fields" (SIGGRAPH 2013), for n = 4: per free vertex the unknown z = e^{4i theta}
// in a vertex frame, the cotangent-weighted energy sum_e w_e |z_j - r_ij z_i|^2
// with the Levi-Civita transport r_ij measured in the plane of each edge, the
// curve tangents as Dirichlet values, one sparse Hermitian solve (multigrid-
// preconditioned conjugate gradients, else a sparse LDL^T). Components that no
// curve touches get the smallest eigenvector instead (inverse power iteration
// with the same solver).
#pragma once

#include <complex>
#include <vector>

#include "core/model.hpp"

namespace lq {

namespace field_geometry {
struct Geometry;
}

enum class CrossFieldSolver {
  // Conjugate gradients preconditioned by a smoothed-aggregation multigrid
  // V-cycle (also for the inverse iterations of components that no curve
  // touches); the direct solve whenever they do not converge, and for small
  // systems.
  multigrid,
  // CHOLMOD's simplicial LDL^T of the whole system.
  direct,
};

struct CrossFieldOptions {
  // Inverse power iterations for components without any curve (sphere, torus).
  int power_iterations = 20;
  // Seed of the random start vector of those iterations.
  unsigned seed = 1;
  CrossFieldSolver solver = CrossFieldSolver::multigrid;
  // The iterative solves stop at this relative residual |b - A z| / |b|.
  double tolerance = 1e-6;
  // Conjugate-gradient iterations per solve; past them, the direct solve.
  int max_iterations = 100;
  // Systems with fewer unknowns take the direct solve: below about this size
  // the factorization of these meshes costs no more than the multigrid
  // (docs/algorithms/field.md, Speed). 0: the multigrid whatever the size.
  int multigrid_min_unknowns = 15000;
};

// How compute_cross_field solved its system.
struct CrossFieldSolve {
  CrossFieldSolver solver = CrossFieldSolver::direct;  // the one whose solution is kept
  bool fell_back = false;  // the multigrid was tried and did not converge within max_iterations
  int iterations = 0;      // conjugate-gradient iterations of the multigrid, when tried
  int unknowns = 0;
};

// A cross: two orthogonal unit tangent vectors; the cross is +-first, +-second.
struct Cross {
  Vec3 first{1, 0, 0}, second{0, 1, 0};
};

// Where the field turns: its index is index4 / 4. Either a face (the zero of
// the interpolant lies inside it) or a free vertex (the crosses of the faces
// around it turn about it, e.g. where a vertex concentrates much curvature).
struct Singularity {
  FaceHandle face;      // valid for a face singularity
  VertexHandle vertex;  // valid for a vertex singularity
  int index4 = 0;       // a face: +1 or -1 (a quarter turn of the cross)
};

class CrossField {
 public:
  // The vertex's direction: the cross is it and its 90-degree rotations about
  // the vertex normal. On a curve vertex: the curve tangent; on a corner: the
  // direction of its first curve edge.
  Vec3 direction(VertexHandle v) const { return direction_[v.idx()]; }
  const std::vector<Vec3>& directions() const { return direction_; }

  // The cross at a point of a face given by barycentric coordinates of its
  // vertices in circulator order (f.vertices(), as SizeField::size_at; any
  // order of magnitude, they need not sum to 1): the power-4 interpolation of
  // the face's three corner crosses, in the face plane. O(1), no allocation.
  Cross cross_at(FaceHandle f, const Vec3& bary) const;

  // Faces with a nonzero index in face order, then free vertices with a
  // nonzero index in vertex order. On a closed surface without curves the
  // indices sum to the Euler characteristic (Poincare-Hopf); curves and
  // boundaries carry the rest of it.
  const std::vector<Singularity>& singularities() const { return singularities_; }
  // Sum of all indices times 4.
  int index4_sum() const;
  // How the field was solved (default values for a field read from directions).
  const CrossFieldSolve& solve() const { return solve_; }

  // The per-face data cross_at reads: the face frame and, per corner, the
  // cross as the unit complex number e^{4i psi} (psi its angle in that frame).
  // u[k] belongs to the from-vertex of the k-th halfedge from
  // halfedge_handle(f), which is vertex (k + 2) % 3 in circulator order.
  struct FaceCrosses {
    Vec3 e, b, n;  // orthonormal: e along the first edge, n the face normal
    std::complex<double> u[3];
  };
  const FaceCrosses& face_crosses(FaceHandle f) const { return faces_[f.idx()]; }

 private:
  friend CrossField compute_cross_field(const Model&, const CrossFieldOptions&);
  friend CrossField cross_field_from_directions(const Model&, std::vector<Vec3>);
  // Face crosses and singularities of the directions, with the geometry the
  // caller already has.
  static CrossField from_directions(const Model& model, const field_geometry::Geometry& g,
                                    std::vector<Vec3> directions);
  std::vector<Vec3> direction_;     // per mesh vertex (copy)
  std::vector<FaceCrosses> faces_;  // per mesh face
  std::vector<Singularity> singularities_;
  CrossFieldSolve solve_;
};

// Throws InputError when the model has no face. The model should be
// classified: curves (and open boundaries, which count as curves anyway)
// constrain the field.
CrossField compute_cross_field(const Model& model, const CrossFieldOptions& options = {});

// The field of given vertex directions (one per mesh vertex, e.g. read from
// sidecar records): face crosses and singularities are derived as in
// compute_cross_field, so the two agree exactly for the same directions.
CrossField cross_field_from_directions(const Model& model, std::vector<Vec3> directions);

}  // namespace lq

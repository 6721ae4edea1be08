// Iterative solve of the cross-field's Hermitian system (internal to
// libquad/field): conjugate gradients preconditioned by one V-cycle of a
// smoothed-aggregation algebraic multigrid (Vanek, Mandel, Brezina, "Algebraic
// multigrid by smoothed aggregation for second and fourth order elliptic
// problems", Computing 56, 1996), with the near-null space of a connection
// Laplacian instead of the constants (docs/algorithms/field.md).
#pragma once

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <complex>
#include <vector>

namespace lq::field_multigrid {

using Complex = std::complex<double>;
using Matrix = Eigen::SparseMatrix<Complex, Eigen::RowMajor>;
using Vector = Eigen::VectorXcd;

// a * b by the textbook formula: std::complex's operator* also checks for a
// NaN result and recovers infinities (C99 Annex G) in a library call, a
// branch per product in the inner loops; the numbers here are finite.
inline Complex times(const Complex& a, const Complex& b) {
  return {a.real() * b.real() - a.imag() * b.imag(), a.real() * b.imag() + a.imag() * b.real()};
}
inline Complex times(const std::complex<float>& a, const Complex& b) { return times(Complex(a), b); }

// The V-cycle's operators and transfers, in single precision: the cycle
// streams them from memory on the large levels, and a preconditioner needs
// no more digits (CG's own products stay in double).
using CycleMatrix = Eigen::SparseMatrix<std::complex<float>, Eigen::RowMajor>;

// Writes a row-major matrix's storage row by row, summing the entries of a
// column met twice in one row; the storage is sized beforehand (resizeNonZeros)
// for every entry a row may bring. A row's columns come in the order they are met.
class RowWriter {
 public:
  explicit RowWriter(Matrix& m)
      : position_(m.cols(), -1), outer_(m.outerIndexPtr()), inner_(m.innerIndexPtr()), value_(m.valuePtr()) {
    outer_[0] = 0;
  }
  void begin_row() { start_ = next_; }
  void add(int col, const Complex& v) {
    if (position_[col] >= start_) {  // -1 and positions of earlier rows are below start_
      value_[position_[col]] += v;
      return;
    }
    position_[col] = next_;
    inner_[next_] = col;
    value_[next_++] = v;
  }
  void end_row(int row) { outer_[row + 1] = next_; }
  int entries() const { return next_; }

 private:
  std::vector<int> position_;  // of a column in the current row
  int* outer_;
  int* inner_;
  Complex* value_;
  int start_ = 0, next_ = 0;
};

struct HierarchyOptions {
  // Off-diagonal a_ij is a strong connection when |a_ij| >= strength *
  // sqrt(a_ii a_jj); only strong connections join aggregates.
  double strength = 0.08;
  // A level this small is the coarsest, solved by a sparse LDL^T.
  int coarsest_size = 400;
  // Coarsening stops when it would keep more than this fraction of a level's
  // unknowns (aggregates of fewer than two on average); the hierarchy is then
  // invalid when that level has more than stalled_size unknowns. Bounds the
  // cost of a hierarchy that the solve cannot use.
  double min_coarsening = 0.5;
  int stalled_size = 4000;
  int max_levels = 12;
};

// The levels of a Hermitian positive definite matrix in full storage whose
// off-diagonal entries are -w r with w > 0 and |r| = 1 (z_j ~ r z_i is the
// transport between neighbours; any other Hermitian positive definite matrix
// works too, only the prolongators are then poorer).
class Hierarchy {
 public:
  explicit Hierarchy(Matrix a, const HierarchyOptions& options = {});
  // False when the coarsening stalled on a level too large for a dense solve,
  // or the coarsest level was not numerically positive definite.
  bool valid() const { return valid_; }
  const Matrix& matrix() const { return levels_.front().a; }
  std::size_t levels() const { return levels_.size(); }
  // z = one symmetric V-cycle applied to r (forward Gauss-Seidel before,
  // backward after). Not reentrant: the levels keep their work vectors.
  void precondition(const Vector& r, Vector& z) const;

 private:
  struct Level {
    Matrix a;                        // this level's operator; kept after the build for the finest only
    CycleMatrix smoother;            // a for the cycle, its rows sorted by column
    CycleMatrix prolongator;         // to this level from the next coarser one
    CycleMatrix restrictor;          // its adjoint
    Eigen::VectorXd inverse_diagonal;
    std::vector<int> diagonal;       // per row, where a_ii sits in the smoother's row
    mutable Vector b, x, residual;   // work vectors of the cycle
  };
  void cycle(std::size_t level, const Vector& b, Vector& x) const;
  std::vector<Level> levels_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<Complex>, Eigen::Lower> coarsest_;
  bool valid_ = false;
};

struct SolveResult {
  bool converged = false;
  int iterations = 0;
  double relative_residual = 0;  // |b - A x| / |b| at the end
};

// Preconditioned conjugate gradients on the hierarchy's matrix from the start
// x, until |b - A x| <= tolerance |b| or max_iterations; x holds the last iterate.
SolveResult conjugate_gradients(const Hierarchy& hierarchy, const Vector& b, Vector& x, double tolerance,
                                int max_iterations);

}  // namespace lq::field_multigrid

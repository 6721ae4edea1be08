#include "field/multigrid.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

namespace lq::field_multigrid {
namespace {

constexpr int kNone = -1;

// |c| without hypot's care for overflow, which the entries here do not need.
double magnitude(const Complex& c) { return std::sqrt(std::norm(c)); }

// Row-by-row sparse product a * b with a marker of each row's columns
// (Gustavson), in two passes: the pattern's size, then the entries straight
// into the result's storage. A row's columns come in the order they are met.
Matrix multiply(const Matrix& a, const Matrix& b) {
  const int rows = static_cast<int>(a.rows()), cols = static_cast<int>(b.cols());
  std::vector<int> marker(cols, kNone);
  Eigen::Index count = 0;
  for (int i = 0; i < rows; ++i)
    for (Matrix::InnerIterator ik(a, i); ik; ++ik)
      for (Matrix::InnerIterator kj(b, ik.col()); kj; ++kj)
        if (marker[kj.col()] != i) marker[kj.col()] = i, ++count;
  Matrix c(rows, cols);
  c.resizeNonZeros(count);
  RowWriter row(c);
  for (int i = 0; i < rows; ++i) {
    row.begin_row();
    for (Matrix::InnerIterator ik(a, i); ik; ++ik)
      for (Matrix::InnerIterator kj(b, ik.col()); kj; ++kj)
        row.add(static_cast<int>(kj.col()), times(ik.value(), kj.value()));
    row.end_row(i);
  }
  return c;
}

// The conjugate transpose, by counting the entries per column (sorted rows).
Matrix adjoint(const Matrix& a) {
  const int rows = static_cast<int>(a.rows()), cols = static_cast<int>(a.cols());
  Matrix t(cols, rows);
  t.resizeNonZeros(a.nonZeros());
  int* outer = t.outerIndexPtr();
  std::fill(outer, outer + cols + 1, 0);
  for (int i = 0; i < rows; ++i)
    for (Matrix::InnerIterator it(a, i); it; ++it) ++outer[it.col() + 1];
  for (int j = 0; j < cols; ++j) outer[j + 1] += outer[j];
  std::vector<int> next(outer, outer + cols);
  for (int i = 0; i < rows; ++i)
    for (Matrix::InnerIterator it(a, i); it; ++it) {
      const int k = next[it.col()]++;
      t.innerIndexPtr()[k] = i;
      t.valuePtr()[k] = std::conj(it.value());
    }
  return t;
}

// Aggregates of a level and, per unknown, the unit phase of the local section
// that the tentative prolongator interpolates (the transport from the
// aggregate's root along the connections that built the aggregate).
struct Aggregation {
  std::vector<int> aggregate;  // per unknown
  std::vector<Complex> phase;  // per unknown, unit
  int count = 0;
};

// Transport of neighbour k's value to unknown i through the entry a_ik = -w r:
// the near-null vector has z_i = r z_k, i.e. -a_ik / |a_ik| times z_k.
Complex transported(const Complex& a_ik, const Complex& phase_k) { return -a_ik / magnitude(a_ik) * phase_k; }

// Vanek's greedy aggregation over the strong connections: (1) an unknown whose
// strong neighbours are all free roots an aggregate of itself and them; (2)
// the rest join the aggregate of their strongest neighbour aggregated in (1);
// (3) whatever is left forms aggregates with its free strong neighbours.
Aggregation aggregate(const Matrix& a, double strength) {
  const int n = static_cast<int>(a.rows());
  std::vector<double> diagonal(n, 0.0);
  for (int i = 0; i < n; ++i)
    for (Matrix::InnerIterator it(a, i); it; ++it)
      if (it.col() == i) diagonal[i] = magnitude(it.value());
  auto strong = [&](int i, const Matrix::InnerIterator& it) {
    const int j = static_cast<int>(it.col());
    return j != i && std::norm(it.value()) >= strength * strength * diagonal[i] * diagonal[j];
  };
  Aggregation result;
  result.aggregate.assign(n, kNone);
  result.phase.assign(n, Complex(1, 0));
  auto root_at = [&](int i) {
    result.aggregate[i] = result.count;
    result.phase[i] = 1;
    for (Matrix::InnerIterator it(a, i); it; ++it) {
      const int j = static_cast<int>(it.col());
      if (!strong(i, it) || result.aggregate[j] != kNone) continue;
      result.aggregate[j] = result.count;
      result.phase[j] = transported(std::conj(it.value()), 1.0);  // a_ji = conj(a_ij)
    }
    ++result.count;
  };
  for (int i = 0; i < n; ++i) {
    if (result.aggregate[i] != kNone) continue;
    bool all_free = true;
    for (Matrix::InnerIterator it(a, i); it && all_free; ++it)
      if (strong(i, it) && result.aggregate[it.col()] != kNone) all_free = false;
    if (all_free) root_at(i);
  }
  const std::vector<int> first_pass = result.aggregate;
  for (int i = 0; i < n; ++i) {
    if (first_pass[i] != kNone) continue;
    int best = kNone;
    Complex best_value = 0;
    for (Matrix::InnerIterator it(a, i); it; ++it)
      if (strong(i, it) && first_pass[it.col()] != kNone && std::norm(it.value()) > std::norm(best_value))
        best = static_cast<int>(it.col()), best_value = it.value();
    if (best == kNone) continue;
    result.aggregate[i] = first_pass[best];
    result.phase[i] = transported(best_value, result.phase[best]);
  }
  for (int i = 0; i < n; ++i)
    if (result.aggregate[i] == kNone) root_at(i);
  return result;
}

// (a x)_i, row by row with times() (Eigen's product uses operator*).
template <class M>
Complex row_times(const M& a, int i, const Vector& x) {
  const int* inner = a.innerIndexPtr();
  const auto* value = a.valuePtr();
  Complex sum = 0;
  for (int k = a.outerIndexPtr()[i]; k < a.outerIndexPtr()[i + 1]; ++k) sum += times(value[k], x[inner[k]]);
  return sum;
}

// y += a x.
void multiply_add(const CycleMatrix& a, const Vector& x, Vector& y) {
  for (int i = 0; i < a.rows(); ++i) y[i] += row_times(a, i, x);
}

// y = a x, no pass to clear y first.
template <class M>
void apply(const M& a, const Vector& x, Vector& y) {
  y.resize(a.rows());
  for (int i = 0; i < a.rows(); ++i) y[i] = row_times(a, i, x);
}

// Largest eigenvalue of D^{-1} A bounded by Gershgorin's discs.
double gershgorin_bound(const Matrix& a, const Eigen::VectorXd& inverse_diagonal) {
  double bound = 0;
  for (int i = 0; i < a.rows(); ++i) {
    double row = 0;
    for (Matrix::InnerIterator it(a, i); it; ++it) row += magnitude(it.value());
    bound = std::max(bound, row * inverse_diagonal[i]);
  }
  return bound;
}

// Power iterations that estimate the spectral radius of D^{-1} A (real
// positive eigenvalues: it is similar to D^{-1/2} A D^{-1/2}), from a fixed
// random start; at most the Gershgorin bound. Gershgorin overestimates it on
// the coarse levels (2.29-2.91 against 1.36-1.65 on the 1M torus), which
// made omega too small and the coarse spaces poorer: 198 CG iterations there
// instead of 160, 146 instead of 126 on the 100k torus (10 power iterations;
// 15 gave 164 and 130, at a cost that the bunny's 9 CG iterations felt).
double spectral_radius(const Matrix& a, const Eigen::VectorXd& inverse_diagonal) {
  constexpr int kIterations = 10;
  const int n = static_cast<int>(a.rows());
  std::mt19937 random(1);
  std::uniform_real_distribution<double> uniform(-1, 1);
  Vector v(n), w(n);
  for (int i = 0; i < n; ++i) {
    const double real = uniform(random);  // drawn in sequence, not as two arguments of one call
    v[i] = Complex(real, uniform(random));
  }
  double estimate = 0;
  for (int iteration = 0; iteration < kIterations; ++iteration) {
    for (int i = 0; i < n; ++i) w[i] = row_times(a, i, v) * inverse_diagonal[i];
    estimate = w.norm() / v.norm();
    v.swap(w);
  }
  return std::min(estimate, gershgorin_bound(a, inverse_diagonal));
}

// The smoothed prolongator (I - omega D^{-1} A) P_tentative, omega = 4 / (3 rho)
// (rho the spectral radius of D^{-1} A): the tentative one interpolates the
// local section on each aggregate, the smoothing makes its coarse functions
// overlap so that the coarse level corrects smooth errors with little energy.
Matrix smoothed_prolongator(const Matrix& a, const Eigen::VectorXd& inverse_diagonal, const Aggregation& aggregation) {
  const int n = static_cast<int>(a.rows());
  std::vector<int> size(aggregation.count, 0);
  for (int i = 0; i < n; ++i) ++size[aggregation.aggregate[i]];
  std::vector<Complex> tentative(n);  // the one entry of row i, in column aggregate[i]
  for (int i = 0; i < n; ++i)
    tentative[i] = aggregation.phase[i] / std::sqrt(static_cast<double>(size[aggregation.aggregate[i]]));
  const double omega = 4.0 / (3.0 * std::max(spectral_radius(a, inverse_diagonal), 1e-300));
  // Row i: the tentative entry, then -omega a_ik / a_ii times row k of the tentative one.
  std::vector<int> marker(aggregation.count, kNone);
  Eigen::Index count = 0;
  for (int i = 0; i < n; ++i) {
    marker[aggregation.aggregate[i]] = i, ++count;
    for (Matrix::InnerIterator it(a, i); it; ++it)
      if (marker[aggregation.aggregate[it.col()]] != i) marker[aggregation.aggregate[it.col()]] = i, ++count;
  }
  Matrix p(n, aggregation.count);
  p.resizeNonZeros(count);
  RowWriter row(p);
  for (int i = 0; i < n; ++i) {
    row.begin_row();
    row.add(aggregation.aggregate[i], tentative[i]);
    const double scale = omega * inverse_diagonal[i];
    for (Matrix::InnerIterator it(a, i); it; ++it) {
      const int k = static_cast<int>(it.col());
      row.add(aggregation.aggregate[k], -scale * times(it.value(), tentative[k]));
    }
    row.end_row(i);
  }
  return p;
}

Eigen::VectorXd inverse_diagonal_of(const Matrix& a) {
  Eigen::VectorXd inverse = Eigen::VectorXd::Zero(a.rows());
  for (int i = 0; i < a.rows(); ++i)
    for (Matrix::InnerIterator it(a, i); it; ++it)
      if (it.col() == i && it.value().real() > 0) inverse[i] = 1 / it.value().real();
  return inverse;
}

// The cycle's copy of a: single precision, every row's entries sorted by
// column; diagonal[i] is where a_ii sits in it (present in every row of a
// positive definite level).
CycleMatrix sorted_cycle_copy(const Matrix& a, std::vector<int>& diagonal) {
  const int n = static_cast<int>(a.rows());
  const int* outer = a.outerIndexPtr();
  const int* inner = a.innerIndexPtr();
  const Complex* value = a.valuePtr();
  CycleMatrix copy(n, a.cols());
  copy.resizeNonZeros(a.nonZeros());
  std::copy(outer, outer + n + 1, copy.outerIndexPtr());
  diagonal.resize(n);
  std::vector<int> order;
  for (int i = 0; i < n; ++i) {
    order.resize(outer[i + 1] - outer[i]);
    std::iota(order.begin(), order.end(), outer[i]);
    std::sort(order.begin(), order.end(), [&](int p, int q) { return inner[p] < inner[q]; });
    for (int k = outer[i]; k < outer[i + 1]; ++k) {
      const int from = order[k - outer[i]];
      copy.innerIndexPtr()[k] = inner[from];
      copy.valuePtr()[k] = std::complex<float>(value[from]);
      if (inner[from] == i) diagonal[i] = k;
    }
  }
  return copy;
}

// The Gauss-Seidel sweeps below run along sorted rows, the diagonal at
// diagonal[i] (entries before it: the columns k < i). Each takes the column
// written last (i - 1 forward, i + 1 backward) last, so that the sum of a
// row's other terms need not wait for the row before: the sweeps are bound
// by that chain of dependent additions more than by the loads.

// One forward sweep on a x = b from x = 0, and the residual b - a x after
// it, in one pass over a (the fine levels do not fit in the caches: each
// pass reads a from memory). From zero, row i only sees the x_k with k < i;
// its residual is then -sum_{k > i} a_ik x_k, which row k brings as it sets
// x_k (a_ik = conj(a_ki): a is Hermitian).
void presmooth(const CycleMatrix& a, const std::vector<int>& diagonal, const Eigen::VectorXd& inverse_diagonal,
               const Vector& b, Vector& x, Vector& residual) {
  const int n = static_cast<int>(a.rows());
  const int* outer = a.outerIndexPtr();
  const int* inner = a.innerIndexPtr();
  const std::complex<float>* value = a.valuePtr();
  x.resize(n);
  residual.resize(n);
  for (int i = 0; i < n; ++i) {
    Complex sum = b[i];
    for (int k = outer[i]; k < diagonal[i]; ++k) sum -= times(value[k], x[inner[k]]);
    const Complex xi = sum * inverse_diagonal[i];
    x[i] = xi;
    residual[i] = 0;
    for (int k = outer[i]; k < diagonal[i]; ++k) residual[inner[k]] -= times(std::conj(Complex(value[k])), xi);
  }
}

// One backward sweep on a x = b.
void postsmooth(const CycleMatrix& a, const std::vector<int>& diagonal, const Eigen::VectorXd& inverse_diagonal,
                const Vector& b, Vector& x) {
  const int* outer = a.outerIndexPtr();
  const int* inner = a.innerIndexPtr();
  const std::complex<float>* value = a.valuePtr();
  for (int i = static_cast<int>(a.rows()) - 1; i >= 0; --i) {
    Complex sum = b[i];
    for (int k = outer[i]; k < diagonal[i]; ++k) sum -= times(value[k], x[inner[k]]);
    for (int k = outer[i + 1] - 1; k > diagonal[i]; --k) sum -= times(value[k], x[inner[k]]);
    x[i] = sum * inverse_diagonal[i];
  }
}

}  // namespace

Hierarchy::Hierarchy(Matrix a, const HierarchyOptions& options) {
  a.makeCompressed();
  levels_.reserve(options.max_levels + 1);
  levels_.emplace_back();
  levels_.back().a = std::move(a);
  for (int depth = 0; depth < options.max_levels; ++depth) {
    Level& fine = levels_.back();
    fine.inverse_diagonal = inverse_diagonal_of(fine.a);
    if (fine.inverse_diagonal.size() > 0 && fine.inverse_diagonal.minCoeff() <= 0) return;  // not positive definite
    const int n = static_cast<int>(fine.a.rows());
    if (n <= options.coarsest_size) break;
    // The coarse levels' wider stencils have weaker entries: where the
    // threshold leaves too few strong connections to coarsen (a 500 x 500
    // grid's third level kept 3280 of 5172 unknowns), weaker ones join.
    Aggregation aggregation = aggregate(fine.a, options.strength);
    for (double strength = options.strength / 2;
         aggregation.count > options.min_coarsening * n && strength >= options.strength / 8; strength /= 2)
      aggregation = aggregate(fine.a, strength);
    if (aggregation.count > options.min_coarsening * n) break;
    const Matrix prolongator = smoothed_prolongator(fine.a, fine.inverse_diagonal, aggregation);
    const Matrix restrictor = adjoint(prolongator);
    Matrix coarse = multiply(restrictor, multiply(fine.a, prolongator));
    fine.prolongator = prolongator.cast<std::complex<float>>();
    fine.restrictor = restrictor.cast<std::complex<float>>();
    levels_.emplace_back();
    levels_.back().a = std::move(coarse);
  }
  const Matrix& last = levels_.back().a;
  if (last.rows() > options.stalled_size) return;  // the coarsening stalled on a large level
  coarsest_.compute(Eigen::SparseMatrix<Complex>(last));
  valid_ = coarsest_.info() == Eigen::Success;
  // After the aggregation, which takes the rows in the order their entries were met.
  for (std::size_t level = 0; valid_ && level + 1 < levels_.size(); ++level) {
    Level& l = levels_[level];
    l.smoother = sorted_cycle_copy(l.a, l.diagonal);
    if (level > 0) l.a = Matrix();
  }
  if (levels_.size() > 1) levels_.back().a = Matrix();
}

void Hierarchy::cycle(std::size_t level, const Vector& b, Vector& x) const {
  if (level + 1 == levels_.size()) {
    x = coarsest_.solve(b);  // small: its allocation does not matter
    return;
  }
  const Level& l = levels_[level];
  const Level& coarse = levels_[level + 1];
  presmooth(l.smoother, l.diagonal, l.inverse_diagonal, b, x, l.residual);
  apply(l.restrictor, l.residual, coarse.b);
  cycle(level + 1, coarse.b, coarse.x);
  multiply_add(l.prolongator, coarse.x, x);
  postsmooth(l.smoother, l.diagonal, l.inverse_diagonal, b, x);
}

void Hierarchy::precondition(const Vector& r, Vector& z) const { cycle(0, r, z); }

SolveResult conjugate_gradients(const Hierarchy& hierarchy, const Vector& b, Vector& x, double tolerance,
                                int max_iterations) {
  const Matrix& a = hierarchy.matrix();
  SolveResult result;
  const double b_norm = b.norm();
  if (!(b_norm > 0)) {
    x.setZero(b.size());
    result.converged = true;
    return result;
  }
  Vector r;
  apply(a, x, r);
  r = b - r;
  result.relative_residual = r.norm() / b_norm;
  if (result.relative_residual <= tolerance) return result.converged = true, result;
  Vector z, q(b.size());
  hierarchy.precondition(r, z);
  Vector p = z;
  double rz = r.dot(z).real();  // Eigen's dot conjugates its first argument
  const int n = static_cast<int>(b.size());
  for (int iteration = 1; iteration <= max_iterations; ++iteration) {
    // The vector updates fused with the passes that read the same vectors.
    double curvature = 0;
    for (int i = 0; i < n; ++i) {
      q[i] = row_times(a, i, p);
      curvature += p[i].real() * q[i].real() + p[i].imag() * q[i].imag();  // Re(conj(p_i) q_i)
    }
    if (!(curvature > 0) || !std::isfinite(rz)) return result;  // not positive definite after all
    const double alpha = rz / curvature;
    double r_norm2 = 0;
    for (int i = 0; i < n; ++i) {
      x[i] += alpha * p[i];
      r[i] -= alpha * q[i];
      r_norm2 += std::norm(r[i]);
    }
    result.iterations = iteration;
    result.relative_residual = std::sqrt(r_norm2) / b_norm;
    if (!std::isfinite(result.relative_residual)) return result;
    if (result.relative_residual <= tolerance) return result.converged = true, result;
    hierarchy.precondition(r, z);
    const double rz_next = r.dot(z).real();
    p = z + (rz_next / rz) * p;
    rz = rz_next;
  }
  return result;
}

}  // namespace lq::field_multigrid

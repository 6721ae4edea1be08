#include "field/cross_field.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <utility>

#include "core/error.hpp"
#include "field/geometry.hpp"
#include "field/multigrid.hpp"

namespace lq {
namespace {

using Complex = std::complex<double>;
using field_geometry::Geometry;
using field_geometry::is_feature;
using field_geometry::unit_or;
using field_multigrid::times;

// Cotangent weights are clamped into this range: positive, so that the energy
// stays convex and every edge couples its vertices, even on bad meshes.
constexpr double kMinWeight = 1e-3, kMaxWeight = 1e3;

struct Frame {
  Vec3 e, b, n;  // orthonormal, right-handed: b = n x e
};

// A unit vector perpendicular to the unit vector n.
Vec3 any_tangent(const Vec3& n) {
  const Vec3 axis = std::fabs(n[0]) < 0.6 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
  return OpenMesh::cross(n, axis).normalized();
}

// The frame of the plane with normal n whose first axis is the projection of hint.
Frame frame_of(const Vec3& n, const Vec3& hint) {
  const Vec3 e = unit_or(hint - OpenMesh::dot(hint, n) * n, any_tangent(n));
  return {e, OpenMesh::cross(n, e), n};
}

// x rotated by the smallest rotation that takes the unit vector a to the unit
// vector b (Rodrigues' formula with k = a x b); for opposite a and b, x
// projected onto the plane of b instead.
Vec3 rotate_minimal(const Vec3& x, const Vec3& a, const Vec3& b) {
  const double c = OpenMesh::dot(a, b);
  if (c < -1 + 1e-9) return x - OpenMesh::dot(x, b) * b;
  const Vec3 k = OpenMesh::cross(a, b);
  return c * x + OpenMesh::cross(k, x) + (OpenMesh::dot(k, x) / (1 + c)) * k;
}

// The power-4 representation e^{4i psi} of direction d in a frame, psi the
// angle of d's projection; 0 when d projects to nothing.
Complex power4(const Vec3& d, const Frame& frame) {
  Complex w(OpenMesh::dot(d, frame.e), OpenMesh::dot(d, frame.b));
  const double l = std::sqrt(std::norm(w));
  if (!(l > 0)) return 0;
  w /= l;
  w = times(w, w);
  return times(w, w);
}

// The square root with nonnegative real part of a unit complex number, by the
// half-angle formulas (no trigonometry; accurate on both branches).
Complex half_angle(const Complex& w) {
  const double c = w.real(), s = w.imag();
  if (c >= 0) {
    const double ch = std::sqrt(0.5 * (1 + c));
    return {ch, s / (2 * ch)};
  }
  const double sh = std::copysign(std::sqrt(0.5 * (1 - c)), s);
  return {s / (2 * sh), sh};
}

Complex fourth_root(const Complex& unit) { return half_angle(half_angle(unit)); }

Vec3 halfedge_direction(const TriMesh& mesh, HalfedgeHandle h) {
  return unit_or(mesh.point(mesh.to_vertex_handle(h)) - mesh.point(mesh.from_vertex_handle(h)), Vec3(0, 0, 0));
}

// Rotating about the vertex h leaves, the first feature halfedge from h on
// (h included), clockwise or counterclockwise; invalid when there is none.
HalfedgeHandle first_feature(const Model& model, HalfedgeHandle h, bool clockwise) {
  const TriMesh& mesh = model.mesh;
  const std::size_t bound = mesh.valence(mesh.from_vertex_handle(h)) + 1;
  for (std::size_t step = 0; step < bound; ++step) {
    if (is_feature(model, mesh.edge_handle(h))) return h;
    h = clockwise ? mesh.cw_rotated_halfedge_handle(h) : mesh.ccw_rotated_halfedge_handle(h);
  }
  return HalfedgeHandle();
}

// The constraint of a sector of a curve vertex (the faces between two feature
// edges a and b): the power-4 mean of both curve directions, in the frame. For
// a smooth curve vertex that is the mean tangent, for a right-angled corner
// both branches; for other corners a compromise, or a's direction when the
// mean vanishes (corners of 45 degrees).
Complex sector_cross(const Model& model, HalfedgeHandle a, HalfedgeHandle b, const Frame& frame) {
  if (!a.is_valid()) std::swap(a, b);
  if (!a.is_valid()) return 1.0;  // no feature edge about the vertex after all
  const Complex ua = power4(halfedge_direction(model.mesh, a), frame);
  if (!b.is_valid() || b == a) return ua == 0.0 ? 1.0 : ua;
  const Complex sum = ua + power4(halfedge_direction(model.mesh, b), frame);
  const double l = std::sqrt(std::norm(sum));
  if (l > 1e-9) return sum / l;
  return ua == 0.0 ? 1.0 : ua;
}

// The cross at corner `h.from()` of face `h.face()` when that vertex is on a
// feature: exactly along the face's own feature edge when it has one there,
// so that the field inside the face is aligned along the whole curve edge;
// else the constraint of the sector that holds the face.
Complex feature_corner_cross(const Model& model, HalfedgeHandle h, const Frame& frame) {
  const TriMesh& mesh = model.mesh;
  const HalfedgeHandle in = mesh.prev_halfedge_handle(h);
  const HalfedgeHandle other = mesh.opposite_halfedge_handle(in);  // leaves the vertex along `in`
  const bool out_feature = is_feature(model, mesh.edge_handle(h));
  const bool in_feature = is_feature(model, mesh.edge_handle(in));
  if (out_feature != in_feature) return sector_cross(model, out_feature ? h : other, HalfedgeHandle(), frame);
  return sector_cross(model, first_feature(model, h, true), first_feature(model, other, false), frame);
}

// Direction stored at a feature vertex: the curve tangent (mean of its two
// feature edges), or at a corner, a junction or a sharp turn its first
// feature edge.
Vec3 feature_direction(const Model& model, VertexHandle v) {
  const TriMesh& mesh = model.mesh;
  Vec3 first(0, 0, 0), second(0, 0, 0);
  int count = 0;
  for (auto h : mesh.voh_range(v)) {
    if (!is_feature(model, mesh.edge_handle(h))) continue;
    (count == 0 ? first : second) = halfedge_direction(mesh, h);
    if (++count > 2) break;
  }
  // Where the curve turns sharply (by more than classify's default corner
  // angle, 60 degrees), the mean is no tangent: keep the first edge.
  if (count == 2 && !model.is_corner(v) && OpenMesh::dot(first, second) < -0.5) return unit_or(first - second, first);
  return first;
}

double cotangent(const Vec3& a, const Vec3& b) {
  const double s = OpenMesh::cross(a, b).norm();
  const double c = OpenMesh::dot(a, b);
  return s > 0 ? c / s : (c >= 0 ? kMaxWeight : -kMaxWeight);
}

// Clamped cotangent weight of an interior edge.
double edge_weight(const TriMesh& mesh, EdgeHandle e) {
  double w = 0;
  for (int side = 0; side < 2; ++side) {
    const HalfedgeHandle h = mesh.halfedge_handle(e, side);
    const Vec3& pi = mesh.point(mesh.from_vertex_handle(h));
    const Vec3& pj = mesh.point(mesh.to_vertex_handle(h));
    const Vec3& po = mesh.point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h)));
    w += 0.5 * cotangent(pi - po, pj - po);
  }
  return std::clamp(w, kMinWeight, kMaxWeight);
}

int find_root(std::vector<int>& parent, int x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

// Winding of the interpolant along the boundary of face f, in turns of
// e^{4i psi}: the cross index times 4.
int face_winding4(const CrossField::FaceCrosses& fc) {
  double turn = 0;
  for (int k = 0; k < 3; ++k) turn += std::arg(times(fc.u[(k + 1) % 3], std::conj(fc.u[k])));
  return static_cast<int>(std::lround(turn / (2 * M_PI)));
}

// What face(h) sees at the two ends of halfedge h: its corner crosses at
// from(h) and to(h) measured from the direction of h's edge (the hinge between
// two faces keeps that angle, so it compares the crosses of neighbouring
// faces), and how small its interpolant is at the edge's middle.
struct EdgeView {
  Complex from, to;
  double middle = 0;  // |u_from + u_to|^2
};

// One pass over the faces: the edge views of every halfedge and, per free
// vertex, the sum of its corner angles.
void edge_views(const TriMesh& mesh, const CrossField& field, const std::vector<char>& on_feature,
                std::vector<EdgeView>& views, std::vector<double>& angle_sum) {
  views.assign(mesh.n_halfedges(), EdgeView());
  angle_sum.assign(mesh.n_vertices(), 0.0);
  for (auto f : mesh.faces()) {
    if (f.deleted()) continue;
    const CrossField::FaceCrosses& fc = field.face_crosses(f);
    const Frame frame{fc.e, fc.b, fc.n};
    HalfedgeHandle h = mesh.halfedge_handle(f);
    Vec3 direction[3];
    HalfedgeHandle halfedge[3];
    for (int k = 0; k < 3; ++k, h = mesh.next_halfedge_handle(h))
      halfedge[k] = h, direction[k] = halfedge_direction(mesh, h);
    for (int k = 0; k < 3; ++k) {
      const int next = (k + 1) % 3, prev = (k + 2) % 3;
      const Complex edge = std::conj(power4(direction[k], frame));
      views[halfedge[k].idx()] = {times(fc.u[k], edge), times(fc.u[next], edge), std::norm(fc.u[k] + fc.u[next])};
      const int v = mesh.from_vertex_handle(halfedge[k]).idx();
      if (!on_feature[v])
        angle_sum[v] += std::acos(std::clamp(-OpenMesh::dot(direction[k], direction[prev]), -1.0, 1.0));
    }
  }
}

// Face, edge and vertex indices (docs/algorithms/field.md, Singularities).
// Across interior edge (i, j) between faces f and g the views jump at both
// ends; a full turn left over by the windings of both faces along the edge
// and those jumps is a quarter turn that neither face counted (the zero sits
// on the edge): it goes to the face whose interpolant is smaller at the edge
// middle. Around a free vertex v the jumps add up to -4 K, K the angle defect,
// plus 2 pi per quarter turn of the cross about v: index4 = (jumps + 4 K) / 2 pi.
std::vector<Singularity> find_singularities(const Model& model, const CrossField& field,
                                            const std::vector<char>& on_feature) {
  const TriMesh& mesh = model.mesh;
  std::vector<EdgeView> views;
  std::vector<double> angle_sum;
  edge_views(mesh, field, on_feature, views, angle_sum);
  std::vector<int> index4(mesh.n_faces(), 0);
  for (auto f : mesh.faces())
    if (!f.deleted()) index4[f.idx()] = face_winding4(field.face_crosses(f));
  std::vector<double> jumps(mesh.n_vertices(), 0.0);
  for (auto e : mesh.edges()) {
    if (e.deleted() || is_feature(model, e)) continue;
    const HalfedgeHandle h = mesh.halfedge_handle(e, 0), o = mesh.opposite_halfedge_handle(h);
    const EdgeView& f = views[h.idx()];  // f sees i at f.from, j at f.to
    const EdgeView& g = views[o.idx()];  // g sees j at g.from, i at g.to
    const double jump_i = std::arg(times(f.from, std::conj(g.to)));  // counterclockwise about i: from g to f
    const double jump_j = std::arg(times(g.from, std::conj(f.to)));
    jumps[mesh.from_vertex_handle(h).idx()] += jump_i;
    jumps[mesh.to_vertex_handle(h).idx()] += jump_j;
    const double along = std::arg(times(f.to, std::conj(f.from))) + std::arg(times(g.to, std::conj(g.from)));
    const int turns = static_cast<int>(std::lround((along + jump_i + jump_j) / (2 * M_PI)));
    if (turns != 0) index4[(f.middle <= g.middle ? mesh.face_handle(h) : mesh.face_handle(o)).idx()] -= turns;
  }
  std::vector<Singularity> singularities;
  for (auto f : mesh.faces())
    if (!f.deleted() && index4[f.idx()] != 0) singularities.push_back({f, VertexHandle(), index4[f.idx()]});
  for (auto v : mesh.vertices()) {
    if (v.deleted() || on_feature[v.idx()] || mesh.is_isolated(v)) continue;
    const double defect = 2 * M_PI - angle_sum[v.idx()];
    const int i4 = static_cast<int>(std::lround((jumps[v.idx()] + 4 * defect) / (2 * M_PI)));
    if (i4 != 0) singularities.push_back({FaceHandle(), v, i4});
  }
  return singularities;
}

// The assembled system A z = rhs over the free vertices, the lumped masses and
// the components of the eigenvector problem.
struct System {
  field_multigrid::Matrix a;  // Hermitian, both triangles stored
  Eigen::VectorXcd rhs;
  std::vector<double> mass;        // lumped vertex area per unknown
  std::vector<int> component;      // per unknown: a representative of its connected component
  std::vector<char> free_component;  // per unknown: no curve touches its component
  bool any_free = false;
};

// The rows of A in full storage (the multigrid sweeps whole rows): per
// unknown its diagonal, then a_uk for each coupling edge about its vertex, in
// circulator order; parallel edges between the same two vertices add up.
field_multigrid::Matrix assemble_rows(const TriMesh& mesh, const std::vector<int>& unknown,
                                      const std::vector<VertexHandle>& vertex_of, const std::vector<double>& diagonal,
                                      const std::vector<Complex>& coupling, const std::vector<char>& couples) {
  const int n = static_cast<int>(vertex_of.size());
  Eigen::Index count = n;
  for (int u = 0; u < n; ++u)
    for (auto h : mesh.voh_range(vertex_of[u])) count += couples[mesh.edge_handle(h).idx()];
  field_multigrid::Matrix a(n, n);
  a.resizeNonZeros(count);
  field_multigrid::RowWriter row(a);
  for (int u = 0; u < n; ++u) {
    row.begin_row();
    row.add(u, diagonal[u]);
    for (auto h : mesh.voh_range(vertex_of[u])) {
      const EdgeHandle e = mesh.edge_handle(h);
      if (!couples[e.idx()]) continue;
      const int k = unknown[mesh.to_vertex_handle(h).idx()];
      row.add(k, h == mesh.halfedge_handle(e, 0) ? coupling[e.idx()] : std::conj(coupling[e.idx()]));
    }
    row.end_row(u);
  }
  a.resizeNonZeros(row.entries());  // fewer when parallel edges merged
  return a;
}

using DirectSolver = Eigen::CholmodSimplicialLDLT<Eigen::SparseMatrix<Complex>, Eigen::Lower>;

// On components without a curve, the smallest eigenvector of A z = lambda M z
// by inverse power iterations x <- A^{-1} M x from a random start, normalised
// per component in the M norm, written into z there. solve(b, x) replaces x,
// the last iterate on entry, by A^{-1} b and returns false when it failed.
template <class Solve>
bool inverse_iterations(const System& system, const CrossFieldOptions& options, Solve&& solve, Eigen::VectorXcd& z) {
  const int n = static_cast<int>(z.size());
  std::mt19937 random(options.seed);
  std::uniform_real_distribution<double> uniform(-1, 1);
  Eigen::VectorXcd x = Eigen::VectorXcd::Zero(n), b(n);
  for (int u = 0; u < n; ++u)
    if (system.free_component[u]) {
      // Drawn in sequence: the order of a call's arguments is the compiler's.
      const double imaginary = uniform(random), real = uniform(random);
      x[u] = Complex(real, imaginary);
    }
  std::vector<double> norm2(n);
  for (int iteration = 0; iteration < options.power_iterations; ++iteration) {
    for (int u = 0; u < n; ++u) b[u] = x[u] * system.mass[u];
    if (!solve(b, x)) return false;
    std::fill(norm2.begin(), norm2.end(), 0.0);
    for (int u = 0; u < n; ++u) norm2[system.component[u]] += system.mass[u] * std::norm(x[u]);
    for (int u = 0; u < n; ++u) {
      const double s = norm2[system.component[u]];
      if (s > 0) x[u] /= std::sqrt(s);
    }
  }
  for (int u = 0; u < n; ++u)
    if (system.free_component[u]) z[u] = x[u];
  return true;
}

// The Dirichlet solution by the direct solver, and the eigenvectors of the
// components without a curve with the same factorization.
Eigen::VectorXcd direct_solution(const System& system, const CrossFieldOptions& options) {
  // CHOLMOD's simplicial LDL^T with its AMD ordering: on these meshes its
  // ordering is several times faster than Eigen's and its factorization
  // about 1.6 times; the supernodes are too small for the supernodal one.
  DirectSolver solver;
  solver.cholmod().nmethods = 1;
  solver.cholmod().method[0].ordering = CHOLMOD_AMD;
  solver.compute(Eigen::SparseMatrix<Complex>(system.a));
  if (solver.info() != Eigen::Success) throw MeshingError("cross-field: the factorization failed");
  Eigen::VectorXcd z = solver.solve(system.rhs);
  if (system.any_free)
    inverse_iterations(system, options, [&](const Eigen::VectorXcd& b, Eigen::VectorXcd& x) {
      x = solver.solve(b);
      return true;
    }, z);
  return z;
}

// Iterates that span the warm start of an inverse iteration by the multigrid.
constexpr std::size_t kWarmBasis = 4;

// The same by multigrid-preconditioned conjugate gradients on the hierarchy
// of A. False when a solve did not converge. An inverse iteration A y = M x
// starts from the Galerkin solution in the span of the last kWarmBasis
// iterates (x alone would give x / lambda, lambda its Rayleigh quotient): the
// iterates converge slowly (the low eigenvalues of a torus lie close), so
// they are mostly a few slow modes that this span nearly holds: on the 100k
// torus the later solves take 4-6 CG iterations instead of 10-11 from
// x / lambda, 146 in all instead of 215.
bool multigrid_solution(const field_multigrid::Hierarchy& hierarchy, const System& system,
                        const CrossFieldOptions& options, Eigen::VectorXcd& z, int& iterations) {
  auto solve = [&](const Eigen::VectorXcd& b, Eigen::VectorXcd& x) {
    const field_multigrid::SolveResult result =
        field_multigrid::conjugate_gradients(hierarchy, b, x, options.tolerance, options.max_iterations);
    iterations += result.iterations;
    return result.converged;
  };
  if (!solve(system.rhs, z)) return false;
  if (!system.any_free) return true;
  std::vector<Eigen::VectorXcd> basis, image;  // the last iterates, and A times them
  Eigen::MatrixXcd kept;  // basis[i].dot(image[j]) of the iterates kept from the last call
  return inverse_iterations(system, options, [&](const Eigen::VectorXcd& b, Eigen::VectorXcd& x) {
    if (basis.size() == kWarmBasis) {
      basis.erase(basis.begin());
      image.erase(image.begin());
      kept = kept.bottomRightCorner(kWarmBasis - 1, kWarmBasis - 1).eval();
    }
    basis.push_back(x);
    image.push_back(hierarchy.matrix() * x);
    const int m = static_cast<int>(basis.size());
    // Only the new iterate's row and column are new (each a pass over n).
    Eigen::MatrixXcd projected(m, m);
    projected.topLeftCorner(m - 1, m - 1) = kept;
    Eigen::VectorXcd load(m);
    for (int i = 0; i < m; ++i) {
      projected(i, m - 1) = basis[i].dot(image[m - 1]);
      if (i < m - 1) projected(m - 1, i) = basis[m - 1].dot(image[i]);
      load[i] = basis[i].dot(b);
    }
    kept = projected;
    // Consecutive iterates are nearly parallel: a rank-revealing solve.
    Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXcd> decomposition;
    decomposition.setThreshold(1e-10);
    const Eigen::VectorXcd coefficients = decomposition.compute(projected).solve(load);
    x.setZero();
    for (int i = 0; i < m; ++i) x += coefficients[i] * basis[i];
    return solve(b, x);
  }, z);
}

}  // namespace

Cross CrossField::cross_at(FaceHandle f, const Vec3& bary) const {
  const FaceCrosses& fc = faces_[f.idx()];
  // Circulator vertex k is the from-vertex of halfedge k + 1 (FaceCrosses::u).
  const Complex u = bary[0] * fc.u[1] + bary[1] * fc.u[2] + bary[2] * fc.u[0];
  const double l = std::sqrt(std::norm(u));
  Cross cross;
  if (!(l > 1e-12 * (std::fabs(bary[0]) + std::fabs(bary[1]) + std::fabs(bary[2])))) {
    cross.first = fc.e;  // at a zero of the interpolant every direction is as good
    cross.second = fc.b;
    return cross;
  }
  const Complex r = fourth_root(u / l);
  cross.first = r.real() * fc.e + r.imag() * fc.b;
  cross.second = r.real() * fc.b - r.imag() * fc.e;  // n x first
  return cross;
}

int CrossField::index4_sum() const {
  int sum = 0;
  for (const Singularity& s : singularities_) sum += s.index4;
  return sum;
}

CrossField CrossField::from_directions(const Model& model, const Geometry& g, std::vector<Vec3> directions) {
  const TriMesh& mesh = model.mesh;
  if (directions.size() != mesh.n_vertices())
    throw MeshingError("cross-field: " + std::to_string(directions.size()) + " directions for " +
                       std::to_string(mesh.n_vertices()) + " vertices");
  CrossField field;
  field.direction_ = std::move(directions);
  field.faces_.resize(mesh.n_faces());
  for (auto f : mesh.faces()) {
    if (f.deleted()) continue;
    CrossField::FaceCrosses& fc = field.faces_[f.idx()];
    HalfedgeHandle h = mesh.halfedge_handle(f);
    const Frame frame = frame_of(g.face_normal[f.idx()], halfedge_direction(mesh, h));
    fc.e = frame.e, fc.b = frame.b, fc.n = frame.n;
    for (int k = 0; k < 3; ++k, h = mesh.next_halfedge_handle(h)) {
      const VertexHandle v = mesh.from_vertex_handle(h);
      if (g.on_feature[v.idx()]) {
        fc.u[k] = feature_corner_cross(model, h, frame);
        continue;
      }
      const Vec3 d = rotate_minimal(field.direction_[v.idx()], g.vertex_normal[v.idx()], frame.n);
      const Complex u = power4(d, frame);
      fc.u[k] = u == 0.0 ? 1.0 : u;
    }
  }
  field.singularities_ = find_singularities(model, field, g.on_feature);
  return field;
}

CrossField cross_field_from_directions(const Model& model, std::vector<Vec3> directions) {
  return CrossField::from_directions(model, field_geometry::geometry_of(model), std::move(directions));
}

CrossField compute_cross_field(const Model& model, const CrossFieldOptions& options) {
  const TriMesh& mesh = model.mesh;
  if (mesh.n_faces() == 0) throw InputError("cross-field: the model has no face");
  const Geometry g = field_geometry::geometry_of(model);

  // Unknowns: the free vertices (on no curve), each with its vertex frame.
  std::vector<int> unknown(mesh.n_vertices(), -1);
  std::vector<VertexHandle> vertex_of;
  std::vector<Frame> frame;
  for (auto v : mesh.vertices()) {
    if (v.deleted() || g.on_feature[v.idx()] || mesh.is_isolated(v)) continue;
    unknown[v.idx()] = static_cast<int>(vertex_of.size());
    vertex_of.push_back(v);
    frame.push_back(frame_of(g.vertex_normal[v.idx()], halfedge_direction(mesh, v.halfedge())));
  }
  const int n = static_cast<int>(vertex_of.size());

  // Per edge between two unknowns, a_ij with i, j the ends of its first halfedge.
  std::vector<Complex> coupling(mesh.n_edges(), 0.0);
  std::vector<char> couples(mesh.n_edges(), 0);
  Eigen::VectorXcd rhs = Eigen::VectorXcd::Zero(n);
  std::vector<double> diagonal(n, 0.0);
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<char> constrained(n, 0);  // per unknown, then per component root
  for (auto e : mesh.edges()) {
    if (e.deleted() || is_feature(model, e)) continue;
    const HalfedgeHandle h = mesh.halfedge_handle(e, 0);
    const VertexHandle vi = mesh.from_vertex_handle(h), vj = mesh.to_vertex_handle(h);
    const int i = unknown[vi.idx()], j = unknown[vj.idx()];
    if (i < 0 && j < 0) continue;
    // The edge plane: the mean of the two face normals, first axis along the edge.
    const Vec3 n0 = g.face_normal[mesh.face_handle(h).idx()];
    const Vec3 n1 = g.face_normal[mesh.face_handle(mesh.opposite_halfedge_handle(h)).idx()];
    const Vec3 ne = unit_or(n0 + n1, n0);
    const Frame edge_frame = frame_of(ne, halfedge_direction(mesh, h));
    // q_v: vertex v's frame axis carried into the edge plane, as e^{4i beta}.
    auto carried = [&](int u) { return power4(rotate_minimal(frame[u].e, frame[u].n, ne), edge_frame); };
    const double w = edge_weight(mesh, e);
    if (i >= 0 && j >= 0) {
      // w |q_j z_j - q_i z_i|^2: z_j ~ r z_i with r = q_i conj(q_j).
      const Complex r = times(carried(i), std::conj(carried(j)));
      diagonal[i] += w, diagonal[j] += w;
      coupling[e.idx()] = -w * std::conj(r);
      couples[e.idx()] = 1;
      parent[find_root(parent, i)] = find_root(parent, j);
      continue;
    }
    // One end on a curve: its sector constraint c, seen in the edge plane,
    // w |q_u z_u - c|^2 goes to the right-hand side.
    const int u = i >= 0 ? i : j;
    const HalfedgeHandle from_fixed = i >= 0 ? mesh.opposite_halfedge_handle(h) : h;
    const Complex c = sector_cross(model, first_feature(model, from_fixed, true),
                                   first_feature(model, from_fixed, false), edge_frame);
    diagonal[u] += w;
    rhs[u] += w * times(std::conj(carried(u)), c);
    constrained[u] = 1;
  }

  // Components no curve touches have no Dirichlet value: their smallest
  // eigenvector (A z = lambda M z) is the smoothest field. A tiny shift by the
  // lumped mass keeps their block positive definite.
  System system;
  system.mass.assign(n, 0.0);
  for (auto f : mesh.faces())
    if (!f.deleted())
      for (auto v : f.vertices())
        if (unknown[v.idx()] >= 0) system.mass[unknown[v.idx()]] += g.face_area[f.idx()] / 3;
  std::vector<char> component_constrained(n, 0);
  for (int u = 0; u < n; ++u)
    if (constrained[u]) component_constrained[find_root(parent, u)] = 1;
  const double total_diagonal = std::accumulate(diagonal.begin(), diagonal.end(), 0.0);
  const double total_mass = std::accumulate(system.mass.begin(), system.mass.end(), 0.0);
  const double shift = total_mass > 0 ? 1e-8 * total_diagonal / total_mass : 0.0;
  system.component.resize(n);
  system.free_component.resize(n);
  for (int u = 0; u < n; ++u) {
    system.component[u] = find_root(parent, u);
    system.free_component[u] = !component_constrained[system.component[u]];
    system.any_free |= system.free_component[u] != 0;
    diagonal[u] += system.free_component[u] ? shift * system.mass[u] : 0.0;
  }
  system.rhs = std::move(rhs);

  Eigen::VectorXcd z = Eigen::VectorXcd::Zero(n);
  CrossFieldSolve report;
  report.unknowns = n;
  if (n > 0) {
    system.a = assemble_rows(mesh, unknown, vertex_of, diagonal, coupling, couples);
    bool solved = false;
    if (options.solver == CrossFieldSolver::multigrid && n >= options.multigrid_min_unknowns) {
      const field_multigrid::Hierarchy hierarchy(std::move(system.a));  // its matrix() serves the CG
      solved = hierarchy.valid() && multigrid_solution(hierarchy, system, options, z, report.iterations);
      if (!solved) system.a = hierarchy.matrix();  // back for the direct solve (rare)
      report.solver = CrossFieldSolver::multigrid;
      report.fell_back = !solved;
    }
    if (!solved) {
      report.solver = CrossFieldSolver::direct;
      z = direct_solution(system, options);
    }
    if (!z.allFinite()) throw MeshingError("cross-field: the solve gave non-finite values");
  }

  std::vector<Vec3> directions(mesh.n_vertices(), Vec3(1, 0, 0));
  for (auto v : mesh.vertices()) {
    if (v.deleted()) continue;
    if (g.on_feature[v.idx()]) {
      directions[v.idx()] = feature_direction(model, v);
      continue;
    }
    const int u = unknown[v.idx()];
    if (u < 0) continue;  // an isolated vertex: no tangent plane
    const double l = std::abs(z[u]);
    const Complex r = l > 0 ? fourth_root(z[u] / l) : Complex(1, 0);
    directions[v.idx()] = r.real() * frame[u].e + r.imag() * frame[u].b;
  }
  CrossField field = CrossField::from_directions(model, g, std::move(directions));
  field.solve_ = report;
  return field;
}

}  // namespace lq

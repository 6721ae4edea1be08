#include "quad/quad_pair.hpp"

#include <algorithm>
#include <random>
#include <string>
#include <tuple>
#include <utility>

#include "core/error.hpp"

namespace lq {
namespace {

constexpr int kNone = Model::kNone;
// One round of Steiner splits removes every monochromatic triangle (each split
// vertex takes the label opposite to the edge it splits, so none of the new
// triangles is monochromatic); the extra rounds only guard that argument.
constexpr int kMaxSteinerRounds = 3;

// A curve edge counted once over its sheets: its model vertices and one sheet's edge.
struct CurveEdge {
  int a, b, curve;
  EdgeHandle edge;
};

// The graph of curve edges on model vertices.
struct CurveGraph {
  std::vector<CurveEdge> edges;
  std::vector<std::vector<int>> incident;  // per model vertex: indices into edges
  int other(int e, int v) const { return edges[e].a == v ? edges[e].b : edges[e].a; }
};

CurveGraph curve_graph(const Model& model) {
  CurveGraph graph;
  for (auto e : model.mesh.edges()) {
    if (!model.is_curve(e)) continue;
    int a = model.model_vertex(e.v0()), b = model.model_vertex(e.v1());
    if (a > b) std::swap(a, b);
    graph.edges.push_back({a, b, model.curve(e), e});
  }
  auto key = [](const CurveEdge& x) { return std::make_pair(x.a, x.b); };
  std::sort(graph.edges.begin(), graph.edges.end(),
            [&](const CurveEdge& x, const CurveEdge& y) { return key(x) < key(y); });
  graph.edges.erase(std::unique(graph.edges.begin(), graph.edges.end(),
                                [&](const CurveEdge& x, const CurveEdge& y) { return key(x) == key(y); }),
                    graph.edges.end());
  graph.incident.assign(model.num_model_vertices, {});
  for (int i = 0; i < static_cast<int>(graph.edges.size()); ++i) {
    graph.incident[graph.edges[i].a].push_back(i);
    graph.incident[graph.edges[i].b].push_back(i);
  }
  return graph;
}

// One copy of every model vertex (invalid for a model vertex without any).
std::vector<VertexHandle> model_vertex_copies(const Model& model) {
  std::vector<VertexHandle> copy(model.num_model_vertices);
  for (auto v : model.mesh.vertices()) copy[model.model_vertex(v)] = v;
  return copy;
}

// Pairing needs every open boundary and every surface boundary on a curve:
// those are the edges that must never be removed.
void check_input(const Model& model) {
  const TriMesh& mesh = model.mesh;
  for (auto e : mesh.edges()) {
    if (model.is_curve(e)) continue;
    if (mesh.is_boundary(e))
      throw InputError("pair_triangles: open boundary edge " + std::to_string(e.idx()) +
                       " is not on a curve (classify the model first)");
    if (model.surface(e.h0().face()) != model.surface(e.h1().face()))
      throw InputError("pair_triangles: edge " + std::to_string(e.idx()) +
                       " between two surfaces is not on a curve (classify the model first)");
  }
  for (auto v : mesh.vertices()) {
    const int l = model.label(v);
    if (l != kNone && l != 0 && l != 1)
      throw InputError("pair_triangles: vertex " + std::to_string(v.idx()) + " has label " +
                       std::to_string(l) + " (labels are 0, 1 or none)");
  }
}

bool curve_labels_alternate(const Model& model, const CurveGraph& graph,
                            const std::vector<VertexHandle>& copy) {
  for (const CurveEdge& e : graph.edges) {
    const int la = model.label(copy[e.a]), lb = model.label(copy[e.b]);
    if (la == kNone || lb == kNone || la == lb) return false;
  }
  return true;
}

// Splits the longest edge of every odd curve segment at its midpoint. A
// segment runs between corners, branch points of the curve graph and points
// where the curve id changes, so every curve and every cycle of curve edges is
// a union of segments: once they are all even, alternating labels exist.
int make_curves_even(Model& model) {
  const CurveGraph graph = curve_graph(model);
  const std::vector<VertexHandle> copy = model_vertex_copies(model);
  auto is_break = [&](int v) {
    const std::vector<int>& inc = graph.incident[v];
    return inc.size() != 2 || model.is_corner(copy[v]) ||
           graph.edges[inc[0]].curve != graph.edges[inc[1]].curve;
  };
  std::vector<char> done(graph.edges.size(), 0);
  std::vector<EdgeHandle> longest_of_odd;
  auto walk_segment = [&](int start, int first) {
    int count = 0, longest = first, v = start, e = first;
    double longest_length = -1.0;
    for (std::size_t step = 0; step < graph.edges.size(); ++step) {
      done[e] = 1;
      ++count;
      const double length = model.mesh.calc_edge_length(graph.edges[e].edge);
      if (length > longest_length) longest_length = length, longest = e;
      v = graph.other(e, v);
      if (is_break(v)) break;
      const std::vector<int>& inc = graph.incident[v];
      const int next = inc[0] == e ? inc[1] : inc[0];
      if (done[next]) break;  // back at the start of a loop
      e = next;
    }
    if (count % 2) longest_of_odd.push_back(graph.edges[longest].edge);
  };
  for (int v = 0; v < model.num_model_vertices; ++v)
    if (copy[v].is_valid() && is_break(v))
      for (int e : graph.incident[v])
        if (!done[e]) walk_segment(v, e);
  // What is left are loops without any break point.
  for (int e = 0; e < static_cast<int>(graph.edges.size()); ++e)
    if (!done[e]) walk_segment(graph.edges[e].a, e);

  for (EdgeHandle e : longest_of_odd) {
    const TriMesh& mesh = model.mesh;
    split_edge(model, e, 0.5 * (mesh.point(mesh.from_vertex_handle(mesh.halfedge_handle(e, 0))) +
                                mesh.point(mesh.to_vertex_handle(mesh.halfedge_handle(e, 0)))));
  }
  return static_cast<int>(longest_of_odd.size());
}

// A curve vertex m whose fan between two curve edges (a-m, m-b) holds a single
// interior edge m-c: were c labeled like m, edge m-c would pair the fan's two
// triangles into one quad with a straight angle at m (a flat boundary quad);
// labeled like a and b, m gets two quads there instead, the regular valence on
// a straight curve. Curve Steiner points are always such vertices. A c whose
// label was random gets the other label; a c whose label is fixed (on a curve,
// or given) has m-c split instead, the new vertex taking the other label.
// Returns the number of relabeled vertices and of splits.
std::pair<int, int> fix_single_edge_fans(Model& model, const std::vector<char>& random_label) {
  const TriMesh& mesh = model.mesh;
  int relabeled = 0;
  std::vector<EdgeHandle> to_split;
  for (auto m : mesh.vertices()) {
    if (model.is_corner(m) || model.label(m) == kNone) continue;
    // Start at a curve edge; walk the fan counter-clockwise, counting interior edges.
    HalfedgeHandle start;
    for (auto h : mesh.voh_range(m))
      if (model.is_curve(h.edge())) start = h;
    if (!start.is_valid()) continue;
    HalfedgeHandle h = start, single;
    int interior = 0;
    for (std::size_t step = 0; step <= mesh.valence(m); ++step) {
      if (mesh.is_boundary(h)) break;  // the fan ends at an open boundary (a curve edge)
      h = mesh.next_halfedge_handle(mesh.opposite_halfedge_handle(h));
      if (model.is_curve(mesh.edge_handle(h))) {
        if (interior == 1) {
          const VertexHandle c = mesh.to_vertex_handle(single);
          if (model.label(c) == model.label(m)) {
            if (random_label[model.model_vertex(c)]) {
              model.set_label(c, 1 - model.label(m));
              ++relabeled;
            } else {
              to_split.push_back(mesh.edge_handle(single));
            }
          }
        }
        interior = 0;
        if (h == start) break;
      } else {
        ++interior;
        single = h;
      }
    }
  }
  std::sort(to_split.begin(), to_split.end());
  to_split.erase(std::unique(to_split.begin(), to_split.end()), to_split.end());
  for (EdgeHandle e : to_split) {
    const VertexHandle a = mesh.from_vertex_handle(mesh.halfedge_handle(e, 0));
    const VertexHandle v = split_edge(model, e, mesh.calc_edge_midpoint(e));
    model.set_label(v, 1 - model.label(a));
  }
  return {relabeled, static_cast<int>(to_split.size())};
}

// Two-colors the curve graph by a breadth-first sweep, starting each connected
// part at a corner when it has one (paper, Fig. 8: color the boundary first).
void label_curves(Model& model) {
  const CurveGraph graph = curve_graph(model);
  const std::vector<VertexHandle> copy = model_vertex_copies(model);
  std::vector<int> label(model.num_model_vertices, kNone);
  std::vector<int> seeds, queue;
  for (int v = 0; v < model.num_model_vertices; ++v)
    if (!graph.incident[v].empty() && model.is_corner(copy[v])) seeds.push_back(v);
  for (int v = 0; v < model.num_model_vertices; ++v)
    if (!graph.incident[v].empty()) seeds.push_back(v);
  for (int seed : seeds) {
    if (label[seed] != kNone) continue;
    label[seed] = 0;
    queue.assign(1, seed);
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const int v = queue[q];
      for (int e : graph.incident[v]) {
        const int w = graph.other(e, v);
        if (label[w] == kNone) {
          label[w] = 1 - label[v];
          queue.push_back(w);
        } else if (label[w] == label[v]) {
          throw MeshingError("pair_triangles: odd cycle of curve edges through model vertex " +
                             std::to_string(v) + " after making the curves even");
        }
      }
    }
  }
  for (int v = 0; v < model.num_model_vertices; ++v)
    if (label[v] != kNone) model.set_label(copy[v], label[v]);
}

bool is_monochromatic(const Model& model, FaceHandle f) {
  auto h = model.mesh.halfedge_handle(f);
  const int l = model.label(model.mesh.to_vertex_handle(h));
  h = model.mesh.next_halfedge_handle(h);
  if (model.label(model.mesh.to_vertex_handle(h)) != l) return false;
  h = model.mesh.next_halfedge_handle(h);
  return model.label(model.mesh.to_vertex_handle(h)) == l;
}

int count_monochromatic(const Model& model) {
  int n = 0;
  for (auto f : model.mesh.faces()) n += is_monochromatic(model, f);
  return n;
}

// Monochromatic triangles around a model vertex (all its copies): now, and
// with its label flipped.
std::pair<int, int> monochromatic_around(const Model& model, VertexHandle v) {
  const int l = model.label(v);
  int now = 0, flipped = 0;
  model.for_each_copy(v, [&](VertexHandle c) {
    for (auto h : model.mesh.voh_range(c)) {
      if (h.is_boundary()) continue;
      const int l1 = model.label(h.to()), l2 = model.label(h.next().to());
      now += (l1 == l && l2 == l);
      flipped += (l1 == 1 - l && l2 == 1 - l);
    }
  });
  return {now, flipped};
}

// Section 5.1: flip a label when that strictly lowers the number of
// monochromatic triangles around the vertex, sweep until nothing flips.
void smooth_labels(Model& model, const std::vector<VertexHandle>& smoothable, int max_sweeps, PairReport& report) {
  for (int sweep = 0; sweep < max_sweeps; ++sweep) {
    ++report.smoothing_sweeps;
    int flips = 0;
    for (VertexHandle v : smoothable) {
      const auto [now, flipped] = monochromatic_around(model, v);
      if (flipped < now) {
        model.set_label(v, 1 - model.label(v));
        ++flips;
      }
    }
    report.label_flips += flips;
    if (flips == 0) break;
  }
}

// Splits e at its midpoint; the new vertex takes the label opposite to e's ends.
void split_with_opposite_label(Model& model, EdgeHandle e) {
  const TriMesh& mesh = model.mesh;
  const VertexHandle a = mesh.from_vertex_handle(mesh.halfedge_handle(e, 0));
  const VertexHandle b = mesh.to_vertex_handle(mesh.halfedge_handle(e, 0));
  // A curve edge alternates, so it never bounds a monochromatic triangle.
  if (model.is_curve(e) || mesh.is_boundary(e))
    throw MeshingError("pair_triangles: monochromatic triangle on curve edge " + std::to_string(e.idx()));
  const VertexHandle v = split_edge(model, e, 0.5 * (mesh.point(a) + mesh.point(b)));
  model.set_label(v, 1 - model.label(a));
}

// Algorithm 3, lines 1-11: split the shared edge of adjacent monochromatic
// triangles, then the longest edge of every isolated one.
void split_monochromatic(Model& model, PairReport& report) {
  TriMesh& mesh = model.mesh;
  std::vector<char> used;  // per face: already split in this round
  auto is_used = [&](FaceHandle f) { return f.idx() < static_cast<int>(used.size()) && used[f.idx()]; };
  auto mark = [&](FaceHandle f) {
    if (f.idx() >= static_cast<int>(used.size())) used.resize(mesh.n_faces(), 0);
    used[f.idx()] = 1;
  };
  auto available = [&](FaceHandle f) { return f.is_valid() && !is_used(f) && is_monochromatic(model, f); };

  for (int round = 0; round < kMaxSteinerRounds; ++round) {
    std::vector<FaceHandle> flagged;
    for (auto f : mesh.faces())
      if (is_monochromatic(model, f)) flagged.push_back(f);
    if (flagged.empty()) return;
    used.assign(mesh.n_faces(), 0);
    // Splits change only the two faces of the split edge: re-check before each one.
    for (FaceHandle f : flagged) {
      if (!available(f)) continue;
      for (auto h : mesh.fh_range(f)) {
        const FaceHandle g = h.opp().face();
        if (!available(g)) continue;
        split_with_opposite_label(model, h.edge());
        mark(f), mark(g);
        ++report.pair_splits;
        break;
      }
    }
    for (FaceHandle f : flagged) {
      if (!available(f)) continue;
      HalfedgeHandle longest;
      double longest_length = -1.0;
      for (auto h : mesh.fh_range(f))
        if (const double length = mesh.calc_edge_length(h); length > longest_length)
          longest_length = length, longest = h;
      const FaceHandle g = mesh.opposite_face_handle(longest);
      split_with_opposite_label(model, mesh.edge_handle(longest));
      mark(f), mark(g);
      ++report.isolated_splits;
    }
  }
  if (const int left = count_monochromatic(model); left > 0)
    throw MeshingError("pair_triangles: " + std::to_string(left) + " monochromatic triangles left after " +
                       std::to_string(kMaxSteinerRounds) + " rounds of Steiner points");
}

// Algorithm 3, lines 12-16: every triangle has exactly one same-label edge;
// the two triangles of each such edge form the quad (a, d, b, c).
std::vector<std::vector<VertexHandle>> same_label_pairs(const Model& model) {
  const TriMesh& mesh = model.mesh;
  std::vector<std::vector<VertexHandle>> quads;
  for (auto f : mesh.faces()) {
    HalfedgeHandle same;
    int count = 0;
    for (auto h : mesh.fh_range(f))
      if (model.label(h.from()) == model.label(h.to())) same = h, ++count;
    if (count != 1)
      throw MeshingError("pair_triangles: triangle " + std::to_string(f.idx()) + " has " +
                         std::to_string(count) + " same-label edges");
    if (model.is_curve(mesh.edge_handle(same)))
      throw MeshingError("pair_triangles: curve edge " + std::to_string(mesh.edge_handle(same).idx()) +
                         " has equal labels");
    const HalfedgeHandle opp = mesh.opposite_halfedge_handle(same);
    // The other triangle's only same-label edge is this one: each pair is met twice.
    if (mesh.face_handle(opp).idx() < f.idx()) continue;
    quads.push_back({mesh.from_vertex_handle(same), mesh.to_vertex_handle(mesh.next_halfedge_handle(opp)),
                     mesh.to_vertex_handle(same), mesh.to_vertex_handle(mesh.next_halfedge_handle(same))});
  }
  return quads;
}

}  // namespace

QuadModel pair_triangles(Model& model, const PairOptions& options, PairReport* report_out) {
  PairReport report;
  check_input(model);

  const CurveGraph graph = curve_graph(model);
  const bool keep_curve_labels = curve_labels_alternate(model, graph, model_vertex_copies(model));
  report.curve_labels_kept = keep_curve_labels && !graph.edges.empty();
  if (!keep_curve_labels) {
    report.curve_steiner_points = make_curves_even(model);
    if (report.curve_steiner_points > 0) update_curves(model);
    label_curves(model);
  }

  // Interior vertices: given labels stay, the others are drawn at random.
  const CurveGraph even_graph = curve_graph(model);
  std::mt19937 rng(options.seed);
  std::vector<VertexHandle> smoothable;
  std::vector<char> random_label(model.num_model_vertices, 0);
  for (VertexHandle v : model_vertex_copies(model)) {
    if (!v.is_valid() || !even_graph.incident[model.model_vertex(v)].empty()) continue;
    if (model.label(v) == kNone) {
      model.set_label(v, static_cast<int>(rng() & 1u));
      ++report.random_labels;
      random_label[model.model_vertex(v)] = 1;
      smoothable.push_back(v);
    } else if (options.smooth_given_labels) {
      smoothable.push_back(v);
    }
  }

  report.monochromatic_before = count_monochromatic(model);
  smooth_labels(model, smoothable, options.max_smoothing_sweeps, report);
  report.monochromatic_after_smoothing = count_monochromatic(model);
  std::tie(report.fan_labels_adjusted, report.fan_splits) = fix_single_edge_fans(model, random_label);

  split_monochromatic(model, report);
  report.steiner_points = report.pair_splits + report.isolated_splits + report.fan_splits;

  const std::vector<std::vector<VertexHandle>> quads = same_label_pairs(model);
  for (auto f : model.mesh.faces()) report.triangles += f.is_valid();
  report.quads = static_cast<int>(quads.size());
  if (2 * report.quads != report.triangles)
    throw MeshingError("pair_triangles: " + std::to_string(report.quads) + " quads from " +
                       std::to_string(report.triangles) + " triangles");
  QuadModel quad = make_poly_model(model, quads);
  update_curves(quad);
  if (report_out) *report_out = report;
  return quad;
}

}  // namespace lq

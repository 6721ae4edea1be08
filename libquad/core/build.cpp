#include "core/build.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <unordered_map>

#include "core/error.hpp"

namespace lq {
namespace {

struct Face {
  std::vector<int> v;
  int surface;
};

// Union-find with path halving.
struct DisjointSets {
  std::vector<int> parent;
  explicit DisjointSets(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(int a, int b) { parent[find(a)] = find(b); }
};

// The two points of an edge key, smaller first.
std::pair<int, int> edge_ends(std::uint64_t key) {
  return {static_cast<int>(key >> 32), static_cast<int>(key & 0xffffffffu)};
}

// One entry per face side: its undirected key, the face and the side's index in it.
struct Side {
  std::uint64_t key;
  int face, index;
};

std::vector<Side> sorted_sides(const std::vector<Face>& faces) {
  std::vector<Side> sides;
  for (int f = 0; f < static_cast<int>(faces.size()); ++f) {
    const auto& v = faces[f].v;
    for (int i = 0; i < static_cast<int>(v.size()); ++i)
      sides.push_back({edge_key(v[i], v[(i + 1) % v.size()]), f, i});
  }
  std::sort(sides.begin(), sides.end(), [](const Side& a, const Side& b) {
    return a.key != b.key ? a.key < b.key : a.face < b.face;
  });
  return sides;
}

// Maps every point to its welded representative (exact, or within `tolerance` on a grid).
std::vector<int> weld(const std::vector<Vec3>& points, double tolerance, int& merged) {
  std::vector<int> order(points.size());
  std::iota(order.begin(), order.end(), 0);
  std::vector<int> target(points.size());
  std::iota(target.begin(), target.end(), 0);
  merged = 0;
  if (tolerance <= 0) {
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      const Vec3 &p = points[a], &q = points[b];
      return std::tie(p[0], p[1], p[2], a) < std::tie(q[0], q[1], q[2], b);
    });
    for (std::size_t i = 1; i < order.size(); ++i)
      if (points[order[i]] == points[order[i - 1]]) {
        target[order[i]] = target[order[i - 1]];
        ++merged;
      }
    return target;
  }
  // Grid of cell size `tolerance`: near points are in the same or a neighbouring cell.
  auto cell = [&](const Vec3& p, int d) { return static_cast<std::int64_t>(std::floor(p[d] / tolerance)); };
  auto key = [](std::int64_t x, std::int64_t y, std::int64_t z) {
    return static_cast<std::uint64_t>((x * 73856093) ^ (y * 19349663) ^ (z * 83492791));
  };
  std::unordered_multimap<std::uint64_t, int> grid;
  grid.reserve(points.size());
  DisjointSets sets(points.size());
  for (int i = 0; i < static_cast<int>(points.size()); ++i) {
    const std::int64_t cx = cell(points[i], 0), cy = cell(points[i], 1), cz = cell(points[i], 2);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          auto range = grid.equal_range(key(cx + dx, cy + dy, cz + dz));
          for (auto it = range.first; it != range.second; ++it)
            if ((points[it->second] - points[i]).norm() <= tolerance) sets.unite(i, it->second);
        }
    grid.emplace(key(cx, cy, cz), i);
  }
  for (int i = 0; i < static_cast<int>(points.size()); ++i) {
    target[i] = sets.find(i);
    if (target[i] != i) ++merged;
  }
  return target;
}

double twice_area(const Vec3& a, const Vec3& b, const Vec3& c) { return ((b - a) % (c - a)).norm(); }

// Removes zero-area triangles. Where the triangle's middle vertex lies on its
// longest edge, the faces across that edge are split there first, so that the
// surface stays closed (a T-junction repair).
void remove_degenerate_triangles(std::vector<Face>& faces, const std::vector<Vec3>& p,
                                 double ratio, BuildReport& report) {
  for (int round = 0; round < 8; ++round) {
    std::vector<char> degenerate(faces.size(), 0);
    bool any = false;
    for (std::size_t f = 0; f < faces.size(); ++f) {
      const auto& v = faces[f].v;
      if (v.size() != 3) continue;
      double longest = 0;
      for (int i = 0; i < 3; ++i) longest = std::max(longest, (p[v[i]] - p[v[(i + 1) % 3]]).sqrnorm());
      if (twice_area(p[v[0]], p[v[1]], p[v[2]]) <= ratio * longest) degenerate[f] = any = true;
    }
    if (!any) return;
    const std::vector<Side> sides = sorted_sides(faces);
    auto faces_on = [&](int a, int b) {
      const std::uint64_t k = edge_key(a, b);
      auto it = std::lower_bound(sides.begin(), sides.end(), k,
                                 [](const Side& s, std::uint64_t key) { return s.key < key; });
      std::vector<const Side*> out;
      for (; it != sides.end() && it->key == k; ++it) out.push_back(&*it);
      return out;
    };
    std::vector<char> touched(faces.size(), 0);
    std::vector<Face> added;
    for (std::size_t f = 0; f < faces.size(); ++f) {
      if (!degenerate[f] || touched[f]) continue;
      const auto v = faces[f].v;
      int longest = 0;
      for (int i = 1; i < 3; ++i)
        if ((p[v[i]] - p[v[(i + 1) % 3]]).sqrnorm() > (p[v[longest]] - p[v[(longest + 1) % 3]]).sqrnorm())
          longest = i;
      const int a = v[longest], b = v[(longest + 1) % 3], middle = v[(longest + 2) % 3];
      const bool distinct = a != b && b != middle && middle != a;
      std::vector<const Side*> across = distinct ? faces_on(a, b) : std::vector<const Side*>{};
      bool can_split = true;
      for (const Side* s : across)
        if (s->face != static_cast<int>(f) && (touched[s->face] || faces[s->face].v.size() != 3 || degenerate[s->face]))
          can_split = false;
      if (!can_split) continue;  // next round
      touched[f] = 1;
      faces[f].v.clear();
      ++report.degenerate_faces;
      for (const Side* s : across) {
        if (s->face == static_cast<int>(f)) continue;
        Face& g = faces[s->face];
        touched[s->face] = 1;
        // g = (x, y, o) with side (x, y) the edge {a, b}: split it at `middle`.
        const int x = g.v[s->index], y = g.v[(s->index + 1) % 3], o = g.v[(s->index + 2) % 3];
        added.push_back({{middle, y, o}, g.surface});
        g.v = {x, middle, o};
        ++report.t_junctions_fixed;
      }
    }
    faces.erase(std::remove_if(faces.begin(), faces.end(), [](const Face& g) { return g.v.empty(); }),
                faces.end());
    faces.insert(faces.end(), added.begin(), added.end());
  }
  // What is left after the bounded rounds is dropped.
  const std::size_t before = faces.size();
  faces.erase(std::remove_if(faces.begin(), faces.end(),
                             [&](const Face& g) {
                               if (g.v.size() != 3) return false;
                               const Vec3 &a = p[g.v[0]], &b = p[g.v[1]], &c = p[g.v[2]];
                               const double l = std::max({(a - b).sqrnorm(), (b - c).sqrnorm(), (c - a).sqrnorm()});
                               return twice_area(a, b, c) <= ratio * l;
                             }),
              faces.end());
  report.degenerate_faces += static_cast<int>(before - faces.size());
}

void remove_duplicate_faces(std::vector<Face>& faces, BuildReport& report) {
  std::vector<std::pair<std::vector<int>, int>> keys(faces.size());
  for (std::size_t f = 0; f < faces.size(); ++f) {
    keys[f] = {faces[f].v, static_cast<int>(f)};
    std::sort(keys[f].first.begin(), keys[f].first.end());
  }
  std::sort(keys.begin(), keys.end());
  std::vector<char> drop(faces.size(), 0);
  for (std::size_t i = 1; i < keys.size(); ++i)
    if (keys[i].first == keys[i - 1].first) drop[keys[i].second] = 1;
  std::size_t out = 0;
  for (std::size_t f = 0; f < faces.size(); ++f)
    if (!drop[f]) {
      if (out != f) faces[out] = std::move(faces[f]);
      ++out;
    }
  report.duplicate_faces += static_cast<int>(faces.size() - out);
  faces.resize(out);
}

// Directed use of side (a -> b) in a face, after the face's flip.
bool runs_forward(const Face& f, int index, bool flipped, int a) {
  const int from = f.v[index];
  return flipped ? from != a : from == a;
}

// Whether face f runs from a to b (its oriented vertex order, after the flips).
bool runs_from(const Face& f, int a, int b) {
  const auto it = std::find(f.v.begin(), f.v.end(), a);
  return it != f.v.end() && f.v[(it - f.v.begin() + 1) % f.v.size()] == b;
}

// A sheet through a non-manifold edge: two of the edge's sides whose faces one
// fan already joins at an end (the only two sides of the edge in that corner
// class), running opposite ways, are one sheet, so their corners at the other
// end are one vertex too. That vertex may in turn continue the sheet across
// the next edge of the curve: a worklist follows it, so that a sheet a curve
// split has cut into many edges reads back as the one sheet it was.
template <class CornerOf>
void continue_sheets(const std::vector<std::pair<int, int>>& nonmanifold, const std::vector<Side>& sides,
                     const std::vector<Face>& faces, DisjointSets& corners,
                     const CornerOf& corner_of) {
  std::unordered_multimap<int, int> edges_at;  // point -> its non-manifold edges
  for (int e = 0; e < static_cast<int>(nonmanifold.size()); ++e) {
    const auto [a, b] = edge_ends(sides[nonmanifold[e].first].key);
    edges_at.emplace(a, e);
    edges_at.emplace(b, e);
  }
  std::vector<int> work(nonmanifold.size());
  std::iota(work.begin(), work.end(), 0);
  while (!work.empty()) {
    const int e = work.back();
    work.pop_back();
    const auto [begin, end] = nonmanifold[e];
    const auto [a, b] = edge_ends(sides[begin].key);
    const int ends[2] = {a, b};
    for (int k = 0; k < 2; ++k) {
      const int here = ends[k], there = ends[1 - k];
      for (int i = begin; i < end; ++i)
        for (int j = i + 1; j < end; ++j) {
          const Side &s = sides[i], &t = sides[j];
          if (s.face == t.face) continue;
          const int cls = corners.find(corner_of(s.face, here));
          if (corners.find(corner_of(t.face, here)) != cls) continue;
          bool alone = true;  // no third side of the edge in this class
          for (int m = begin; m < end; ++m)
            if (m != i && m != j && corners.find(corner_of(sides[m].face, here)) == cls) alone = false;
          if (!alone || runs_from(faces[s.face], a, b) == runs_from(faces[t.face], a, b)) continue;
          const int s_there = corner_of(s.face, there), t_there = corner_of(t.face, there);
          if (corners.find(s_there) == corners.find(t_there)) continue;
          corners.unite(s_there, t_there);
          auto range = edges_at.equal_range(there);
          for (auto it = range.first; it != range.second; ++it)
            if (it->second != e) work.push_back(it->second);
        }
    }
  }
}

}  // namespace

std::vector<std::string> BuildReport::warnings() const {
  std::vector<std::string> out;
  auto add = [&](int n, const char* what) {
    if (n > 0) out.push_back(std::to_string(n) + " " + what);
  };
  add(welded_vertices, "coincident vertices welded");
  add(unused_vertices, "unused vertices dropped");
  add(polygons_triangulated, "polygons fan-triangulated");
  add(degenerate_faces, "zero-area faces removed");
  add(t_junctions_fixed, "faces split to close T-junctions");
  add(duplicate_faces, "duplicate faces removed");
  add(flipped_faces, "faces reoriented");
  add(nonmanifold_edges, "non-manifold edges (kept as shared curves)");
  add(vertex_copies, "vertex copies made to keep sheets manifold");
  return out;
}

template <class Mesh>
ModelT<Mesh> build_model(const MeshSoup& soup, const BuildOptions& options, BuildReport* report_out) {
  constexpr bool kTriangles = std::is_same<Mesh, TriMesh>::value;
  BuildReport report;
  const std::vector<Vec3>& points = soup.points;
  for (std::size_t i = 0; i < points.size(); ++i)
    for (int d = 0; d < 3; ++d)
      if (!std::isfinite(points[i][d]))
        throw InputError("vertex " + std::to_string(i + 1) + " has a non-finite coordinate");
  for (int v : soup.face_vertices)
    if (v < 0 || v >= static_cast<int>(points.size()))
      throw InputError("face index " + std::to_string(v + 1) + " is out of range (" +
                       std::to_string(points.size()) + " vertices)");

  const std::vector<int> target = weld(points, options.weld_tolerance, report.welded_vertices);

  // Faces on welded indices, consecutive repeats removed, polygons split for triangle meshes.
  std::vector<Face> faces;
  faces.reserve(soup.num_faces());
  for (std::size_t f = 0; f < soup.num_faces(); ++f) {
    Face face{{}, soup.face_surface.empty() ? ModelT<Mesh>::kNone : soup.face_surface[f]};
    for (std::size_t i = 0; i < soup.face_size(f); ++i) {
      const int v = target[soup.face(f)[i]];
      if (face.v.empty() || face.v.back() != v) face.v.push_back(v);
    }
    while (face.v.size() > 1 && face.v.front() == face.v.back()) face.v.pop_back();
    if (face.v.size() < 3) {
      ++report.degenerate_faces;
      continue;
    }
    if (kTriangles && face.v.size() > 3) {
      ++report.polygons_triangulated;
      for (std::size_t i = 1; i + 1 < face.v.size(); ++i)
        faces.push_back({{face.v[0], face.v[i], face.v[i + 1]}, face.surface});
    } else {
      faces.push_back(std::move(face));
    }
  }
  if (kTriangles) remove_degenerate_triangles(faces, points, options.degenerate_ratio, report);
  remove_duplicate_faces(faces, report);
  if (faces.empty()) throw InputError("no face with a non-zero area");

  // Sides shared by exactly two faces glue those faces; all other sides are cuts.
  const std::vector<Side> sides = sorted_sides(faces);
  std::vector<std::pair<int, int>> glued;  // indices into `sides` of the two uses
  std::vector<std::pair<int, int>> nonmanifold;  // [begin, end) in `sides` of an edge with 3+ uses
  for (std::size_t i = 0; i < sides.size();) {
    std::size_t j = i;
    while (j < sides.size() && sides[j].key == sides[i].key) ++j;
    if (j - i == 2 && sides[i].face != sides[i + 1].face) glued.push_back({int(i), int(i + 1)});
    if (j - i > 2) {
      ++report.nonmanifold_edges;
      nonmanifold.push_back({int(i), int(j)});
    }
    i = j;
  }

  // Consistent orientation by a breadth-first sweep over glued sides; a side
  // that cannot agree (a Moebius strip) becomes a cut.
  const int nf = static_cast<int>(faces.size());
  std::vector<std::vector<std::pair<int, int>>> neighbours(nf);  // (glue index, other face)
  for (int g = 0; g < static_cast<int>(glued.size()); ++g) {
    neighbours[sides[glued[g].first].face].push_back({g, sides[glued[g].second].face});
    neighbours[sides[glued[g].second].face].push_back({g, sides[glued[g].first].face});
  }
  std::vector<char> flip(nf, 0), seen(nf, 0), cut(glued.size(), 0);
  auto agree = [&](int g) {
    const Side &s = sides[glued[g].first], &t = sides[glued[g].second];
    const int a = faces[s.face].v[s.index];
    return runs_forward(faces[s.face], s.index, flip[s.face], a) !=
           runs_forward(faces[t.face], t.index, flip[t.face], a);
  };
  std::vector<int> queue, component;
  for (int seed = 0; seed < nf; ++seed) {
    if (seen[seed]) continue;
    component.clear();
    queue.assign(1, seed);
    seen[seed] = 1;
    bool closed = true;
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const int f = queue[q];
      component.push_back(f);
      if (neighbours[f].size() < faces[f].v.size()) closed = false;
      for (auto [g, other] : neighbours[f]) {
        if (!seen[other]) {
          seen[other] = 1;
          if (!agree(g)) flip[other] = 1;
          queue.push_back(other);
        } else if (!agree(g)) {
          cut[g] = 1;
          closed = false;
        }
      }
    }
    // Closed sheets face outwards; open ones keep the orientation most of their faces had.
    int flipped = 0;
    for (int f : component) flipped += flip[f];
    bool reverse = 2 * flipped > static_cast<int>(component.size());
    if (closed) {
      double volume = 0;
      for (int f : component) {
        const auto& v = faces[f].v;
        for (std::size_t i = 1; i + 1 < v.size(); ++i)
          volume += (points[v[0]] | (points[v[i]] % points[v[i + 1]])) * (flip[f] ? -1 : 1);
      }
      reverse = volume < 0;
    }
    if (reverse)
      for (int f : component) flip[f] = !flip[f];
  }
  for (int f = 0; f < nf; ++f)
    if (flip[f]) {
      std::reverse(faces[f].v.begin(), faces[f].v.end());
      ++report.flipped_faces;
    }
  // Sides were indexed before the flips; the cut marks and gluing stay valid by key.

  // Vertex copies: face corners glued across uncut sides are one vertex.
  std::vector<int> corner_offset(nf + 1, 0);
  for (int f = 0; f < nf; ++f) corner_offset[f + 1] = corner_offset[f] + static_cast<int>(faces[f].v.size());
  DisjointSets corners(corner_offset[nf]);
  auto corner_of = [&](int f, int v) {
    const auto& fv = faces[f].v;
    return corner_offset[f] + static_cast<int>(std::find(fv.begin(), fv.end(), v) - fv.begin());
  };
  for (int g = 0; g < static_cast<int>(glued.size()); ++g) {
    if (cut[g]) continue;
    const Side &s = sides[glued[g].first], &t = sides[glued[g].second];
    const auto [a, b] = edge_ends(s.key);
    corners.unite(corner_of(s.face, a), corner_of(t.face, a));
    corners.unite(corner_of(s.face, b), corner_of(t.face, b));
  }
  continue_sheets(nonmanifold, sides, faces, corners, corner_of);

  // Model vertex ids follow the points' order, so that a compact model written
  // and read back keeps its ids (sidecar records refer to them).
  std::vector<int> model_id(points.size(), -1);
  for (const Face& face : faces)
    for (int v : face.v) model_id[v] = 0;
  int num_model_vertices = 0;
  for (int& id : model_id)
    if (id == 0) id = num_model_vertices++;

  ModelT<Mesh> model;
  model.mesh.reserve(num_model_vertices, faces.size() * 2, faces.size());
  std::vector<VertexHandle> copy_of_class(corner_offset[nf]);
  std::vector<VertexHandle> first_copy(num_model_vertices);
  auto vertex_for = [&](int point, int cls) {
    VertexHandle& v = copy_of_class[cls];
    if (v.is_valid()) return v;
    VertexHandle& first = first_copy[model_id[point]];
    if (first.is_valid()) {
      v = model.add_copy(first);
      ++report.vertex_copies;
    } else {
      v = first = model.add_vertex(points[point]);
      model.mesh.property(model.v_model, v) = model_id[point];
    }
    return v;
  };
  std::vector<VertexHandle> fv;
  for (int f = 0; f < nf; ++f) {
    fv.clear();
    for (std::size_t i = 0; i < faces[f].v.size(); ++i)
      fv.push_back(vertex_for(faces[f].v[i], corners.find(corner_offset[f] + static_cast<int>(i))));
    FaceHandle fh = model.mesh.add_face(fv);
    if (!fh.is_valid()) {
      // The fans did not fit (a rare insertion-order case): the face gets its own copies.
      for (auto& v : fv) {
        v = model.add_copy(v);
        ++report.vertex_copies;
      }
      fh = model.mesh.add_face(fv);
      if (!fh.is_valid()) throw MeshingError("build_model: face " + std::to_string(f) + " cannot be added");
    }
    model.mesh.property(model.f_surface, fh) = faces[f].surface;
  }
  for (auto e : model.mesh.edges()) model.mesh.property(model.e_curve, e) = ModelT<Mesh>::kNone;
  model.num_model_vertices = num_model_vertices;
  report.unused_vertices = static_cast<int>(points.size()) - num_model_vertices - report.welded_vertices;
  report.point_model.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) report.point_model[i] = model_id[target[i]];

  // Input labels and line elements, by original point index.
  if (!soup.vertex_label.empty())
    for (std::size_t i = 0; i < points.size(); ++i)
      if (model_id[target[i]] >= 0 && soup.vertex_label[i] >= 0)
        model.set_label(first_copy[model_id[target[i]]], soup.vertex_label[i]);
  // Line tags, numbered 0..k-1 in increasing tag order, keep distinct input curves apart.
  std::vector<int> tags(soup.line_tag.begin(), soup.line_tag.end());
  std::sort(tags.begin(), tags.end());
  tags.erase(std::unique(tags.begin(), tags.end()), tags.end());
  for (std::size_t i = 0; i < soup.lines.size(); ++i) {
    const auto& line = soup.lines[i];
    if (line[0] < 0 || line[1] < 0 || line[0] >= static_cast<int>(points.size()) ||
        line[1] >= static_cast<int>(points.size()))
      throw InputError("line element " + std::to_string(i + 1) + " refers to a vertex out of range");
    const int a = model_id[target[line[0]]], b = model_id[target[line[1]]];
    if (a < 0 || b < 0 || a == b) continue;
    const int tag = i < soup.line_tag.size()
                        ? static_cast<int>(std::lower_bound(tags.begin(), tags.end(), soup.line_tag[i]) - tags.begin())
                        : 0;
    model.for_each_copy(first_copy[a], [&](VertexHandle va) {
      for (auto h : model.mesh.voh_range(va))
        if (model.model_vertex(h.to()) == b) model.mesh.property(model.e_curve, h.edge()) = tag;
    });
  }
  if (!soup.face_surface.empty()) {
    int max_surface = -1;
    for (int s : soup.face_surface) max_surface = std::max(max_surface, s);
    model.num_surfaces = max_surface + 1;
  }
  model.surface_names = soup.surface_names;
  if (report_out) *report_out = report;
  return model;
}

template <class Mesh>
MeshSoup model_to_soup(const ModelT<Mesh>& model) {
  MeshSoup soup;
  soup.points.assign(model.num_model_vertices, Vec3(0, 0, 0));
  std::vector<int> label(model.num_model_vertices, ModelT<Mesh>::kNone);
  for (auto v : model.mesh.vertices()) {
    if (v.deleted()) continue;
    soup.points[model.model_vertex(v)] = model.mesh.point(v);
    label[model.model_vertex(v)] = model.label(v);
  }
  if (std::any_of(label.begin(), label.end(), [](int l) { return l != ModelT<Mesh>::kNone; }))
    soup.vertex_label = std::move(label);
  // A model not yet classified has no surface ids: write none rather than all 0.
  const bool has_surfaces = std::any_of(model.mesh.faces_begin(), model.mesh.faces_end(), [&](FaceHandle f) {
    return model.surface(f) != ModelT<Mesh>::kNone;
  });
  std::vector<int> fv;
  for (auto f : model.mesh.faces()) {
    if (f.deleted()) continue;
    fv.clear();
    for (auto v : f.vertices()) fv.push_back(model.model_vertex(v));
    soup.add_face(fv.data(), fv.size(), has_surfaces ? std::max(0, model.surface(f)) : -1);
  }
  soup.surface_names = model.surface_names;
  return soup;
}

template Model build_model<TriMesh>(const MeshSoup&, const BuildOptions&, BuildReport*);
template QuadModel build_model<PolyMesh>(const MeshSoup&, const BuildOptions&, BuildReport*);
template MeshSoup model_to_soup(const Model&);
template MeshSoup model_to_soup(const QuadModel&);

}  // namespace lq

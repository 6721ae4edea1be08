// Gmsh MSH 2.2 and 4.1, ASCII and binary (written from the format's
// documentation). Triangles and quads become faces, their entity tags
// surfaces; line elements become soup.lines.
#include <algorithm>
#include <climits>
#include <map>
#include <numeric>
#include <unordered_map>
#include <unordered_set>

#include "io/parse.hpp"

namespace lq::io {
namespace {

constexpr int kLine = 1, kTriangle = 2, kQuad = 3;
constexpr int kLine3 = 8, kTriangle6 = 9, kQuad9 = 10, kQuad8 = 16;  // second order

// Nodes per element type (Gmsh's numbering), -1 for types we do not know;
// binary files need it to step over elements.
int nodes_of_type(long long type) {
  static const int kNodes[] = {-1, 2, 3, 4, 4, 8, 6, 5, 3, 6, 9, 10, 27, 18, 14, 1,
                               8,  20, 15, 13, 9, 10, 12, 15, 15, 21, 4, 5, 6, 20, 35, 56};
  if (type >= 0 && type < static_cast<long long>(std::size(kNodes))) return kNodes[type];
  if (type == 92) return 64;
  if (type == 93) return 125;
  return -1;
}

struct Elements {
  std::vector<long long> face_nodes;  // node tags of all faces, concatenated
  std::vector<std::size_t> face_offsets{0};
  std::vector<long long> face_entity;
  std::vector<long long> line_nodes;  // two per line
  std::vector<long long> line_entity;
  std::size_t unsupported = 0;  // elements of other types (volumes, third order and above)
  std::vector<long long> middle_nodes;  // the non-corner nodes of second-order elements
};

struct Nodes {
  std::vector<long long> tags;
  std::vector<Vec3> points;
};

// Keeps what we use of one element given by its type, entity tag and node tags.
void add_element(Cursor& in, Elements& out, long long type, long long entity, const long long* nodes,
                 std::size_t n) {
  const int expected = nodes_of_type(type);
  if (expected >= 0 && static_cast<std::size_t>(expected) != n)
    in.fail("element of type " + std::to_string(type) + " with " + std::to_string(n) + " nodes (expected " +
            std::to_string(expected) + ")");
  // Second-order elements (our --order 2 output among them) give their
  // corners: the middle nodes are left unused.
  const int corners = type == kTriangle || type == kTriangle6 ? 3 : type == kQuad || type == kQuad8 || type == kQuad9 ? 4 : 0;
  if (corners) {
    out.face_nodes.insert(out.face_nodes.end(), nodes, nodes + corners);
    out.face_offsets.push_back(out.face_nodes.size());
    out.face_entity.push_back(entity);
    out.middle_nodes.insert(out.middle_nodes.end(), nodes + corners, nodes + n);
  } else if (type == kLine || type == kLine3) {
    out.line_nodes.insert(out.line_nodes.end(), nodes, nodes + 2);
    out.line_entity.push_back(entity);
    out.middle_nodes.insert(out.middle_nodes.end(), nodes + 2, nodes + n);
  } else if (type != 15) {  // points are of no use to us
    ++out.unsupported;
  }
}

// Binary MSH is little-endian; the version-4 "size_t" is data_size bytes (8).
class BinaryReader {
 public:
  explicit BinaryReader(Cursor& in) : in_(in), swap_(!host_is_little_endian()) {}
  long long integer() { return in_.get<std::int32_t>(swap_); }
  long long size() {
    const std::uint64_t v = in_.get<std::uint64_t>(swap_);
    if (v > static_cast<std::uint64_t>(LLONG_MAX)) in_.fail_file("absurd size value in binary data");
    return static_cast<long long>(v);
  }
  double real() { return in_.get<double>(swap_); }

 private:
  Cursor& in_;
  bool swap_;
};

struct Format {
  int major = 4;
  bool binary = false;
};

void read_nodes_v2(Cursor& in, const Format& format, Nodes& nodes) {
  const std::size_t n = in.checked_count(in.next_integer(), format.binary ? 28 : 8, "node");
  in.next_line();
  nodes.tags.resize(n);
  nodes.points.resize(n);
  BinaryReader bin(in);
  for (std::size_t i = 0; i < n; ++i) {
    nodes.tags[i] = format.binary ? bin.integer() : in.next_integer();
    for (int d = 0; d < 3; ++d) nodes.points[i][d] = format.binary ? bin.real() : in.next_double();
  }
}

void read_nodes_v4(Cursor& in, const Format& format, Nodes& nodes) {
  BinaryReader bin(in);
  auto size = [&] { return format.binary ? bin.size() : in.next_integer(); };
  auto integer = [&] { return format.binary ? bin.integer() : in.next_integer(); };
  const std::size_t blocks = in.checked_count(size(), 8, "node block");
  const std::size_t total = in.checked_count(size(), 8, "node");
  size(), size();  // min and max tag
  nodes.tags.reserve(total);
  nodes.points.reserve(total);
  for (std::size_t b = 0; b < blocks; ++b) {
    const long long dim = integer();
    integer();  // entity tag
    const long long parametric = integer();
    const std::size_t n = in.checked_count(size(), format.binary ? 32 : 8, "node");
    if (nodes.tags.size() + n > total) in.fail("node blocks hold more nodes than the section announces");
    if (dim < 0 || dim > 3) in.fail("node block of dimension " + std::to_string(dim));
    const long long params = parametric ? dim : 0;
    for (std::size_t i = 0; i < n; ++i) nodes.tags.push_back(size());
    for (std::size_t i = 0; i < n; ++i) {
      Vec3 p;
      for (int d = 0; d < 3; ++d) p[d] = format.binary ? bin.real() : in.next_double();
      for (long long k = 0; k < params; ++k) format.binary ? bin.real() : in.next_double();
      nodes.points.push_back(p);
    }
  }
  if (nodes.tags.size() != total)
    in.fail("node blocks hold " + std::to_string(nodes.tags.size()) + " nodes, the section announces " +
            std::to_string(total));
}

// ASCII element line after its leading numbers: the node tags up to the line's end.
void read_line_integers(Cursor& in, std::vector<long long>& values) {
  values.clear();
  while (!in.at_line_end()) values.push_back(in.line_integer());
}

void read_elements_v2(Cursor& in, const Format& format, Elements& out) {
  const std::size_t n = in.checked_count(in.next_integer(), 8, "element");
  in.next_line();
  std::vector<long long> values;
  if (!format.binary) {
    for (std::size_t e = 0; e < n; ++e) {
      in.skip_space();
      if (in.at_end()) in.fail("the file ends after " + std::to_string(e) + " of " + std::to_string(n) + " elements");
      read_line_integers(in, values);  // tag type ntags tags... nodes...
      if (values.size() < 3 || values[2] < 0 || values.size() < 3 + static_cast<std::size_t>(values[2]))
        in.fail("bad element line");
      const std::size_t ntags = static_cast<std::size_t>(values[2]);
      const long long entity = ntags >= 2 ? values[4] : ntags == 1 ? values[3] : 0;
      add_element(in, out, values[1], entity, values.data() + 3 + ntags, values.size() - 3 - ntags);
    }
    return;
  }
  BinaryReader bin(in);
  // Blocks of elements of one type; each block holds at least one element.
  for (std::size_t read = 0; read < n;) {
    const long long type = bin.integer(), count = bin.integer(), ntags = bin.integer();
    const int nodes = nodes_of_type(type);
    if (nodes < 0) in.fail_file("unknown element type " + std::to_string(type) + " in binary data");
    if (count <= 0 || static_cast<std::size_t>(count) > n - read || ntags < 0 || ntags > 64)
      in.fail_file("bad element block header in binary data");
    for (long long e = 0; e < count; ++e) {
      values.resize(1 + ntags + nodes);
      in.need(4 * values.size(), "an element");
      for (long long& v : values) v = bin.integer();
      const long long entity = ntags >= 2 ? values[2] : ntags == 1 ? values[1] : 0;
      add_element(in, out, type, entity, values.data() + 1 + ntags, nodes);
    }
    read += static_cast<std::size_t>(count);
  }
}

void read_elements_v4(Cursor& in, const Format& format, Elements& out) {
  BinaryReader bin(in);
  auto size = [&] { return format.binary ? bin.size() : in.next_integer(); };
  auto integer = [&] { return format.binary ? bin.integer() : in.next_integer(); };
  const std::size_t blocks = in.checked_count(size(), 8, "element block");
  const std::size_t total = in.checked_count(size(), 4, "element");
  size(), size();  // min and max tag
  std::size_t read = 0;
  std::vector<long long> values;
  for (std::size_t b = 0; b < blocks; ++b) {
    integer();  // dimension
    const long long entity = integer(), type = integer();
    const std::size_t n = in.checked_count(size(), format.binary ? 16 : 4, "element");
    if (read + n > total) in.fail("element blocks hold more elements than the section announces");
    const int nodes = nodes_of_type(type);
    if (format.binary && nodes < 0) in.fail_file("unknown element type " + std::to_string(type) + " in binary data");
    for (std::size_t e = 0; e < n; ++e) {
      if (format.binary) {
        values.resize(1 + nodes);
        in.need(8 * values.size(), "an element");
        for (long long& v : values) v = bin.size();
      } else {
        in.skip_space();
        read_line_integers(in, values);  // tag nodes...
        if (values.empty()) in.fail("the file ends inside an element block");
      }
      add_element(in, out, type, entity, values.data() + 1, values.size() - 1);
    }
    read += n;
  }
  if (read != total)
    in.fail("element blocks hold " + std::to_string(read) + " elements, the section announces " +
            std::to_string(total));
}

Format read_format(Cursor& in) {
  if (in.token() != "$MeshFormat") in.fail("not a Gmsh MSH file (no $MeshFormat)");
  const std::string_view version = in.token();
  const long long file_type = in.next_integer(), data_size = in.next_integer();
  Format format;
  if (version == "2.2" || version == "2.1" || version == "2")
    format.major = 2;
  else if (version == "4.1")
    format.major = 4;
  else
    in.fail("unsupported MSH version '" + std::string(version.substr(0, 20)) + "' (2.2 and 4.1 are read)");
  if (file_type != 0 && file_type != 1) in.fail("bad MSH file type " + std::to_string(file_type));
  format.binary = file_type == 1;
  in.next_line();
  if (format.binary) {
    if (data_size != 8) in.fail("binary MSH with data size " + std::to_string(data_size) + " (8 is read)");
    if (in.get<std::int32_t>(!host_is_little_endian()) != 1)
      in.fail("binary MSH that is not little-endian (the byte-order check is not 1)");
    in.next_line();
  }
  if (in.token() != "$EndMeshFormat") in.fail("$MeshFormat not closed by $EndMeshFormat");
  return format;
}

void expect_end(Cursor& in, std::string_view section) {
  const std::string_view word = in.token();
  if (word.size() != section.size() + 4 || word.substr(0, 4) != "$End" || word.substr(4) != section)
    in.fail("$" + std::string(section) + " not closed by $End" + std::string(section) + " (counts disagree with the data?)");
}

}  // namespace

MeshSoup read_msh(std::string_view data, const std::string& name) {
  Cursor in(data, name);
  const Format format = read_format(in);
  Nodes nodes;
  Elements elements;
  bool has_nodes = false, has_elements = false;
  // Every pass consumes a section or fails.
  for (std::string_view word = in.token(); !word.empty(); word = in.token()) {
    if (word.front() != '$') in.fail("'" + std::string(word.substr(0, 40)) + "' outside a section");
    const std::string_view section = word.substr(1);
    if (format.binary && (section == "Nodes" || section == "Elements")) in.next_line();  // binary data follows
    if (section == "Nodes") {
      if (has_nodes) in.fail("a second $Nodes section");
      has_nodes = true;
      format.major == 2 ? read_nodes_v2(in, format, nodes) : read_nodes_v4(in, format, nodes);
      expect_end(in, section);
    } else if (section == "Elements") {
      if (has_elements) in.fail("a second $Elements section");
      has_elements = true;
      format.major == 2 ? read_elements_v2(in, format, elements) : read_elements_v4(in, format, elements);
      expect_end(in, section);
    } else {
      // Any other section is skipped up to its end line.
      const std::string end = "\n$End" + std::string(section);
      const std::size_t at = data.find(end, static_cast<std::size_t>(in.position() - data.data()));
      if (at == std::string_view::npos) in.fail("section " + std::string(word) + " is not closed");
      in.advance(at + end.size() - static_cast<std::size_t>(in.position() - data.data()));
    }
  }
  if (!has_nodes) in.fail_file("no $Nodes section");

  // The middle nodes of second-order elements are no vertices of ours: they
  // go, unless also a corner, so that our --order 2 output (corners first,
  // middle nodes after them) reads back with its sidecar records.
  if (!elements.middle_nodes.empty()) {
    std::unordered_set<long long> middle(elements.middle_nodes.begin(), elements.middle_nodes.end());
    for (const auto* corners : {&elements.face_nodes, &elements.line_nodes})
      for (long long t : *corners) middle.erase(t);
    Nodes kept;
    for (std::size_t i = 0; i < nodes.tags.size(); ++i)
      if (!middle.count(nodes.tags[i])) kept.tags.push_back(nodes.tags[i]), kept.points.push_back(nodes.points[i]);
    nodes = std::move(kept);
  }

  // Points in increasing tag order (the order of appearance in files Gmsh
  // writes), so that point indices, and the sidecar records that use them,
  // survive a round trip through our writer, which writes index + 1 as tag.
  if (!std::is_sorted(nodes.tags.begin(), nodes.tags.end())) {
    std::vector<std::size_t> order(nodes.tags.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return nodes.tags[a] < nodes.tags[b]; });
    Nodes sorted;
    sorted.tags.reserve(order.size());
    sorted.points.reserve(order.size());
    for (std::size_t i : order) sorted.tags.push_back(nodes.tags[i]), sorted.points.push_back(nodes.points[i]);
    nodes = std::move(sorted);
  }
  MeshSoup soup;
  soup.points = std::move(nodes.points);
  // Node tags may be sparse: a dense table when they are compact enough.
  long long max_tag = 0;
  for (long long t : nodes.tags) {
    if (t <= 0) in.fail_file("node tag " + std::to_string(t) + " (tags start at 1)");
    max_tag = std::max(max_tag, t);
  }
  const bool dense = max_tag <= 2 * static_cast<long long>(nodes.tags.size()) + 1024;
  std::vector<int> dense_index(dense ? max_tag + 1 : 0, -1);
  std::unordered_map<long long, int> sparse_index;
  for (std::size_t i = 0; i < nodes.tags.size(); ++i) {
    const long long t = nodes.tags[i];
    const bool added = dense ? (dense_index[t] < 0 ? (dense_index[t] = static_cast<int>(i), true) : false)
                             : sparse_index.emplace(t, static_cast<int>(i)).second;
    if (!added) in.fail_file("node tag " + std::to_string(t) + " defined twice");
  }
  auto index_of = [&](long long tag) {
    int index = -1;
    if (dense) {
      if (tag > 0 && tag <= max_tag) index = dense_index[tag];
    } else if (auto it = sparse_index.find(tag); it != sparse_index.end()) {
      index = it->second;
    }
    if (index < 0) in.fail_file("an element refers to undefined node " + std::to_string(tag));
    return index;
  };

  std::map<long long, int> surface_of_entity;
  for (long long entity : elements.face_entity) surface_of_entity.emplace(entity, 0);
  for (auto& [entity, id] : surface_of_entity) {
    id = static_cast<int>(soup.surface_names.size());
    soup.surface_names.push_back(std::to_string(entity));
  }
  const std::size_t num_faces = elements.face_entity.size();
  soup.face_vertices.reserve(elements.face_nodes.size());
  soup.face_offsets.reserve(num_faces + 1);
  soup.face_surface.reserve(num_faces);
  for (std::size_t f = 0; f < num_faces; ++f) {
    for (std::size_t k = elements.face_offsets[f]; k < elements.face_offsets[f + 1]; ++k)
      soup.face_vertices.push_back(index_of(elements.face_nodes[k]));
    soup.face_offsets.push_back(soup.face_vertices.size());
    soup.face_surface.push_back(surface_of_entity[elements.face_entity[f]]);
  }
  for (std::size_t l = 0; l < elements.line_entity.size(); ++l) {
    soup.lines.push_back({index_of(elements.line_nodes[2 * l]), index_of(elements.line_nodes[2 * l + 1])});
    soup.line_tag.push_back(static_cast<int>(std::clamp<long long>(elements.line_entity[l], INT_MIN, INT_MAX)));
  }
  if (elements.unsupported > 0)
    soup.warnings.push_back(name + ": " + std::to_string(elements.unsupported) +
                            " elements other than points, lines, triangles and quads ignored");
  require_faces(soup, in);
  return soup;
}

void write_msh(std::ostream& out, const MeshSoup& soup, bool binary) {
  for (std::size_t f = 0; f < soup.num_faces(); ++f)
    if (soup.face_size(f) != 3 && soup.face_size(f) != 4)
      throw MeshingError("write_mesh: MSH holds triangles and quads, not a face of " +
                         std::to_string(soup.face_size(f)) + " vertices");
  for (int t : soup.line_tag)
    if (t < 0 || t == INT_MAX) throw MeshingError("write_mesh: line tag " + std::to_string(t) + " cannot be an entity");
  auto surface = [&](std::size_t f) { return soup.face_surface.empty() ? 0 : soup.face_surface[f]; };
  auto curve = [&](std::size_t l) { return soup.line_tag.empty() ? 0 : soup.line_tag[l]; };

  // Entities (dimension, tag) with the nodes and elements they hold; a node
  // belongs to the first entity that uses it.
  struct Entity {
    int dim, tag;
    std::vector<std::size_t> triangles, quads, lines;
    std::vector<int> nodes;
    Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  };
  std::map<std::pair<int, int>, Entity> entities;
  auto entity = [&](int dim, int tag) -> Entity& {
    Entity& e = entities[{dim, tag}];
    e.dim = dim, e.tag = tag;
    return e;
  };
  for (std::size_t f = 0; f < soup.num_faces(); ++f)
    (soup.face_size(f) == 3 ? entity(2, surface(f) + 1).triangles : entity(2, surface(f) + 1).quads).push_back(f);
  for (std::size_t l = 0; l < soup.lines.size(); ++l) entity(1, curve(l) + 1).lines.push_back(l);
  if (entities.empty() && !soup.points.empty()) entity(2, 1);
  std::vector<char> placed(soup.points.size(), 0);
  auto place = [&](Entity& e, int v) {
    for (int d = 0; d < 3; ++d) e.lo[d] = std::min(e.lo[d], soup.points[v][d]), e.hi[d] = std::max(e.hi[d], soup.points[v][d]);
    if (!placed[v]) placed[v] = 1, e.nodes.push_back(v);
  };
  const bool second_order = !soup.edge_nodes.empty();
  for (auto& [key, e] : entities) {  // surfaces (dim 2) after curves: curves claim their nodes first
    for (auto faces : {&e.triangles, &e.quads})
      for (std::size_t f : *faces)
        for (std::size_t i = 0; i < soup.face_size(f); ++i) {
          place(e, soup.face(f)[i]);
          if (second_order) place(e, soup.edge_nodes[soup.face_offsets[f] + i]);
        }
    for (std::size_t l : e.lines) {
      place(e, soup.lines[l][0]), place(e, soup.lines[l][1]);
      if (second_order) place(e, soup.line_mid_nodes[l]);
    }
  }
  for (int v = 0; v < static_cast<int>(soup.points.size()); ++v)
    if (!placed[v]) place(entities.begin()->second, v);  // not empty: made above when there are points

  std::string text = binary ? "$MeshFormat\n4.1 1 8\n" : "$MeshFormat\n4.1 0 8\n";
  Emitter emit(text, binary);
  if (binary) {
    emit.put(std::int32_t{1});
    text += '\n';
  }
  text += "$EndMeshFormat\n";
  auto close = [&](const char* section) {
    if (binary) text += '\n';
    text += "$End";
    text += section;
    text += '\n';
  };
  std::size_t num_curves = 0, num_surfaces = 0;
  for (const auto& [key, e] : entities) (e.dim == 1 ? num_curves : num_surfaces) += 1;

  text += "$PhysicalNames\n" + std::to_string(num_surfaces) + "\n";
  for (const auto& [key, e] : entities) {
    if (e.dim != 2) continue;
    const int id = e.tag - 1;
    std::string label = id < static_cast<int>(soup.surface_names.size()) && !soup.surface_names[id].empty()
                            ? soup.surface_names[id]
                            : "surface_" + std::to_string(id);
    std::replace(label.begin(), label.end(), '"', '\'');
    std::replace(label.begin(), label.end(), '\n', ' ');
    text += "2 " + std::to_string(e.tag) + " \"" + label + "\"\n";
  }
  text += "$EndPhysicalNames\n$Entities\n";
  for (std::size_t count : {std::size_t{0}, num_curves, num_surfaces, std::size_t{0}}) emit.put(std::uint64_t{count});
  emit.end_line();
  for (const auto& [key, e] : entities) {
    emit.put(std::int32_t{e.tag});
    for (const Vec3* corner : {&e.lo, &e.hi})
      for (int d = 0; d < 3; ++d) emit.put((*corner)[d]);
    // Surfaces carry their physical group (same tag); nobody's boundary is listed.
    emit.put(std::uint64_t{e.dim == 2 ? 1u : 0u});
    if (e.dim == 2) emit.put(std::int32_t{e.tag});
    emit.put(std::uint64_t{0});
    emit.end_line();
  }
  close("Entities");

  text += "$Nodes\n";
  std::size_t node_blocks = 0;
  for (const auto& [key, e] : entities) node_blocks += !e.nodes.empty();
  for (std::size_t v : {node_blocks, soup.points.size(), std::size_t{1}, soup.points.size()}) emit.put(std::uint64_t{v});
  emit.end_line();
  for (const auto& [key, e] : entities) {
    if (e.nodes.empty()) continue;
    emit.put(std::int32_t{e.dim});
    emit.put(std::int32_t{e.tag});
    emit.put(std::int32_t{0});
    emit.put(std::uint64_t{e.nodes.size()});
    emit.end_line();
    for (int v : e.nodes) {
      emit.put(std::uint64_t(v) + 1);
      emit.end_line();
    }
    for (int v : e.nodes) {
      for (int d = 0; d < 3; ++d) emit.put(soup.points[v][d]);
      emit.end_line();
      drain(out, text);
    }
  }
  close("Nodes");

  text += "$Elements\n";
  std::size_t element_blocks = 0;
  for (const auto& [key, e] : entities)
    element_blocks += !e.triangles.empty() + !e.quads.empty() + !e.lines.empty();
  const std::size_t num_elements = soup.num_faces() + soup.lines.size();
  for (std::size_t v : {element_blocks, num_elements, std::size_t{1}, num_elements}) emit.put(std::uint64_t{v});
  emit.end_line();
  std::size_t element_tag = 1;
  auto block = [&](const Entity& e, int type, const std::vector<std::size_t>& items, auto&& nodes_of) {
    if (items.empty()) return;
    emit.put(std::int32_t{e.dim});
    emit.put(std::int32_t{e.tag});
    emit.put(std::int32_t{type});
    emit.put(std::uint64_t{items.size()});
    emit.end_line();
    for (std::size_t item : items) {
      emit.put(std::uint64_t{element_tag++});
      nodes_of(item);
      emit.end_line();
      drain(out, text);
    }
  };
  // Gmsh's node order: the corners, then the middle of edge (i, i+1) for each i.
  auto face_nodes = [&](std::size_t f) {
    for (std::size_t i = 0; i < soup.face_size(f); ++i) emit.put(std::uint64_t(soup.face(f)[i]) + 1);
    if (second_order)
      for (std::size_t i = 0; i < soup.face_size(f); ++i)
        emit.put(std::uint64_t(soup.edge_nodes[soup.face_offsets[f] + i]) + 1);
  };
  auto line_nodes = [&](std::size_t l) {
    emit.put(std::uint64_t(soup.lines[l][0]) + 1);
    emit.put(std::uint64_t(soup.lines[l][1]) + 1);
    if (second_order) emit.put(std::uint64_t(soup.line_mid_nodes[l]) + 1);
  };
  for (const auto& [key, e] : entities) {
    block(e, second_order ? kLine3 : kLine, e.lines, line_nodes);
    block(e, second_order ? kTriangle6 : kTriangle, e.triangles, face_nodes);
    block(e, second_order ? kQuad8 : kQuad, e.quads, face_nodes);
  }
  close("Elements");
  drain(out, text, 0);
}

}  // namespace lq::io

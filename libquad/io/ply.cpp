// PLY, ASCII and binary (both byte orders). Our own parser, because the face
// tags (an int face property surface/tag/label/patch) must come through.
#include <algorithm>
#include <climits>

#include "io/parse.hpp"

namespace lq::io {
namespace {

enum class Type { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

bool parse_type(std::string_view word, Type& type) {
  static const std::pair<const char*, Type> kNames[] = {
      {"char", Type::Int8},     {"int8", Type::Int8},     {"uchar", Type::UInt8},    {"uint8", Type::UInt8},
      {"short", Type::Int16},   {"int16", Type::Int16},   {"ushort", Type::UInt16},  {"uint16", Type::UInt16},
      {"int", Type::Int32},     {"int32", Type::Int32},   {"uint", Type::UInt32},    {"uint32", Type::UInt32},
      {"float", Type::Float32}, {"float32", Type::Float32}, {"double", Type::Float64}, {"float64", Type::Float64}};
  for (const auto& [name, t] : kNames)
    if (word == name) {
      type = t;
      return true;
    }
  return false;
}

std::size_t type_size(Type t) {
  switch (t) {
    case Type::Int8: case Type::UInt8: return 1;
    case Type::Int16: case Type::UInt16: return 2;
    case Type::Int32: case Type::UInt32: case Type::Float32: return 4;
    case Type::Float64: return 8;
  }
  return 8;
}

bool is_integer(Type t) { return t != Type::Float32 && t != Type::Float64; }

// What a property is for us.
enum class Role { Skip, X, Y, Z, VertexLabel, FaceIndices, FaceSurface };

struct Property {
  std::string name;
  Type type = Type::Float32;
  bool list = false;
  Type count_type = Type::UInt8;
  Role role = Role::Skip;
};

struct Element {
  std::string name;
  long long count = 0;
  std::vector<Property> properties;
};

enum class Encoding { Ascii, LittleEndian, BigEndian };

// Reads one value of a given type, as text tokens or as bytes.
class ValueReader {
 public:
  ValueReader(Cursor& in, Encoding encoding)
      : in_(in), ascii_(encoding == Encoding::Ascii),
        swap_((encoding == Encoding::LittleEndian) != host_is_little_endian()) {}

  double number(Type t) {
    if (ascii_) return in_.next_double();
    switch (t) {
      case Type::Int8: return in_.get<std::int8_t>();
      case Type::UInt8: return in_.get<std::uint8_t>();
      case Type::Int16: return in_.get<std::int16_t>(swap_);
      case Type::UInt16: return in_.get<std::uint16_t>(swap_);
      case Type::Int32: return in_.get<std::int32_t>(swap_);
      case Type::UInt32: return in_.get<std::uint32_t>(swap_);
      case Type::Float32: return in_.get<float>(swap_);
      case Type::Float64: return in_.get<double>(swap_);
    }
    return 0;
  }
  long long integer(Type t) {
    if (ascii_) return in_.next_integer();
    return static_cast<long long>(number(t));  // every integer type fits a double exactly
  }
  void skip(Type t) {
    if (ascii_) {
      if (in_.token().empty()) in_.fail("the file ends inside an element");
    } else {
      in_.need(type_size(t), "a property");
      in_.advance(type_size(t));
    }
  }
  // Bytes (binary) or a lower bound of characters (ASCII) one value takes.
  std::size_t min_bytes(Type t) const { return ascii_ ? 1 : type_size(t); }

 private:
  Cursor& in_;
  bool ascii_, swap_;
};

struct Header {
  Encoding encoding = Encoding::Ascii;
  std::vector<Element> elements;
};

Header read_header(Cursor& in) {
  if (in.rest_of_line() != "ply") in.fail("not a PLY file (no 'ply' first line)");
  Header header;
  bool has_format = false;
  // Every pass consumes a line.
  for (;;) {
    if (in.at_end()) in.fail("the header has no 'end_header'");
    const std::string_view keyword = in.line_token();
    if (keyword == "end_header") {
      in.next_line();
      break;
    }
    if (keyword == "format") {
      const std::string_view encoding = in.line_token();
      if (encoding == "ascii") header.encoding = Encoding::Ascii;
      else if (encoding == "binary_little_endian") header.encoding = Encoding::LittleEndian;
      else if (encoding == "binary_big_endian") header.encoding = Encoding::BigEndian;
      else in.fail("unknown PLY format '" + std::string(encoding.substr(0, 40)) + "'");
      has_format = true;
      in.next_line();
    } else if (keyword == "element") {
      Element element;
      element.name = std::string(in.line_token());
      element.count = in.line_integer();
      if (element.name.empty() || element.count < 0) in.fail("bad element line");
      header.elements.push_back(std::move(element));
      in.next_line();
    } else if (keyword == "property") {
      if (header.elements.empty()) in.fail("'property' before any 'element'");
      Property property;
      std::string_view word = in.line_token();
      if (word == "list") {
        property.list = true;
        if (!parse_type(in.line_token(), property.count_type) || !is_integer(property.count_type))
          in.fail("bad list count type");
        word = in.line_token();
      }
      if (!parse_type(word, property.type)) in.fail("unknown property type '" + std::string(word.substr(0, 40)) + "'");
      property.name = std::string(in.line_token());
      if (property.name.empty()) in.fail("property without a name");
      header.elements.back().properties.push_back(std::move(property));
      in.next_line();
    } else if (keyword == "comment" || keyword == "obj_info" || keyword.empty()) {
      in.next_line();
    } else {
      in.fail("unknown header line '" + std::string(keyword.substr(0, 40)) + "'");
    }
  }
  if (!has_format) in.fail("the header has no 'format' line");
  return header;
}

// Gives the properties we use their roles; checks that vertices have x, y, z.
void assign_roles(Cursor& in, Header& header) {
  for (Element& element : header.elements) {
    if (element.name == "vertex") {
      int found = 0;
      for (Property& p : element.properties) {
        if (p.list) continue;
        if (p.name == "x") p.role = Role::X, found |= 1;
        else if (p.name == "y") p.role = Role::Y, found |= 2;
        else if (p.name == "z") p.role = Role::Z, found |= 4;
        else if (p.name == "label" && is_integer(p.type)) p.role = Role::VertexLabel;
      }
      if (found != 7) in.fail_file("vertex element without x, y and z");
    } else if (element.name == "face") {
      Property* indices = nullptr;
      bool has_surface = false;  // the first tag-like property is the surface
      for (Property& p : element.properties) {
        if (p.list && (p.name == "vertex_indices" || p.name == "vertex_index")) indices = &p;
        if (!p.list && !has_surface && is_integer(p.type) &&
            (p.name == "surface" || p.name == "tag" || p.name == "label" || p.name == "patch")) {
          p.role = Role::FaceSurface;
          has_surface = true;
        }
      }
      if (!indices)
        for (Property& p : element.properties)
          if (p.list && is_integer(p.type) && !indices) indices = &p;
      if (!indices) in.fail_file("face element without a vertex index list");
      indices->role = Role::FaceIndices;
    }
  }
}

void read_data(Cursor& in, const Header& header, MeshSoup& soup) {
  ValueReader read(in, header.encoding);
  bool has_face_surface = false, has_vertex_label = false;
  for (const Element& element : header.elements) {
    std::size_t min_record = 0;
    for (const Property& p : element.properties) min_record += read.min_bytes(p.list ? p.count_type : p.type);
    const std::size_t count = in.checked_count(element.count, std::max<std::size_t>(min_record, 1), element.name.c_str());
    const bool is_vertex = element.name == "vertex", is_face = element.name == "face";
    if (is_vertex) {
      soup.points.assign(count, Vec3(0, 0, 0));
      for (const Property& p : element.properties) has_vertex_label |= p.role == Role::VertexLabel;
      if (has_vertex_label) soup.vertex_label.assign(count, -1);
    }
    if (is_face) {
      soup.face_offsets.reserve(count + 1);
      for (const Property& p : element.properties) has_face_surface |= p.role == Role::FaceSurface;
      if (has_face_surface) soup.face_surface.reserve(count);
    }
    for (std::size_t i = 0; i < count; ++i) {
      for (const Property& p : element.properties) {
        if (p.list) {
          const long long n = read.integer(p.count_type);
          in.checked_count(n, read.min_bytes(p.type), "list");
          if (p.role == Role::FaceIndices) {
            if (n < 3) in.fail("face with " + std::to_string(n) + " vertices");
            for (long long k = 0; k < n; ++k) {
              const long long v = read.integer(p.type);
              if (v < 0 || v >= INT_MAX) in.fail("face index " + std::to_string(v) + " is out of range");
              soup.face_vertices.push_back(static_cast<int>(v));
            }
            soup.face_offsets.push_back(soup.face_vertices.size());
          } else {
            for (long long k = 0; k < n; ++k) read.skip(p.type);
          }
          continue;
        }
        switch (p.role) {
          case Role::X: soup.points[i][0] = read.number(p.type); break;
          case Role::Y: soup.points[i][1] = read.number(p.type); break;
          case Role::Z: soup.points[i][2] = read.number(p.type); break;
          case Role::VertexLabel: {
            const long long label = read.integer(p.type);
            soup.vertex_label[i] = label == 0 || label == 1 ? static_cast<int>(label) : -1;
            break;
          }
          case Role::FaceSurface: {
            const long long s = read.integer(p.type);
            if (s < 0 || s >= INT_MAX) in.fail("negative or huge surface id " + std::to_string(s));
            soup.face_surface.push_back(static_cast<int>(s));
            break;
          }
          default: read.skip(p.type);
        }
      }
    }
  }
  if (header.encoding == Encoding::Ascii) {
    in.skip_space();
    if (!in.at_end()) in.fail("more data than the header announces");
  }
}

}  // namespace

MeshSoup read_ply(std::string_view data, const std::string& name) {
  Cursor in(data, name);
  Header header = read_header(in);
  assign_roles(in, header);
  MeshSoup soup;
  read_data(in, header, soup);
  require_faces(soup, in);
  for (int v : soup.face_vertices)
    if (static_cast<std::size_t>(v) >= soup.points.size())
      in.fail_file("face index " + std::to_string(v) + " is out of range (" + std::to_string(soup.points.size()) +
                   " vertices)");
  if (!soup.face_surface.empty()) {
    const int max_surface = *std::max_element(soup.face_surface.begin(), soup.face_surface.end());
    if (static_cast<std::size_t>(max_surface) > 4 * soup.num_faces() + 1024)
      soup.warnings.push_back(name + ": surface ids up to " + std::to_string(max_surface) + " for " +
                              std::to_string(soup.num_faces()) + " faces");
  }
  return soup;
}

void write_ply(std::ostream& out, const MeshSoup& soup, bool binary) {
  std::size_t max_face = 0;
  for (std::size_t f = 0; f < soup.num_faces(); ++f) max_face = std::max(max_face, soup.face_size(f));
  const bool small_faces = max_face <= 255;
  const bool labels = !soup.vertex_label.empty(), surfaces = !soup.face_surface.empty();
  std::string text = "ply\nformat ";
  text += binary ? "binary_little_endian" : "ascii";
  text += " 1.0\ncomment libquad\nelement vertex " + std::to_string(soup.points.size()) +
          "\nproperty double x\nproperty double y\nproperty double z\n";
  if (labels) text += "property int label\n";
  text += "element face " + std::to_string(soup.num_faces()) + "\nproperty list " +
          (small_faces ? "uchar" : "int") + " int vertex_indices\n";
  if (surfaces) text += "property int surface\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n";
  text += "end_header\n";
  Emitter emit(text, binary);
  for (std::size_t i = 0; i < soup.points.size(); ++i) {
    for (int d = 0; d < 3; ++d) emit.put(soup.points[i][d]);
    if (labels) emit.put(static_cast<std::int32_t>(soup.vertex_label[i]));
    emit.end_line();
    drain(out, text);
  }
  for (std::size_t f = 0; f < soup.num_faces(); ++f) {
    if (small_faces)
      emit.put(static_cast<std::uint8_t>(soup.face_size(f)));
    else
      emit.put(static_cast<std::int32_t>(soup.face_size(f)));
    for (std::size_t i = 0; i < soup.face_size(f); ++i) emit.put(static_cast<std::int32_t>(soup.face(f)[i]));
    if (surfaces) {
      emit.put(static_cast<std::int32_t>(soup.face_surface[f]));
      for (unsigned char channel : surface_color(soup.face_surface[f])) emit.put(static_cast<std::uint8_t>(channel));
    }
    emit.end_line();
    drain(out, text);
  }
  drain(out, text, 0);
}

}  // namespace lq::io

// STL, ASCII and binary. Points are not welded here (build_model does it):
// every triangle brings three new points.
#include <algorithm>
#include <cmath>

#include "io/parse.hpp"

namespace lq::io {
namespace {

constexpr std::size_t kHeaderBytes = 84;   // 80-byte header + uint32 count
constexpr std::size_t kTriangleBytes = 50;  // normal, 3 corners (12 floats), uint16 attribute

void add_triangle(MeshSoup& soup, const Vec3& a, const Vec3& b, const Vec3& c) {
  const int base = static_cast<int>(soup.points.size());
  soup.points.push_back(a);
  soup.points.push_back(b);
  soup.points.push_back(c);
  soup.face_vertices.insert(soup.face_vertices.end(), {base, base + 1, base + 2});
  soup.face_offsets.push_back(soup.face_vertices.size());
}

MeshSoup read_binary(Cursor& in, std::size_t count) {
  MeshSoup soup;
  soup.points.reserve(3 * count);
  soup.face_vertices.reserve(3 * count);
  soup.face_offsets.reserve(count + 1);
  const bool swap = !host_is_little_endian();
  in.advance(kHeaderBytes);
  for (std::size_t t = 0; t < count; ++t) {
    in.advance(12);  // the normal: recomputed from the corners downstream
    Vec3 corner[3];
    for (auto& p : corner)
      for (int d = 0; d < 3; ++d) p[d] = in.get<float>(swap);
    in.advance(2);
    add_triangle(soup, corner[0], corner[1], corner[2]);
  }
  return soup;
}

MeshSoup read_ascii(Cursor& in) {
  MeshSoup soup;
  Vec3 corner[3];
  int corners = 0;
  bool in_facet = false;
  // Every pass consumes a token, so the loop ends with the data.
  for (std::string_view word = in.token(); !word.empty(); word = in.token()) {
    if (iequals(word, "vertex")) {
      if (!in_facet) in.fail("'vertex' outside a facet");
      if (corners == 3) in.fail("facet with more than 3 vertices");
      for (int d = 0; d < 3; ++d) corner[corners][d] = in.next_double();
      ++corners;
    } else if (iequals(word, "facet")) {
      if (in_facet) in.fail("'facet' inside a facet (missing 'endfacet')");
      in_facet = true;
      corners = 0;
      if (iequals(in.line_token(), "normal"))
        for (int d = 0; d < 3; ++d) in.line_double();
    } else if (iequals(word, "endfacet")) {
      if (!in_facet) in.fail("'endfacet' without 'facet'");
      if (corners != 3) in.fail("facet with " + std::to_string(corners) + " vertices");
      add_triangle(soup, corner[0], corner[1], corner[2]);
      in_facet = false;
    } else if (iequals(word, "solid") || iequals(word, "endsolid")) {
      if (in_facet) in.fail("'" + std::string(word) + "' inside a facet");
      in.rest_of_line();  // the solid's name
    } else if (!iequals(word, "outer") && !iequals(word, "loop") && !iequals(word, "endloop")) {
      in.fail("unexpected '" + std::string(word.substr(0, 40)) + "' in ASCII STL");
    }
  }
  if (in_facet) in.fail("the file ends inside a facet");
  return soup;
}

Vec3 unit_normal(const Vec3& a, const Vec3& b, const Vec3& c) {
  Vec3 n = (b - a) % (c - a);
  const double length = n.norm();
  return length > 0 ? n / length : Vec3(0, 0, 0);
}

// Calls f(a, b, c) for the fan triangles of every face.
template <class F>
void for_each_triangle(const MeshSoup& soup, F&& f) {
  for (std::size_t face = 0; face < soup.num_faces(); ++face) {
    const int* v = soup.face(face);
    for (std::size_t i = 1; i + 1 < soup.face_size(face); ++i)
      f(soup.points[v[0]], soup.points[v[i]], soup.points[v[i + 1]]);
  }
}

}  // namespace

MeshSoup read_stl(std::string_view data, const std::string& name) {
  Cursor in(data, name);
  std::size_t count = 0;
  bool size_fits_binary = false;
  if (data.size() >= kHeaderBytes) {
    std::uint32_t header_count;
    std::memcpy(&header_count, data.data() + 80, 4);
    if (!host_is_little_endian()) header_count = __builtin_bswap32(header_count);
    count = header_count;
    size_fits_binary = data.size() == kHeaderBytes + kTriangleBytes * static_cast<std::uint64_t>(count);
  }
  // ASCII starts with "solid" and holds no NUL byte; a binary file whose
  // header says "solid" but whose size is wrong is a broken binary file.
  Cursor probe(data, name);
  const bool says_solid = starts_with(probe.token(), "solid") &&
                          std::memchr(data.data(), '\0', std::min<std::size_t>(data.size(), 1024)) == nullptr;
  MeshSoup soup;
  if (size_fits_binary) {
    soup = read_binary(in, count);
  } else if (says_solid) {
    soup = read_ascii(in);
  } else if (data.size() >= kHeaderBytes) {
    in.fail_file("binary STL of " + std::to_string(data.size()) + " bytes, but its header announces " +
                 std::to_string(count) + " triangles (" +
                 std::to_string(kHeaderBytes + kTriangleBytes * static_cast<std::uint64_t>(count)) +
                 " bytes): truncated or not STL");
  } else {
    in.fail_file("too short for a binary STL and not an ASCII STL (no 'solid')");
  }
  require_faces(soup, in);
  return soup;
}

void write_stl(std::ostream& out, const MeshSoup& soup, bool binary) {
  if (binary) {
    std::string header = "libquad binary STL";
    header.resize(80, ' ');
    std::size_t count = 0;
    for (std::size_t f = 0; f < soup.num_faces(); ++f) count += soup.face_size(f) >= 3 ? soup.face_size(f) - 2 : 0;
    if (count > 0xffffffffu) throw MeshingError("write_mesh: too many triangles for binary STL");
    std::string data = header;
    data.reserve(kHeaderBytes + kTriangleBytes * count);
    const bool swap = !host_is_little_endian();
    auto put = [&](auto value) {
      char bytes[sizeof(value)];
      std::memcpy(bytes, &value, sizeof(value));
      if (swap) std::reverse(bytes, bytes + sizeof(value));
      data.append(bytes, sizeof(value));
    };
    put(static_cast<std::uint32_t>(count));
    for_each_triangle(soup, [&](const Vec3& a, const Vec3& b, const Vec3& c) {
      for (const Vec3& p : {unit_normal(a, b, c), a, b, c})
        for (int d = 0; d < 3; ++d) put(static_cast<float>(p[d]));
      put(static_cast<std::uint16_t>(0));
    });
    out.write(data.data(), static_cast<std::streamsize>(data.size()));
    return;
  }
  std::string text = "solid libquad\n";
  auto put_vector = [&](const char* keyword, const Vec3& p) {
    text += keyword;
    for (int d = 0; d < 3; ++d) {
      text += ' ';
      append_double(text, p[d]);
    }
    text += '\n';
  };
  for_each_triangle(soup, [&](const Vec3& a, const Vec3& b, const Vec3& c) {
    put_vector("facet normal", unit_normal(a, b, c));
    text += "  outer loop\n";
    for (const Vec3* p : {&a, &b, &c}) put_vector("    vertex", *p);
    text += "  endloop\nendfacet\n";
  });
  text += "endsolid libquad\n";
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
}

}  // namespace lq::io

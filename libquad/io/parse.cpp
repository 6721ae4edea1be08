#include "io/parse.hpp"

#include <algorithm>
#include <charconv>
#include <cctype>

namespace lq::io {

void Cursor::fail(const std::string& cause) const {
  const long line = 1 + std::count(begin_, std::min(p_, end_), '\n');
  throw InputError(name_ + ": line " + std::to_string(line) + ": " + cause);
}

void Cursor::fail_file(const std::string& cause) const { throw InputError(name_ + ": " + cause); }

void Cursor::skip_space_and_comments() {
  for (;;) {
    skip_space();
    if (p_ < end_ && *p_ == '#')
      next_line();
    else
      return;
  }
}

std::string_view Cursor::rest_of_line() {
  skip_blanks();
  const char* start = p_;
  const void* nl = std::memchr(p_, '\n', remaining());
  const char* stop = nl ? static_cast<const char*>(nl) : end_;
  p_ = nl ? stop + 1 : end_;
  while (stop > start && is_space(stop[-1])) --stop;
  return {start, static_cast<std::size_t>(stop - start)};
}

std::string_view Cursor::line_token() {
  skip_blanks();
  const char* start = p_;
  while (p_ < end_ && !is_space(*p_)) ++p_;
  return {start, static_cast<std::size_t>(p_ - start)};
}

double Cursor::line_double() {
  skip_blanks();
  const char* start = p_;
  if (p_ < end_ && *p_ == '+') ++p_;  // from_chars takes no leading '+'
  double value = 0;
  const auto [next, ec] = std::from_chars(p_, end_, value);
  if (ec != std::errc() || (next < end_ && !is_space(*next))) {
    p_ = start;
    const std::string_view bad = line_token();
    p_ = start;
    fail(bad.empty() ? "expected a number, found the end of the line"
                     : "expected a number, found '" + std::string(bad.substr(0, 40)) + "'");
  }
  p_ = next;
  return value;
}

bool Cursor::try_line_integer(long long& value) {
  skip_blanks();
  const char* start = p_;
  if (p_ < end_ && *p_ == '+') ++p_;
  const auto [next, ec] = std::from_chars(p_, end_, value);
  if (ec != std::errc() || (next < end_ && !is_space(*next))) {
    p_ = start;
    return false;
  }
  p_ = next;
  return true;
}

long long Cursor::line_integer() {
  long long value = 0;
  if (!try_line_integer(value)) {
    const char* start = p_;
    const std::string_view bad = line_token();
    p_ = start;
    fail(bad.empty() ? "expected an integer, found the end of the line"
                     : "expected an integer, found '" + std::string(bad.substr(0, 40)) + "'");
  }
  return value;
}

void Cursor::need(std::size_t bytes, const char* what) const {
  if (remaining() < bytes)
    fail_file(std::string("truncated: ") + what + " needs " + std::to_string(bytes) + " bytes, " +
              std::to_string(remaining()) + " left");
}

std::size_t Cursor::checked_count(long long n, std::size_t min_bytes, const char* what) const {
  if (n < 0) fail(std::string("negative ") + what + " count " + std::to_string(n));
  if (static_cast<unsigned long long>(n) > remaining() / std::max<std::size_t>(min_bytes, 1))
    fail(std::string(what) + " count " + std::to_string(n) + " cannot fit in the " +
         std::to_string(remaining()) + " bytes left (truncated or corrupt file)");
  return static_cast<std::size_t>(n);
}

bool host_is_little_endian() {
  const std::uint16_t one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
         });
}

bool starts_with(std::string_view text, std::string_view prefix) {
  return text.size() >= prefix.size() && iequals(text.substr(0, prefix.size()), prefix);
}

void assign_groups(MeshSoup& soup, const std::vector<int>& face_group, std::vector<std::string> names) {
  soup.face_surface.clear();
  if (names.empty()) return;
  int default_id = -1;
  soup.face_surface.resize(face_group.size());
  for (std::size_t f = 0; f < face_group.size(); ++f) {
    if (face_group[f] < 0 && default_id < 0) {
      const auto it = std::find(names.begin(), names.end(), "default");
      default_id = static_cast<int>(it - names.begin());
      if (it == names.end()) names.push_back("default");
    }
    soup.face_surface[f] = face_group[f] < 0 ? default_id : face_group[f];
  }
  soup.surface_names = std::move(names);
}

void require_faces(const MeshSoup& soup, const Cursor& in) {
  if (soup.num_faces() == 0) in.fail_file("no triangles");
}

void append_double(std::string& out, double x) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, x);
  out.append(buffer, result.ptr);
}

void append_int(std::string& out, long long x) {
  char buffer[24];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, x);
  out.append(buffer, result.ptr);
}

void drain(std::ostream& out, std::string& text, std::size_t threshold) {
  if (text.size() < threshold) return;
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  text.clear();
}

std::array<unsigned char, 3> surface_color(int id) {
  // Multiplying by an odd constant is a bijection modulo 2^24: distinct ids
  // (below 2^24) get distinct colours, so a reader can recover the surfaces.
  const std::uint32_t c = (static_cast<std::uint32_t>(id) * 2654435761u + 0x3c6ef3u) & 0xffffffu;
  return {static_cast<unsigned char>(c >> 16), static_cast<unsigned char>(c >> 8), static_cast<unsigned char>(c)};
}

std::array<unsigned char, 3> label_color(int label) {
  if (label == 0) return {230, 60, 40};   // red
  if (label == 1) return {40, 90, 230};   // blue
  return {160, 160, 160};                 // unlabelled: grey
}

void check_soup_for_writing(const MeshSoup& soup) {
  const int n = static_cast<int>(soup.points.size());
  if (soup.face_offsets.empty() || soup.face_offsets.back() != soup.face_vertices.size())
    throw MeshingError("write_mesh: face offsets do not match the face vertices");
  for (int v : soup.face_vertices)
    if (v < 0 || v >= n) throw MeshingError("write_mesh: face index " + std::to_string(v) + " out of range");
  for (const auto& line : soup.lines)
    if (line[0] < 0 || line[0] >= n || line[1] < 0 || line[1] >= n)
      throw MeshingError("write_mesh: line index out of range");
  if (!soup.face_surface.empty() && soup.face_surface.size() != soup.num_faces())
    throw MeshingError("write_mesh: face_surface has the wrong size");
  for (int s : soup.face_surface)
    if (s < 0) throw MeshingError("write_mesh: negative surface id");
  if (!soup.vertex_label.empty() && soup.vertex_label.size() != soup.points.size())
    throw MeshingError("write_mesh: vertex_label has the wrong size");
  if (!soup.line_tag.empty() && soup.line_tag.size() != soup.lines.size())
    throw MeshingError("write_mesh: line_tag has the wrong size");
  if (!soup.edge_nodes.empty() &&
      (soup.edge_nodes.size() != soup.face_vertices.size() || soup.line_mid_nodes.size() != soup.lines.size()))
    throw MeshingError("write_mesh: second-order nodes missing for some elements");
  for (const auto* nodes : {&soup.edge_nodes, &soup.line_mid_nodes})
    for (int v : *nodes)
      if (v < 0 || v >= n) throw MeshingError("write_mesh: second-order node " + std::to_string(v) + " out of range");
}

}  // namespace lq::io

// OFF and its variants ([ST][C][N]OFF): one vertex or face per line, '#'
// comments, optional face colours after the indices (distinct colours become
// surfaces in order of first appearance).
#include <map>

#include "io/parse.hpp"

namespace lq::io {
namespace {

// A header keyword [ST][C][N]OFF; the prefixes only add numbers that we skip.
bool is_off_header(std::string_view word) {
  if (starts_with(word, "ST")) word.remove_prefix(2);
  if (starts_with(word, "C")) word.remove_prefix(1);
  if (starts_with(word, "N")) word.remove_prefix(1);
  return iequals(word, "OFF");
}

long long header_count(Cursor& in) {
  in.skip_space_and_comments();
  if (in.at_end()) in.fail("the header ends before its counts");
  return in.line_integer();
}

bool at_line_data_end(Cursor& in) { return in.at_line_end() || *in.position() == '#'; }

}  // namespace

MeshSoup read_off(std::string_view data, const std::string& name) {
  Cursor in(data, name);
  in.skip_space_and_comments();
  const std::string_view header = in.line_token();
  if (!is_off_header(header)) in.fail("not an OFF file (header '" + std::string(header.substr(0, 40)) + "')");
  const std::size_t num_vertices = in.checked_count(header_count(in), 6, "vertex");
  const std::size_t num_faces = in.checked_count(header_count(in), 8, "face");
  header_count(in);  // the edge count, which nobody keeps right
  in.next_line();

  MeshSoup soup;
  soup.points.resize(num_vertices);
  for (std::size_t i = 0; i < num_vertices; ++i) {
    in.skip_space_and_comments();
    if (in.at_end())
      in.fail("the file ends after " + std::to_string(i) + " of " + std::to_string(num_vertices) + " vertices");
    for (int d = 0; d < 3; ++d) soup.points[i][d] = in.line_double();
    in.next_line();  // normal, colour, texture coordinates
  }

  std::map<std::vector<double>, int> color_id;
  std::vector<std::string> color_names;
  std::vector<int> face_color(num_faces, -1);
  std::vector<double> color;
  soup.face_vertices.reserve(3 * num_faces);
  soup.face_offsets.reserve(num_faces + 1);
  for (std::size_t f = 0; f < num_faces; ++f) {
    in.skip_space_and_comments();
    if (in.at_end())
      in.fail("the file ends after " + std::to_string(f) + " of " + std::to_string(num_faces) + " faces");
    const long long n = in.line_integer();
    if (n < 3) in.fail("face with " + std::to_string(n) + " vertices");
    in.checked_count(n, 2, "face vertex");
    for (long long i = 0; i < n; ++i) {
      const long long v = in.line_integer();
      if (v < 0 || v >= static_cast<long long>(num_vertices))
        in.fail("face index " + std::to_string(v) + " is out of range (" + std::to_string(num_vertices) +
                " vertices)");
      soup.face_vertices.push_back(static_cast<int>(v));
    }
    soup.face_offsets.push_back(soup.face_vertices.size());
    color.clear();
    std::string color_text;
    while (!at_line_data_end(in)) {
      if (color.size() == 4) in.fail("more than 4 colour values after a face");
      const char* start = in.position();
      color.push_back(in.line_double());
      if (!color_text.empty()) color_text += ' ';
      color_text.append(start, in.position());
    }
    if (color.size() == 2) in.fail("2 colour values after a face (expected 1, 3 or 4)");
    if (!color.empty()) {
      auto [it, added] = color_id.emplace(color, static_cast<int>(color_names.size()));
      if (added) color_names.push_back(color_text);
      face_color[f] = it->second;
    }
    in.next_line();
  }
  in.skip_space_and_comments();
  if (!in.at_end()) in.fail("more data than the header announces");
  require_faces(soup, in);
  assign_groups(soup, face_color, std::move(color_names));
  return soup;
}

void write_off(std::ostream& out, const MeshSoup& soup) {
  const bool colored = !soup.face_surface.empty() || !soup.vertex_label.empty();
  std::string text = colored ? "COFF\n" : "OFF\n";
  append_int(text, static_cast<long long>(soup.points.size()));
  text += ' ';
  append_int(text, static_cast<long long>(soup.num_faces()));
  text += " 0\n";
  auto put_color = [&](const std::array<unsigned char, 3>& rgb) {
    for (unsigned char channel : rgb) {
      text += ' ';
      append_int(text, channel);
    }
    text += " 255";
  };
  for (std::size_t i = 0; i < soup.points.size(); ++i) {
    for (int d = 0; d < 3; ++d) {
      if (d) text += ' ';
      append_double(text, soup.points[i][d]);
    }
    // COFF gives every vertex a colour: the label's, grey without labels.
    if (colored) put_color(label_color(soup.vertex_label.empty() ? -1 : soup.vertex_label[i]));
    text += '\n';
    drain(out, text);
  }
  for (std::size_t f = 0; f < soup.num_faces(); ++f) {
    append_int(text, static_cast<long long>(soup.face_size(f)));
    for (std::size_t i = 0; i < soup.face_size(f); ++i) {
      text += ' ';
      append_int(text, soup.face(f)[i]);
    }
    if (!soup.face_surface.empty()) put_color(surface_color(soup.face_surface[f]));
    text += '\n';
    drain(out, text);
  }
  drain(out, text, 0);
}

}  // namespace lq::io

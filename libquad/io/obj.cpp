// Wavefront OBJ: v, f (v, v/vt, v//vn, v/vt/vn; negative = relative), groups
// (g, o, usemtl) as surfaces, "#lq " comment lines as sidecar records.
#include <algorithm>
#include <charconv>
#include <climits>
#include <unordered_map>

#include "io/parse.hpp"

namespace lq::io {
namespace {

constexpr std::string_view kSidecarPrefix = "#lq ";

// The integer of a group name "s<integer>" (our writer's names), or -1.
long long writer_surface_id(const std::string& name) {
  if (name.size() < 2 || name.size() > 10 || name[0] != 's') return -1;
  long long id = -1;
  const auto [end, ec] = std::from_chars(name.data() + 1, name.data() + name.size(), id);
  return ec == std::errc() && end == name.data() + name.size() ? id : -1;
}

// Groups whose names are all "s<id>" keep those ids, so a written model reads back unchanged.
void keep_writer_ids(MeshSoup& soup, std::size_t num_faces) {
  if (soup.surface_names.empty()) return;
  std::vector<int> id(soup.surface_names.size());
  for (std::size_t g = 0; g < id.size(); ++g) {
    const long long n = writer_surface_id(soup.surface_names[g]);
    // Ids far above the face count are not ours: keep the dense numbering.
    if (n < 0 || n > static_cast<long long>(num_faces) + 1024) return;
    id[g] = static_cast<int>(n);
  }
  for (int& s : soup.face_surface) s = id[s];
  const int max_id = *std::max_element(id.begin(), id.end());
  soup.surface_names.resize(max_id + 1);
  for (int s = 0; s <= max_id; ++s) soup.surface_names[s] = "s" + std::to_string(s);
}

}  // namespace

MeshSoup read_obj(std::string_view data, const std::string& name) {
  Cursor in(data, name);
  MeshSoup soup;
  std::vector<int> face_group;
  std::vector<std::string> group_names;
  std::unordered_map<std::string, int> group_id;
  std::string current_group;  // empty: before any group
  int current_id = -1;        // id of current_group, given when its first face comes
  std::size_t ignored_statements = 0;
  std::vector<long long> raw;  // one face's indices as written

  // Every pass consumes at least one character.
  while (!in.at_end()) {
    in.skip_blanks();
    if (in.at_end()) break;
    const char c = *in.position();
    if (c == '\n') {
      in.advance(1);
      continue;
    }
    if (c == '#') {
      if (std::string_view(in.position(), std::min(in.remaining(), kSidecarPrefix.size())) == kSidecarPrefix) {
        in.advance(kSidecarPrefix.size());
        soup.sidecar.emplace_back(in.rest_of_line());
      } else {
        in.next_line();
      }
      continue;
    }
    const std::string_view keyword = in.line_token();
    if (keyword == "v") {
      Vec3 p;
      for (int d = 0; d < 3; ++d) p[d] = in.line_double();
      soup.points.push_back(p);
      in.next_line();  // w or a vertex colour
    } else if (keyword == "f") {
      raw.clear();
      for (std::string_view corner = in.line_token(); !corner.empty(); corner = in.line_token()) {
        long long index = 0;
        const auto [end, ec] = std::from_chars(corner.data(), corner.data() + corner.size(), index);
        if (ec != std::errc() || (end != corner.data() + corner.size() && *end != '/'))
          in.fail("bad face corner '" + std::string(corner.substr(0, 40)) + "'");
        if (index == 0) in.fail("face index 0 (OBJ indices start at 1)");
        // Negative indices count back from the last vertex read so far.
        const long long v = index > 0 ? index - 1 : static_cast<long long>(soup.points.size()) + index;
        if (v < 0) in.fail("face index " + std::to_string(index) + " refers before the first vertex");
        if (v >= INT_MAX) in.fail("face index " + std::to_string(index) + " is out of range");
        raw.push_back(v);
      }
      if (raw.size() < 3) in.fail("face with " + std::to_string(raw.size()) + " vertices");
      soup.face_vertices.insert(soup.face_vertices.end(), raw.begin(), raw.end());
      soup.face_offsets.push_back(soup.face_vertices.size());
      if (current_id < 0 && !current_group.empty()) {
        auto [it, added] = group_id.emplace(current_group, static_cast<int>(group_names.size()));
        if (added) group_names.push_back(current_group);
        current_id = it->second;
      }
      face_group.push_back(current_id);
      in.next_line();
    } else if (keyword == "g" || keyword == "o" || keyword == "usemtl") {
      const std::string_view group = in.rest_of_line();
      current_group = group.empty() ? "default" : std::string(group);
      current_id = -1;
    } else if (keyword == "vt" || keyword == "vn" || keyword == "vp" || keyword == "s" || keyword == "mtllib") {
      in.next_line();
    } else {
      ++ignored_statements;  // l, curves, and anything unknown
      in.next_line();
    }
  }
  require_faces(soup, in);
  const std::size_t num_points = soup.points.size();
  for (int v : soup.face_vertices)
    if (static_cast<std::size_t>(v) >= num_points)
      in.fail_file("face index " + std::to_string(v + 1) + " is out of range (" + std::to_string(num_points) +
                   " vertices)");
  assign_groups(soup, face_group, std::move(group_names));
  keep_writer_ids(soup, soup.num_faces());
  if (ignored_statements > 0)
    soup.warnings.push_back(name + ": " + std::to_string(ignored_statements) + " unsupported OBJ statements ignored");
  return soup;
}

void write_obj(std::ostream& out, const MeshSoup& soup) {
  std::string text;
  for (const std::string& line : soup.sidecar) {
    text += kSidecarPrefix;
    text += line;
    text += '\n';
  }
  for (std::size_t i = 0; i < soup.points.size(); ++i) {
    text += 'v';
    for (int d = 0; d < 3; ++d) {
      text += ' ';
      append_double(text, soup.points[i][d]);
    }
    if (!soup.vertex_label.empty()) {
      const auto color = label_color(soup.vertex_label[i]);
      for (unsigned char channel : color) {
        text += ' ';
        append_double(text, channel / 255.0);
      }
    }
    text += '\n';
    drain(out, text);
  }
  // Faces in their own order, a "g s<id>" line wherever the surface changes:
  // a model written and read back keeps its face order (quadmesh hands stages
  // over in memory exactly as the piped tools do through OBJ).
  int group = -1;
  for (std::size_t f = 0; f < soup.num_faces(); ++f) {
    if (!soup.face_surface.empty() && soup.face_surface[f] != group) {
      group = soup.face_surface[f];
      text += "g s";
      append_int(text, group);
      text += '\n';
    }
    text += 'f';
    for (std::size_t i = 0; i < soup.face_size(f); ++i) {
      text += ' ';
      append_int(text, soup.face(f)[i] + 1);
    }
    text += '\n';
    drain(out, text);
  }
  drain(out, text, 0);
}

}  // namespace lq::io

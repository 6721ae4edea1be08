#include "optimize/second_order.hpp"

#include <algorithm>
#include <unordered_map>

#include "optimize/projection.hpp"

namespace lq {

SecondOrderReport add_second_order_nodes(MeshSoup& soup, const Model& t0) {
  const T0Projector projector(t0);
  SecondOrderReport report;
  std::unordered_map<std::uint64_t, int> middle;  // edge -> its middle node
  auto node = [&](int a, int b, auto&& project) {
    const auto [it, added] = middle.emplace(edge_key(a, b), -1);
    if (added) {
      const Vec3 chord = 0.5 * (soup.points[a] + soup.points[b]);
      const Vec3 p = project(chord);
      report.max_lift = std::max(report.max_lift, (p - chord).norm());
      it->second = static_cast<int>(soup.points.size());
      soup.points.push_back(p);
      ++report.nodes;
    }
    return it->second;
  };
  // Curve edges first, so that they are projected onto their curve.
  soup.line_mid_nodes.clear();
  for (std::size_t l = 0; l < soup.lines.size(); ++l) {
    const int curve = soup.line_tag.empty() ? 0 : soup.line_tag[l];
    int hint = -1;
    soup.line_mid_nodes.push_back(node(soup.lines[l][0], soup.lines[l][1], [&](const Vec3& p) {
      return projector.has_curve(curve) ? projector.onto_curve(p, curve, hint) : p;
    }));
  }
  soup.edge_nodes.assign(soup.face_vertices.size(), -1);
  for (std::size_t f = 0; f < soup.num_faces(); ++f) {
    const int surface = soup.face_surface.empty() ? 0 : soup.face_surface[f];
    const std::size_t n = soup.face_size(f);
    int hint = -1;
    for (std::size_t i = 0; i < n; ++i)
      soup.edge_nodes[soup.face_offsets[f] + i] = node(soup.face(f)[i], soup.face(f)[(i + 1) % n], [&](const Vec3& p) {
        return projector.has_surface(surface) ? projector.onto_surface(p, surface, hint) : p;
      });
  }
  if (!soup.vertex_label.empty()) soup.vertex_label.resize(soup.points.size(), -1);
  return report;
}

}  // namespace lq

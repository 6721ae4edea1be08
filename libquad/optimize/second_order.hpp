// Second-order elements for solvers that want them (quadmesh --order 2): a
// node in the middle of every edge, projected onto T0, onto its curve for a
// curve edge, so that the curved elements follow the surface the quads
// stand for, not their chords.
#pragma once

#include "core/model.hpp"
#include "core/soup.hpp"

namespace lq {

struct SecondOrderReport {
  int nodes = 0;          // middle nodes added, one per edge
  double max_lift = 0;    // largest move of a middle node from its chord's midpoint
};

// Adds the middle nodes to a soup of model_soup (point i = model vertex i,
// face_surface the surfaces, lines the curve edges with line_tag = curve id)
// written from a mesh of t0: soup.edge_nodes and soup.line_mid_nodes, the
// new points appended (label -1 when the soup has labels). An edge shared by
// several faces, sheets of a non-manifold curve among them, gets one node.
SecondOrderReport add_second_order_nodes(MeshSoup& soup, const Model& t0);

}  // namespace lq

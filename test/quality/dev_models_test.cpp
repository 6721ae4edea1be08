#include <catch2/catch.hpp>

#include <filesystem>
#include <random>

#include "io/model_io.hpp"
#include "quality/quality.hpp"

using namespace lq;

namespace {
// The dev model's path, or "" (with a warning) when the folder is absent.
std::string dev_model(const std::string& name) {
  const std::string path = std::string(LQ_DEV_MODELS) + "/" + name;
  if (!std::filesystem::exists(path)) {
    WARN("dev model " << path << " is absent: skipped");
    return "";
  }
  return path;
}
}  // namespace

TEST_CASE("dev models: non-manifold edge counts of the MANIFEST", "[quality][dev]") {
  for (const auto& [name, expected] : {std::pair<const char*, int>{"mv_gmsh_compsolid.msh", 30},
                                      {"mv_gmsh_t20_slices.msh", 204},
                                      {"mv_gmsh_t16.msh", 0}}) {
    const std::string path = dev_model(name);
    if (path.empty()) continue;
    CHECK(count_nonmanifold_edges(read_model<TriMesh>(path)) == expected);
  }
}

TEST_CASE("dev models: a closed genus-0 part's surfaces add up to Euler 2", "[quality][dev]") {
  const std::string path = dev_model("cad_gmsh_part.msh");
  if (path.empty()) return;
  const Model part = read_model<TriMesh>(path);
  const std::vector<SurfaceTopology> surfaces = surface_topology(part);
  CHECK(surfaces.size() == 26);  // MANIFEST: 26 surface tags
  // Gluing the surfaces along their boundary loops: V - E + F of the whole is the
  // sum of the surfaces' Euler numbers minus what the shared curves count twice.
  int faces = 0;
  for (const SurfaceTopology& s : surfaces) faces += s.faces;
  CHECK(faces == 5546);
  const int vertices = part.num_model_vertices, edges = static_cast<int>(part.mesh.n_edges());
  CHECK(vertices - edges + faces == 2);
}

TEST_CASE("dev models: tree queries agree with brute force, self-distance is 0", "[quality][dev]") {
  const std::string path = dev_model("org_c3d_spot.obj");
  if (path.empty()) return;
  const Model spot = read_model<TriMesh>(path);
  const TriangleTree tree(spot.mesh);
  std::mt19937 rng(3);
  std::uniform_int_distribution<std::size_t> pick(0, tree.triangles().size() - 1);
  std::normal_distribution<double> offset(0, 0.02 * tree.bbox_diagonal());
  for (int i = 0; i < 200; ++i) {
    const auto& t = tree.triangles()[pick(rng)];
    const Vec3 p = (t.a + t.b + t.c) / 3 + Vec3(offset(rng), offset(rng), offset(rng));
    double best = std::numeric_limits<double>::infinity();
    for (const auto& u : tree.triangles()) best = std::min(best, (closest_point_on_triangle(p, u.a, u.b, u.c) - p).norm());
    CHECK(tree.closest(p).distance == Approx(best).margin(1e-12));
    CHECK(tree.closest(p, FaceHandle(t.face)).distance == Approx(best).margin(1e-12));
  }
  CHECK(hausdorff_distance(tree, tree).value() < 1e-12 * tree.bbox_diagonal());  // rounding only
}

// quad-points as a command: records that read back to the points the library
// makes from the same fields, the same on a pipe, a point cloud, stats, exit codes.
#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

#include "core/shapes.hpp"
#include "field/field_records.hpp"
#include "io/model_io.hpp"
#include "points_checks.hpp"

using namespace lq;

namespace {

std::string quote(const std::string& s) { return "'" + s + "'"; }

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> point_lines(const std::vector<std::string>& records) {
  std::vector<std::string> points;
  for (const std::string& r : records)
    if (r.compare(0, 6, "point ") == 0) points.push_back(r);
  return points;
}

}  // namespace

TEST_CASE("quad-points: records, pipe, cloud, stats, exit codes", "[points][tool]") {
  const std::string tool = std::string(LQ_BIN_DIR) + "/quad-points";
  if (access(tool.c_str(), X_OK) != 0) {
    WARN("skipped: no " << tool);
    return;
  }
  char pattern[] = "/tmp/lq_points_XXXXXX";
  REQUIRE(mkdtemp(pattern) != nullptr);
  const std::string dir = pattern;
  const std::string in = dir + "/in.obj", out = dir + "/out.obj", piped = dir + "/piped.obj",
                    cloud = dir + "/cloud.ply", stats = dir + "/stats.json";
  write_model(in, test::classified(shapes::two_boxes(4)));
  REQUIRE(std::system((quote(tool) + " " + quote(in) + " -o " + quote(out) + " --size 0.15 --cloud " + quote(cloud) +
                       " --stats " + quote(stats) + " -q")
                          .c_str()) == 0);
  const Model model = read_model<TriMesh>(out);
  REQUIRE(model.classified);
  const std::vector<std::string> records = point_lines(model.stage_records);
  const PointSet set = points_from_records(model.stage_records, model, out);
  REQUIRE(set.points.size() == records.size());
  CHECK(set.num_curve_points > 0);
  test::check_on_t0(model, set, 1e-12 * bbox_diagonal(model.mesh));
  test::check_curves_and_corners(model, set);

  // The fields travel with the points: the library makes the same points from them.
  const CrossField cross = cross_field_from_records(model.stage_records, model, out);
  const SizeField size = size_field_from_records(model.stage_records, model, out);
  CHECK(point_records(generate_points(model, cross, size), model) == records);
  test::check_exclusion(model, cross, size, set, PointOptions().alpha);

  // On a pipe, twice: the second run reads the fields from the first one's records.
  REQUIRE(std::system((quote(tool) + " " + quote(in) + " --size 0.15 -q | " + quote(tool) + " - -o - -q > " +
                       quote(piped))
                          .c_str()) == 0);
  const Model again = read_model<TriMesh>(piped);
  CHECK(point_lines(again.stage_records) == records);

  const std::string ply = read_text(cloud);
  CHECK(ply.find("element vertex " + std::to_string(set.points.size()) + "\n") != std::string::npos);
  CHECK(ply.find("property uchar red") != std::string::npos);
  const std::string json = read_text(stats);
  int surface_points = 0;
  for (const GeneratedPoint& p : set.points) surface_points += p.kind == PointKind::surface ? 1 : 0;
  CHECK(json.find("\"surface_points\": " + std::to_string(surface_points) + ",") != std::string::npos);
  CHECK(json.find("\"mean_walk_triangles\"") != std::string::npos);

  CHECK(WEXITSTATUS(std::system((quote(tool) + " " + quote(dir + "/missing.obj") + " -o " + quote(out) + " -q 2>/dev/null").c_str())) == 3);
  CHECK(WEXITSTATUS(std::system((quote(tool) + " " + quote(in) + " -o " + quote(out) + " --alpha 0 -q 2>/dev/null").c_str())) == 3);
  CHECK(WEXITSTATUS(std::system((quote(tool) + " --no-such-flag 2>/dev/null").c_str())) == 2);
  for (const std::string& f : {in, out, piped, cloud, stats, sidecar_path(in), sidecar_path(out)}) std::remove(f.c_str());
  rmdir(dir.c_str());
}

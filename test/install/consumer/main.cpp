// A program that uses the installed libquad (docs/API.md shows this file): two
// unit cubes sharing a face, meshed into quads stage by stage and then in one
// call, each result checked to be all-quad with no inverted quad.
#include <cstdio>

#include <core/shapes.hpp>
#include <pipeline/pipeline.hpp>

namespace {

// The stages one by one, with their default options but the size.
lq::QuadModel mesh_by_stages(lq::Model t0, const lq::SizeOptions& size) {
  lq::classify(t0);  // surfaces, feature curves, corners
  const lq::CrossField cross = lq::compute_cross_field(t0);
  const lq::SizeField sizes = lq::compute_size_field(t0, size);
  const lq::PointSet points = lq::generate_points(t0, cross, sizes);
  lq::Model t1 = t0;  // t0 stays the surface the quads are projected onto
  lq::remesh_to_points(t1, points);
  lq::QuadModel quads = lq::pair_triangles(t1);
  lq::smooth_quads(quads, t0);
  lq::regularize_quads(quads, t0);
  return quads;
}

// Prints the figures of a result; whether it is all-quad with no inverted quad.
bool check(const char* name, const lq::QuadModel& quads, const lq::Model& input) {
  const lq::QualityReport q = lq::measure_quality(quads, input);
  std::printf("%s: %d quads, %d other faces, %d inverted, sj_min %.3f, hausdorff_rel %.4f\n", name, q.quads,
              q.non_quads, q.inverted, q.sj_min, q.hausdorff_rel);
  return q.all_quad() && q.inverted == 0;
}

}  // namespace

int main() {
  try {
    // Eleven surfaces; the four edges of the shared square have three faces each.
    const lq::Model input = lq::build_model<lq::TriMesh>(lq::shapes::two_boxes(8));
    lq::SizeOptions size;
    size.size_rel = 0.05;  // edge length: 5% of the bounding-box diagonal

    const bool stages_ok = check("stages", mesh_by_stages(input, size), input);

    lq::PipelineOptions options;  // the same chain, as quadmesh runs it
    options.size = size;
    lq::Stats stats;
    const bool pipeline_ok = check("run_pipeline", lq::run_pipeline(input, options, stats), input);
    return stages_ok && pipeline_ok ? 0 : 1;
  } catch (const std::exception& e) {  // lq::InputError, lq::MeshingError
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
}

#include "pipeline/pipeline.hpp"

#include <sys/resource.h>

#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>

#include "core/error.hpp"
#include "core/stopwatch.hpp"
#include "field/field_records.hpp"
#include "optimize/projection.hpp"
#include "pipeline/cli.hpp"
#include "remesh/flip.hpp"
#include "remesh/refine.hpp"

namespace lq {
namespace {

// Twice the area over the sum of squared edge lengths: 0 for a flat triangle.
double triangle_quality(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double edges = (b - a).sqrnorm() + (c - b).sqrnorm() + (a - c).sqrnorm();
  return edges > 0 ? ((b - a) % (c - a)).norm() / edges : 0;
}

double surface_area(const TriMesh& mesh) {
  double area = 0;
  for (auto f : mesh.faces()) area += mesh.calc_face_area(f);
  return area;
}

}  // namespace

double SizeRequest::resolve(const Model& model) const {
  if (size < 0 || size_rel < 0 || quads < 0) throw InputError("the requested size must be positive");
  if (size > 0) return size;
  if (quads > 0) return std::sqrt(surface_area(model.mesh) / quads);
  if (size_rel > 0) return size_rel * bbox_diagonal(model.mesh);
  return 0;
}

SizeRequest size_request(const cli::CommandLine& cmd) {
  return {cmd.number("--size", 0), cmd.number("--size-rel", 0), cmd.integer("--quads", 0)};
}

SizeOptions size_options(const cli::CommandLine& cmd, const Model& model) {
  SizeOptions size;
  size.size = cmd.number("--size", 0);
  size.size_rel = cmd.number("--size-rel", size.size_rel);
  size.quads = cmd.integer("--quads", 0);
  size.size_min = cmd.number("--size-min", 0);
  size.size_max = cmd.number("--size-max", 0);
  size.gradation = cmd.number("--gradation", size.gradation);
  size.points_per_turn = cmd.integer("--points-per-turn", size.points_per_turn);
  size.curvature = !cmd.has("--no-curvature");
  size.small_features = !cmd.has("--no-small-features");
  if (cmd.has("--size-field")) size.prescribed = read_size_file(cmd.text("--size-field"), model);
  return size;
}

ClassifyReport classify_stage(Model& model, const ClassifyOptions& options) {
  ClassifyReport report = classify(model, options);
  model.classified = true;
  return report;
}

Fields compute_fields(const Model& model, const SizeOptions& size, const CrossFieldOptions& cross) {
  return {compute_cross_field(model, cross), compute_size_field(model, size)};
}

Fields field_stage(Model& model, const SizeOptions& size, const CrossFieldOptions& cross) {
  Fields fields = compute_fields(model, size, cross);
  std::vector<std::string> records = without_field_records(model.stage_records);
  for (auto&& more : {cross_field_records(fields.cross, model), size_field_records(fields.size, model)})
    records.insert(records.end(), more.begin(), more.end());
  model.stage_records = std::move(records);
  return fields;
}

PointSet points_stage(Model& model, const Fields& fields, const PointOptions& options, PointReport* report) {
  PointSet points = generate_points(model, fields.cross, fields.size, options, report);
  std::vector<std::string> records = without_point_records(model.stage_records);
  const std::vector<std::string> more = point_records(points, model);
  records.insert(records.end(), more.begin(), more.end());
  model.stage_records = std::move(records);
  return points;
}

RemeshReport remesh_stage(Model& model, const PointSet& points, const RemeshOptions& options) {
  return remesh_to_points(model, points, options).report;
}

QuadModel pair_stage(Model& model, const SizeRequest& size, const PairOptions& options, PairReport* report) {
  if (!model.classified) classify_stage(model, ClassifyOptions{});
  bool labeled = true;
  for (auto v : model.mesh.vertices()) labeled = labeled && model.label(v) != Model::kNone;
  if (labeled) return pair_triangles(model, options, report);
  // Pairing turns two triangles into a quad whose edges are triangle edges:
  // edges up to 4h/3 give quads of edge length about h.
  RefineOptions refine;
  const double h = size.resolve(model);
  refine.max_edge_length = h * 4.0 / 3.0;
  const int first_added = static_cast<int>(model.mesh.n_vertices());
  refine_uniformly(model, refine);
  collapse_short_edges(model, h / 8, h / 20, first_added);
  delaunay_flips(model);
  split_curve_ears(model);
  return pair_triangles(model, options, report);
}

Model reference_surface(const QuadModel& quads) {
  QuadModel compacted = quads;
  compact(compacted);
  MeshSoup polygons = model_to_soup(compacted);
  MeshSoup triangles;
  triangles.points = polygons.points;
  triangles.surface_names = polygons.surface_names;
  for (std::size_t f = 0; f < polygons.num_faces(); ++f) {
    const int* v = polygons.face(f);
    const std::size_t n = polygons.face_size(f);
    const int surface = polygons.face_surface.empty() ? -1 : polygons.face_surface[f];
    // Quads along the diagonal whose worse triangle is the better one (a quad
    // with a Steiner point on an edge has a straight corner: never cut there),
    // larger polygons as fans.
    std::size_t first = 0;
    if (n == 4) {
      auto worse = [&](std::size_t k) {
        const Vec3 &a = polygons.points[v[k]], &b = polygons.points[v[(k + 1) % 4]],
                   &c = polygons.points[v[(k + 2) % 4]], &d = polygons.points[v[(k + 3) % 4]];
        return std::min(triangle_quality(a, b, c), triangle_quality(a, c, d));
      };
      if (worse(1) > worse(0)) first = 1;
    }
    for (std::size_t i = 1; i + 1 < n; ++i)
      triangles.add_face({v[first], v[(first + i) % n], v[(first + i + 1) % n]}, surface);
  }
  // Keep every triangle, even a flat one: the reference is only projected onto.
  BuildOptions keep_all;
  keep_all.degenerate_ratio = -1;
  BuildReport build;
  Model reference = build_model<TriMesh>(triangles, keep_all, &build);
  apply_sidecar(sidecar_of(compacted), build.point_model, reference, "reference");
  return reference;
}

RegularizeReport optimize_stage(QuadModel& quads, const Model& t0, const SmoothOptions& smooth,
                                const RegularizeOptions& regularize, const T0Projector* projector) {
  std::optional<T0Projector> own;
  if (!projector) projector = &own.emplace(t0);
  smooth_quads(quads, t0, smooth, nullptr, projector);  // compacts
  return regularize_quads(quads, t0, regularize, projector);  // compacts what it changed
}

bool keep_default_optimization_if_better(QuadModel& optimized, QuadModel paired, const Model& t0,
                                         RegularizeReport* report, const T0Projector* projector) {
  const RegularizeReport default_report = optimize_stage(paired, t0, SmoothOptions{}, RegularizeOptions{}, projector);
  // The figures of quad-stats.
  auto min_and_mean = [](const QuadModel& quads) {
    const QualityReport quality = measure_quality(quads);
    return std::make_pair(quality.sj_min, quality.sj_mean);
  };
  if (min_and_mean(paired) <= min_and_mean(optimized)) return false;
  optimized = std::move(paired);
  if (report) *report = default_report;
  return true;
}

QuadModel run_pipeline(Model model, const PipelineOptions& options, Stats& stats, Model* t0_out) {
  // The stages' shares of a typical run (bench/: the remesh and the
  // optimisation dominate); the direct method skips field, points and remesh.
  const bool frontal = options.method == Method::frontal;
  auto starts = [&](const char* stage, double done) {
    if (options.progress) options.progress(stage, done);
  };
  Stopwatch watch;
  starts("classify", 0);
  stats.input_vertices = model.num_model_vertices;
  stats.input_triangles = static_cast<int>(model.mesh.n_faces());
  stats.bbox_diagonal = bbox_diagonal(model.mesh);
  stats.classification = classify_stage(model, options.classify);
  stats.time.push_back({"classify", watch.lap()});

  model = handoff(model);
  const Model t0 = model;
  SizeRequest uniform;  // the direct method only: the frontal one pairs T1 as it is
  if (frontal) {
    // No field or point records, which only the tools write: the remesh takes
    // the points as they are and drops the stage records. Neither stage
    // changes the mesh: it stays the one the last handoff gave, which a pipe
    // would carry unchanged (reading back a read-back model gives it again).
    starts("field", 0.02);
    const Fields fields = compute_fields(model, options.size, options.cross);
    stats.singularities = static_cast<int>(fields.cross.singularities().size());
    stats.time.push_back({"field", watch.lap()});

    starts("points", 0.1);
    const PointSet points = generate_points(model, fields.cross, fields.size, options.points, &stats.points);
    stats.time.push_back({"points", watch.lap()});

    starts("remesh", 0.2);
    stats.remesh = remesh_stage(model, points, options.remesh);
    stats.time.push_back({"remesh", watch.lap()});
    model = handoff(model);
  } else {
    uniform = {options.size.size, options.size.size_rel, options.size.quads};
  }

  starts("quad", frontal ? 0.5 : 0.05);
  QuadModel quads = pair_stage(model, uniform, options.pair, &stats.pair);
  stats.steiner_points = stats.pair.steiner_points + stats.pair.curve_steiner_points;
  stats.time.push_back({"quad", watch.lap()});

  quads = handoff(quads);
  const QuadModel paired = options.never_worse_than_default ? quads : QuadModel{};
  starts("optimize", frontal ? 0.6 : 0.35);
  const T0Projector projector(t0);  // one for every optimisation stage below
  smooth_quads(quads, t0, options.smooth, nullptr, &projector);  // compacts
  stats.time.push_back({"optimize", watch.lap()});

  starts("regularize", frontal ? 0.75 : 0.65);
  stats.regularize = regularize_quads(quads, t0, options.regularize, &projector);  // compacts what it changed
  stats.time.push_back({"regularize", watch.lap()});
  if (options.never_worse_than_default) {
    starts("optimize", 0.85);
    keep_default_optimization_if_better(quads, paired, t0, &stats.regularize, &projector);
    stats.time.push_back({"optimize", watch.lap()});
  }

  stats.output_vertices = quads.num_model_vertices;
  for (auto f : quads.mesh.faces()) (f.valence() == 4 ? stats.quads : stats.non_quads)++;
  if (t0_out) *t0_out = t0;
  return quads;
}

double peak_rss_mb() {
  // VmHWM belongs to this program's address space; ru_maxrss would also keep
  // the peak of the process that forked us before exec (a benchmark driver).
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;  // kB
  struct rusage usage {};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;  // Linux reports KiB
}

std::string stats_json(const Stats& s) {
  std::ostringstream out;
  const ClassifyReport& c = s.classification;
  out << "{\n  \"input\": {\"vertices\": " << s.input_vertices << ", \"triangles\": " << s.input_triangles
      << ", \"surfaces\": " << c.surfaces << ", \"curves\": " << c.curves << ", \"corners\": " << c.corners
      << ", \"nonmanifold_edges\": " << c.nonmanifold_edges << ", \"boundary_loops\": " << c.boundary_loops
      << ", \"bbox_diagonal\": " << s.bbox_diagonal << "},\n  \"output\": {\"vertices\": " << s.output_vertices << ", \"quads\": " << s.quads
      << ", \"non_quads\": " << s.non_quads << ", \"steiner_points\": " << s.steiner_points << "},\n";
  // Per-stage figures beyond the contract's keys.
  const PointReport& p = s.points;
  const RemeshReport& r = s.remesh;
  out << "  \"stages\": {\"singularities\": " << s.singularities << ", \"curve_points\": "
      << p.corner_points + p.curve_points << ", \"surface_points\": " << p.surface_points
      << ", \"candidates\": " << p.candidates << ", \"rejected\": "
      << p.rejected_exclusion + p.rejected_left_surface + p.rejected_walk
      << ", \"mean_walk_triangles\": " << p.mean_walk_triangles() << ", \"originals\": " << r.originals
      << ", \"originals_removed\": " << r.originals_removed << ", \"removed_fraction\": " << r.removed_fraction()
      << ", \"label_flips\": " << s.pair.label_flips << ", \"irregular_before_regularize\": "
      << s.regularize.irregular_before << ", \"irregular_after_regularize\": " << s.regularize.irregular_after
      << "},\n";
  if (s.has_quality) out << "  \"quality\": {" << quality_json_fields(s.quality) << "},\n";
  // Every stage key is present; stages this build does not run count 0 s.
  out << "  \"time_s\": {";
  double total = 0;
  for (const char* stage : {"read", "classify", "field", "points", "remesh", "quad", "optimize", "regularize", "write"}) {
    double seconds = 0;
    for (const auto& [name, t] : s.time)
      if (name == stage) seconds += t;
    out << "\"" << stage << "\": " << seconds << ", ";
    total += seconds;
  }
  out << "\"total\": " << total << "},\n  \"peak_rss_mb\": " << s.peak_rss_mb << "\n}\n";
  return out.str();
}

}  // namespace lq

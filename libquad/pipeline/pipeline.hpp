// The whole chain in one process (quadmesh) and the stage steps the
// single-stage tools share with it, so that piped tools and quadmesh give the
// same mesh: each stage's result is handed to the next as a pipe would.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "classify/classify.hpp"
#include "field/cross_field.hpp"
#include "field/size_field.hpp"
#include "io/model_io.hpp"
#include "optimize/regularize.hpp"
#include "optimize/smooth.hpp"
#include "points/points.hpp"
#include "quad/quad_pair.hpp"
#include "quality/quality.hpp"
#include "remesh/remesh.hpp"

namespace lq {

// The requested uniform edge length: the first of size, quads, size_rel that
// is set (the order of SizeOptions).
struct SizeRequest {
  double size = 0;      // absolute edge length
  double size_rel = 0;  // fraction of the bounding-box diagonal
  int quads = 0;        // about this many quads: h = sqrt(area / quads)
  bool any() const { return size > 0 || size_rel > 0 || quads > 0; }
  // Throws InputError for a non-positive request (all unset gives 0).
  double resolve(const Model& model) const;
};

namespace cli {
class CommandLine;
}
// The request of the --size, --size-rel and --quads flags (unset ones 0).
SizeRequest size_request(const cli::CommandLine& cmd);
// The size field options of the size flags (--size, --size-rel (default 0.01),
// --quads, --size-min, --size-max, --gradation, --points-per-turn,
// --no-curvature, --no-small-features, --size-field); the prescribed field
// file is read against `model`.
SizeOptions size_options(const cli::CommandLine& cmd, const Model& model);

enum class Method {
  frontal,  // the paper: field, frontal points, continuous remesh, pairing of T1
  direct,   // pairing of T0 refined uniformly to the base size: no field, no points
};

// Told as each stage starts: its name and the share of a typical run's time
// that the stages before it take (0 to 1), for a progress line.
using ProgressCallback = std::function<void(const char* stage, double done)>;

struct PipelineOptions {
  Method method = Method::frontal;
  ProgressCallback progress;  // none by default
  ClassifyOptions classify;
  SizeOptions size;  // the direct method uses its uniform base size only
  CrossFieldOptions cross;
  PointOptions points;
  RemeshOptions remesh;
  PairOptions pair;
  SmoothOptions smooth;
  RegularizeOptions regularize;  // after the smoothing; sweeps = 0: off
  // Also optimise the paired quads with the default options and keep that
  // result when it is better (--optimize 2: never worse than the default).
  bool never_worse_than_default = false;
};

// Wall-clock seconds per stage, in pipeline order.
using StageTimes = std::vector<std::pair<std::string, double>>;

struct Stats {
  // Input T0 as classified.
  int input_vertices = 0, input_triangles = 0;
  double bbox_diagonal = 0;
  ClassifyReport classification;
  // Stages (the frontal method).
  int singularities = 0;
  PointReport points;
  RemeshReport remesh;
  PairReport pair;
  RegularizeReport regularize;
  // Output.
  int output_vertices = 0, quads = 0, non_quads = 0, steiner_points = 0;
  QualityReport quality;
  bool has_quality = false;
  StageTimes time;
  double peak_rss_mb = 0;
};

// Stage steps. Each takes the model the previous stage handed over.
// classify: classifies the model unless a sidecar already did.
ClassifyReport classify_stage(Model& model, const ClassifyOptions& options);
struct Fields {
  CrossField cross;
  SizeField size;
};
// The cross-field and the size field, no records (run_pipeline writes none).
Fields compute_fields(const Model& model, const SizeOptions& size, const CrossFieldOptions& cross = {});
// quad-field: compute_fields, appended to the model's stage records
// (replacing earlier field records).
Fields field_stage(Model& model, const SizeOptions& size, const CrossFieldOptions& cross = {});
// quad-points: the points of the fields, appended to the stage records.
PointSet points_stage(Model& model, const Fields& fields, const PointOptions& options = {},
                      PointReport* report = nullptr);
// quad-remesh: T0 and its points become T1 (labels on every vertex), without
// stage records.
RemeshReport remesh_stage(Model& model, const PointSet& points, const RemeshOptions& options = {});
// quad-pair: a model labeled on every vertex (a remeshed T1) is paired as it
// is. Otherwise (the direct method) it is refined to the requested size
// (uniform edge splits: left as it is where already finer), its edges are
// swapped towards Delaunay inside the surfaces, then it is labeled and paired.
QuadModel pair_stage(Model& model, const SizeRequest& size, const PairOptions& options,
                     PairReport* report = nullptr);
// The reference surface quad-smooth projects onto when no T0 is given: the
// quads split along their shorter diagonal (for a paired T1, the same surface).
Model reference_surface(const QuadModel& quads);

// smooth_quads then regularize_quads (quad-smooth and the pipeline's last
// stages), both with one projector onto t0: `projector` when given (built on
// this t0), else one of their own.
RegularizeReport optimize_stage(QuadModel& quads, const Model& t0, const SmoothOptions& smooth,
                                const RegularizeOptions& regularize, const T0Projector* projector = nullptr);
// The default optimize_stage of `paired` (the quads as they were before
// `optimized` was optimised) replaces `optimized` when it ends with a higher
// minimum scaled Jacobian, or an equal one and a higher mean: whether the
// thorough level's extra passes help depends on the mesh (regularisation
// after more smoothing passes can end lower). Returns whether it did.
// `projector` as in optimize_stage.
bool keep_default_optimization_if_better(QuadModel& optimized, QuadModel paired, const Model& t0,
                                         RegularizeReport* report, const T0Projector* projector = nullptr);

// Classify, then field, points, remesh (the frontal method), pair, smooth
// (projected onto the classified T0), with a handoff after classify, remesh
// and pair (where a pipe rebuilds the mesh); no stage records are formatted,
// as nothing in between is written. Fills stats (times, counts) but not the
// quality, which the caller measures when it wants it. `t0`, when given,
// receives the classified T0 the quads were projected onto (quadmesh
// --order 2 puts its middle nodes on it).
QuadModel run_pipeline(Model model, const PipelineOptions& options, Stats& stats, Model* t0 = nullptr);

// The stats JSON of DESIGN.md.
std::string stats_json(const Stats& stats);
// Peak resident memory of this process so far, in MiB.
double peak_rss_mb();

}  // namespace lq

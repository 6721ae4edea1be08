// The whole chain in one process (quadmesh) and the stage steps the
// single-stage tools share with it, so that piped tools and quadmesh give the
// same mesh: each stage's result is handed to the next as a pipe would.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "classify/classify.hpp"
#include "io/model_io.hpp"
#include "optimize/smooth.hpp"
#include "quad/quad_pair.hpp"
#include "quality/quality.hpp"

namespace lq {

// The requested edge length: the first of size, size_rel, quads that is set.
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
// The request of the --size, --size-rel and --quads flags.
SizeRequest size_request(const cli::CommandLine& cmd);

struct PipelineOptions {
  ClassifyOptions classify;
  SizeRequest size;
  PairOptions pair;
  SmoothOptions smooth;
};

// Wall-clock seconds per stage, in pipeline order.
using StageTimes = std::vector<std::pair<std::string, double>>;

struct Stats {
  // Input T0 as classified.
  int input_vertices = 0, input_triangles = 0;
  double bbox_diagonal = 0;
  ClassifyReport classification;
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
// quad-pair: refines to the requested size (uniform edge splits: the input is
// left as it is where already finer), swaps edges towards Delaunay inside the
// surfaces, then labels and pairs.
QuadModel pair_stage(Model& model, const SizeRequest& size, const PairOptions& options,
                     PairReport* report = nullptr);
// The reference surface quad-smooth projects onto when no T0 is given: the
// quads split along their shorter diagonal (for a paired T1, the same surface).
Model reference_surface(const QuadModel& quads);

// Classify, pair, smooth, with a handoff between stages; fills stats (times,
// counts) but not the quality, which the caller measures when it wants it.
QuadModel run_pipeline(Model model, const PipelineOptions& options, Stats& stats);

// The stats JSON of DESIGN.md.
std::string stats_json(const Stats& stats);
// Peak resident memory of this process so far, in MiB.
double peak_rss_mb();

}  // namespace lq

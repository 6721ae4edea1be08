// quadmesh IN -o OUT: the whole pipeline in one process.
#include <cstdio>
#include <functional>
#include <iostream>

#include "core/stopwatch.hpp"
#include "io/model_io.hpp"
#include "optimize/second_order.hpp"
#include "pipeline/cli.hpp"
#include "pipeline/pipeline.hpp"

int main(int argc, char** argv) {
  return lq::cli::run("quadmesh", [&] {
    std::vector<lq::cli::Flag> flags = lq::cli::common_and_size_field_flags();
    flags.push_back({"--method", "M", "frontal (default: field, points, remesh, pair) or direct (pair T0 refined uniformly)"});
    for (const lq::cli::Flag& f : lq::cli::point_flags()) flags.push_back(f);
    flags.push_back({"--seed", "S", "seed of the random labels (default 1)"});
    for (const lq::cli::Flag& f : lq::cli::optimize_flags()) flags.push_back(f);
    flags.push_back({"--order", "N", "1: linear quads (default); 2: second order, a node in the middle of every edge, on T0 (MSH output)"});
    lq::cli::CommandLine cmd("quadmesh", "IN -o OUT [options]", flags);
    if (!cmd.parse(argc, argv)) return 0;
    if (cmd.positional().empty()) throw lq::cli::UsageError("no input file (see --help)");
    const int order = cmd.integer("--order", 1);
    if (order != 1 && order != 2) throw lq::cli::UsageError("--order: 1 or 2, not " + cmd.text("--order"));
    if (lq::cli::check_mesh_output(cmd) != lq::Format::MSH && order == 2)
      throw lq::cli::UsageError("--order 2 writes second-order elements, which only MSH holds: -o OUT.msh");

    lq::PipelineOptions options;
    const std::string method = cmd.text("--method", "frontal");
    if (method != "frontal" && method != "direct") throw lq::cli::UsageError("--method: frontal or direct, not " + method);
    options.method = method == "direct" ? lq::Method::direct : lq::Method::frontal;
    options.classify = lq::cli::classify_options(cmd);
    options.points = lq::cli::point_options(cmd);
    options.pair.seed = static_cast<unsigned>(cmd.integer("--seed", static_cast<int>(options.pair.seed)));
    const lq::cli::OptimizeOptions optimize = lq::cli::optimize_options(cmd);
    options.smooth = optimize.smooth;
    options.regularize = optimize.regularize;
    options.never_worse_than_default = optimize.never_worse_than_default;

    lq::cli::ProgressLine progress(cmd);
    options.progress = std::ref(progress);
    lq::Stats stats;
    lq::Stopwatch clock;
    lq::Model model = lq::cli::read_input<lq::TriMesh>(cmd, cmd.input());
    options.size = lq::size_options(cmd, model);
    stats.time.push_back({"read", clock.lap()});
    const bool measure = cmd.has("--stats") || cmd.has("-v");
    const lq::Model input = measure ? model : lq::Model{};

    lq::Model t0;  // the classified T0 the middle nodes of --order 2 go onto
    const lq::QuadModel quads = lq::run_pipeline(std::move(model), options, stats, order == 2 ? &t0 : nullptr);
    clock.lap();
    progress("write", 0.95);
    if (order == 2) {
      lq::MeshSoup soup = lq::model_soup(quads);
      lq::add_second_order_nodes(soup, t0);  // counted in the write's time
      lq::write_model_soup(cmd.text("-o"), std::move(soup));
    } else {
      lq::cli::write_output(cmd, quads);
    }
    stats.time.push_back({"write", clock.lap()});
    stats.peak_rss_mb = lq::peak_rss_mb();

    if (measure) {
      progress("quality", 0.97);
      stats.quality = lq::measure_quality(quads, input);
      stats.has_quality = true;
      progress.finish();
      const std::string json = lq::stats_json(stats);
      if (cmd.has("--stats")) lq::write_text_file(cmd.text("--stats"), json);
      if (cmd.has("-v")) std::cerr << json;
    }
    return 0;
  });
}

// quad-pair IN -o OUT: bipartite labeling and pairing, all-quad.
#include <iostream>

#include "pipeline/cli.hpp"
#include "pipeline/pipeline.hpp"

int main(int argc, char** argv) {
  return lq::cli::run("quad-pair", [&] {
    std::vector<lq::cli::Flag> flags = lq::cli::common_and_size_flags();
    flags.push_back({"--seed", "S", "seed of the random labels (default 1)"});
    lq::cli::CommandLine cmd("quad-pair", "[IN] [-o OUT] [options]", flags);
    if (!cmd.parse(argc, argv)) return 0;
    lq::cli::check_mesh_output(cmd);
    lq::Model model = lq::cli::read_input<lq::TriMesh>(cmd, cmd.input());
    lq::cli::classify_input(cmd, model);
    const lq::SizeRequest size = lq::size_request(cmd);
    lq::PairOptions options;
    options.seed = static_cast<unsigned>(cmd.integer("--seed", static_cast<int>(options.seed)));
    lq::PairReport report;
    const lq::QuadModel quads = lq::pair_stage(model, size, options, &report);
    if (cmd.has("-v"))
      std::cerr << "quad-pair: " << report.quads << " quads, " << report.steiner_points + report.curve_steiner_points
                << " Steiner points\n";
    lq::cli::write_output(cmd, quads);
    return 0;
  });
}

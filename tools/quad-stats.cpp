// quad-stats MESH [--ref T0] [--json]: quality and topology report of a quad mesh.
#include <iostream>
#include <string>
#include <vector>

#include "pipeline/cli.hpp"
#include "quality/quality.hpp"

int main(int argc, char** argv) {
  return lq::cli::run("quad-stats", [&] {
    std::vector<lq::cli::Flag> flags = lq::cli::quality_flags();
    flags.insert(flags.begin() + 1, {"--json", "", "print the report as JSON"});
    lq::cli::CommandLine cmd("quad-stats", "MESH [--ref T0] [--json] [options]", flags);
    if (!cmd.parse(argc, argv)) return lq::cli::kExitOk;
    if (cmd.positional().empty()) throw lq::cli::UsageError("a mesh file is needed (see --help)");

    const lq::QualityOptions options = lq::cli::quality_options(cmd);
    const lq::QuadModel mesh = lq::cli::read_input<lq::PolyMesh>(cmd, cmd.input());
    const lq::QualityReport report = lq::cli::measure_input_quality(cmd, mesh, options);
    if (cmd.has("--json"))
      std::cout << lq::to_json(report);
    else
      std::cout << lq::to_table(report);
    return lq::cli::kExitOk;
  });
}

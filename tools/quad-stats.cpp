// quad-stats MESH [--ref T0] [--json]: quality and topology report of a quad mesh.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>

#include "pipeline/cli.hpp"
#include "quality/quality.hpp"

namespace {

std::string fixed(double x, int digits = 4) {
  if (!std::isfinite(x)) return "-";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, x);
  return buffer;
}

std::string histogram(const std::map<int, int>& counts) {
  std::string text;
  for (const auto& [key, count] : counts)
    text += (text.empty() ? "" : "  ") + std::to_string(key) + ":" + std::to_string(count);
  return text.empty() ? "-" : text;
}

void print_table(const lq::QualityReport& r, std::ostream& out) {
  out << "vertices            " << r.vertices << "\n"
      << "faces               " << r.faces << "  (by corners " << histogram(r.faces_by_size) << ")\n"
      << "quads / non-quads   " << r.quads << " / " << r.non_quads << (r.all_quad() ? "  all-quad" : "") << "\n"
      << "scaled Jacobian     min " << fixed(r.sj_min) << "  mean " << fixed(r.sj_mean) << "  p01 "
      << fixed(r.sj_p01) << "  inverted " << r.inverted << "\n"
      << "valence interior    " << histogram(r.valence_interior) << "  (irregular " << r.irregular_interior
      << ")\n"
      << "valence boundary    " << histogram(r.valence_boundary) << "  (irregular " << r.irregular_boundary
      << ")\n";
  if (std::isfinite(r.min_fan_angle)) {
    // sj_min cannot exceed the sine of a fan narrower than a right angle.
    out << "narrowest fan       " << fixed(r.min_fan_angle, 1) << " degrees";
    if (r.min_fan_angle < 90) out << "  (sj_min at most " << fixed(r.sj_bound()) << ")";
    out << "\n";
  }
  out << "non-manifold edges  " << r.nonmanifold_edges << "\n";
  if (std::isfinite(r.hausdorff))
    out << "hausdorff           " << r.hausdorff << "  (relative " << fixed(r.hausdorff_rel, 6) << ")\n";
  out << "surface  faces  euler  loops\n";
  for (const lq::SurfaceTopology& s : r.surfaces) {
    char line[64];
    std::snprintf(line, sizeof line, "%7d  %5d  %5d  %5d\n", s.surface, s.faces, s.euler(), s.boundary_loops);
    out << line;
  }
}

}  // namespace

int main(int argc, char** argv) {
  return lq::cli::run("quad-stats", [&] {
    lq::cli::CommandLine cmd("quad-stats", "MESH [--ref T0] [--json] [options]",
                             {
                                 {"--ref", "T0", "reference surface: report the Hausdorff distance to it"},
                                 {"--json", "", "print the report as JSON"},
                                 {"--angle", "DEG", "edges sharper than DEG cut vertex fans (default 40)"},
                                 {"--samples", "N", "Hausdorff samples per side (default 200000)"},
                                 {"--weld-tol", "D", "weld points closer than D (default 0: exact duplicates)"},
                                 {"-q", "", "quiet: no warnings on stderr"},
                             });
    if (!cmd.parse(argc, argv)) return lq::cli::kExitOk;
    if (cmd.positional().empty()) throw lq::cli::UsageError("a mesh file is needed (see --help)");

    lq::QualityOptions options;
    options.feature_angle = cmd.number("--angle", options.feature_angle);
    const int samples = cmd.integer("--samples", static_cast<int>(options.hausdorff.samples));
    if (samples < 1) throw lq::cli::UsageError("option --samples needs a positive integer");
    options.hausdorff.samples = static_cast<std::size_t>(samples);

    const lq::QuadModel mesh = lq::cli::read_input<lq::PolyMesh>(cmd, cmd.input());
    const lq::QualityReport report =
        cmd.has("--ref") ? lq::measure_quality(mesh, lq::cli::read_input<lq::TriMesh>(cmd, cmd.text("--ref")), options)
                         : lq::measure_quality(mesh, options);
    if (cmd.has("--json"))
      std::cout << lq::to_json(report);
    else
      print_table(report, std::cout);
    return lq::cli::kExitOk;
  });
}

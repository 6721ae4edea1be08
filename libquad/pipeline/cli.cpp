#include "pipeline/cli.hpp"

#include <cmath>
#include <iostream>
#include <new>

#include <unistd.h>

#include "core/error.hpp"
#include "io/model_io.hpp"
#include "pipeline/pipeline.hpp"

namespace lq::cli {

CommandLine::CommandLine(std::string tool, std::string synopsis, std::vector<Flag> flags)
    : tool_(std::move(tool)), synopsis_(std::move(synopsis)), flags_(std::move(flags)) {}

bool CommandLine::parse(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word == "--help" || word == "-h") {
      std::cout << "usage: " << tool_ << " " << synopsis_ << "\n\noptions:\n";
      for (const Flag& f : flags_) {
        std::string left = f.name + (f.arg.empty() ? "" : " " + f.arg);
        left.resize(std::max<std::size_t>(left.size() + 1, 22), ' ');
        std::cout << "  " << left << f.help << "\n";
      }
      std::cout << "  --help                show this help\n  --version             print the version\n";
      return false;
    }
    if (word == "--version") {
      std::cout << tool_ << " (libquad) 0.1.0\n";
      return false;
    }
    if (word.size() > 1 && word[0] == '-') {
      const Flag* flag = nullptr;
      for (const Flag& f : flags_)
        if (f.name == word) flag = &f;
      if (!flag) throw UsageError("unknown option " + word + " (see --help)");
      if (flag->arg.empty()) {
        values_[word] = "1";
      } else {
        if (i + 1 >= argc) throw UsageError("option " + word + " needs a value " + flag->arg);
        values_[word] = argv[++i];
      }
    } else {
      positional_.push_back(word);
    }
  }
  return true;
}

std::string CommandLine::text(const std::string& name, const std::string& fallback) const {
  auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second;
}

double CommandLine::number(const std::string& name, double fallback) const {
  auto it = values_.find(name);
  if (it == values_.end()) return fallback;
  char* end = nullptr;
  const double value = std::strtod(it->second.c_str(), &end);
  if (end == it->second.c_str() || *end != '\0' || !std::isfinite(value))
    throw UsageError("option " + name + " needs a number, not '" + it->second + "'");
  return value;
}

int CommandLine::integer(const std::string& name, int fallback) const {
  const double value = number(name, fallback);
  if (value != std::floor(value) || std::fabs(value) > 2e9)
    throw UsageError("option " + name + " needs an integer, not '" + text(name) + "'");
  return static_cast<int>(value);
}

std::string CommandLine::input() const {
  if (positional_.size() > 1) throw UsageError("one input file expected (see --help)");
  return positional_.empty() ? "-" : positional_[0];
}

std::vector<Flag> common_flags() {
  return {
      {"-o", "OUT", "output file (default -: OBJ on stdout)"},
      {"--angle", "DEG", "feature dihedral angle threshold (default 40)"},
      {"--inner-crease-angle", "DEG", "a crease inside a surface stays a curve only if its mean dihedral angle reaches DEG (default 0: all do)"},
      {"--weld-tol", "D", "weld points closer than D (default 0: exact duplicates)"},
      {"--stats", "FILE", "write the stats JSON to FILE"},
      {"-q", "", "quiet: no warnings and no progress line on stderr"},
      {"-v", "", "verbose: progress and the stats JSON on stderr, also when it is not a terminal"},
  };
}

template <class Mesh>
ModelT<Mesh> read_input(const CommandLine& cmd, const std::string& path) {
  ModelReadOptions options;
  options.build.weld_tolerance = cmd.number("--weld-tol", 0);
  // A CAD file is triangulated for the size the quads will have.
  options.cad.size = cmd.number("--size", 0);
  options.cad.size_rel = cmd.number("--size-rel", options.cad.size_rel);
  BuildReport report;
  ModelT<Mesh> model = read_model<Mesh>(path, options, &report);
  if (!cmd.quiet())
    for (const std::string& warning : report.warnings())
      std::cerr << cmd.tool() << ": " << (path == "-" ? "stdin" : path) << ": " << warning << "\n";
  return model;
}

ClassifyOptions classify_options(const CommandLine& cmd) {
  ClassifyOptions options;
  options.angle = cmd.number("--angle", options.angle);
  options.inner_crease_angle = cmd.number("--inner-crease-angle", options.inner_crease_angle);
  return options;
}

std::vector<Flag> optimize_flags() {
  return {
      {"--optimize", "L",
       "0: pairing's quads as they are; 1: smoothing, cleanup, then fewer irregular vertices by local "
       "operations (default); 2: thorough: up to 4 smoothing passes, each kept only when it keeps the "
       "minimum sj, and twice the topological sweeps; level 1's result instead when that is better"},
      {"--iterations", "N", "smoothing passes (default: 1, or 4 with --optimize 2)"},
  };
}

std::vector<Flag> point_flags() {
  return {
      {"--alpha", "A", "exclusion: no two points closer than A h in the cross frame (default 0.75)"},
      {"--relax", "N", "relaxation sweeps of the surface points in their cross frame (default 0)"},
      {"--row-alignment", "R", "a candidate beside a row moves onto it, by at most R h (default 0: off; 0.2 measured best)"},
  };
}

PointOptions point_options(const CommandLine& cmd) {
  PointOptions options;
  options.alpha = cmd.number("--alpha", options.alpha);
  options.relax_iterations = cmd.integer("--relax", options.relax_iterations);
  options.row_alignment = cmd.number("--row-alignment", options.row_alignment);
  return options;
}

std::vector<Flag> quality_flags() {
  return {
      {"--ref", "T0", "reference surface: report the Hausdorff distance to it"},
      {"--angle", "DEG", "edges sharper than DEG cut vertex fans (default 40)"},
      {"--samples", "N", "Hausdorff samples per side (default 200000)"},
      {"--weld-tol", "D", "weld points closer than D (default 0: exact duplicates)"},
      {"-q", "", "quiet: no warnings on stderr"},
  };
}

QualityOptions quality_options(const CommandLine& cmd) {
  QualityOptions options;
  options.feature_angle = cmd.number("--angle", options.feature_angle);
  const int samples = cmd.integer("--samples", static_cast<int>(options.hausdorff.samples));
  if (samples < 1) throw UsageError("option --samples needs a positive integer");
  options.hausdorff.samples = static_cast<std::size_t>(samples);
  return options;
}

QualityReport measure_input_quality(const CommandLine& cmd, const QuadModel& mesh, const QualityOptions& options) {
  if (!cmd.has("--ref")) return measure_quality(mesh, options);
  return measure_quality(mesh, read_input<TriMesh>(cmd, cmd.text("--ref")), options);
}

OptimizeOptions optimize_options(const CommandLine& cmd) {
  OptimizeOptions options;
  const int level = cmd.integer("--optimize", 1);
  if (level < 0 || level > 2) throw UsageError("--optimize: 0, 1 or 2, not " + cmd.text("--optimize"));
  if (level == 0) {
    options.smooth.iterations = 0;
    options.smooth.cleanup = false;
    options.regularize.sweeps = 0;
  } else if (level == 2) {
    constexpr int kThoroughPasses = 4;
    options.smooth.iterations = kThoroughPasses;
    options.regularize.sweeps *= 2;
    options.never_worse_than_default = true;
  }
  options.smooth.iterations = cmd.integer("--iterations", options.smooth.iterations);
  return options;
}

void classify_input(const CommandLine& cmd, Model& model) {
  if (!model.classified) classify_stage(model, classify_options(cmd));
}

ProgressLine::ProgressLine(const CommandLine& cmd) : tool_(cmd.tool()) {
  terminal_ = isatty(STDERR_FILENO) == 1;
  enabled_ = cmd.has("-v") || (terminal_ && !cmd.quiet());
}

void ProgressLine::finish() {
  if (shown_ && terminal_) std::cerr << "\r\033[K" << std::flush;
  shown_ = false;
}

void ProgressLine::operator()(const char* stage, double done) {
  constexpr double kQuietSeconds = 1;  // short runs print nothing
  if (!enabled_ || clock_.total() < kQuietSeconds) return;
  shown_ = true;
  std::cerr << (terminal_ ? "\r\033[K" : "") << tool_ << ": " << stage << " " << static_cast<int>(100 * done) << "%"
            << (terminal_ ? "" : "\n") << std::flush;
}

Format check_mesh_output(const CommandLine& cmd) {
  try {
    return output_format(cmd.text("-o", "-"));
  } catch (const InputError& e) {
    throw UsageError(std::string("-o ") + e.what());
  }
}

template <class Mesh>
void write_output(const CommandLine& cmd, const ModelT<Mesh>& model) {
  write_model(cmd.text("-o", "-"), model);
}

template Model read_input(const CommandLine&, const std::string&);
template QuadModel read_input(const CommandLine&, const std::string&);
template void write_output(const CommandLine&, const Model&);
template void write_output(const CommandLine&, const QuadModel&);

std::vector<Flag> common_and_size_flags() {
  std::vector<Flag> flags = common_flags();
  flags.push_back({"--size", "H", "target edge length H"});
  flags.push_back({"--size-rel", "R", "target edge length R times the bounding-box diagonal"});
  flags.push_back({"--quads", "N", "target edge length chosen to give about N quads"});
  return flags;
}

std::vector<Flag> common_and_size_field_flags() {
  std::vector<Flag> flags = common_and_size_flags();
  flags.push_back({"--size-field", "FILE", "prescribed size per vertex: 'size V H' records or one number a line"});
  flags.push_back({"--size-min", "H", "no size below H"});
  flags.push_back({"--size-max", "H", "no size above H"});
  flags.push_back({"--gradation", "G", "neighbouring sizes differ by at most a factor G (default 1.3, 0: off)"});
  flags.push_back({"--points-per-turn", "N", "points per full turn of curvature (default 16)"});
  flags.push_back({"--no-curvature", "", "do not adapt the size to the curvature"});
  flags.push_back({"--no-small-features", "", "do not adapt the size to thin walls and short curves"});
  return flags;
}

bool size_field_requested(const CommandLine& cmd) {
  const std::size_t common = common_flags().size();
  const std::vector<Flag> flags = common_and_size_field_flags();
  for (std::size_t i = common; i < flags.size(); ++i)
    if (cmd.has(flags[i].name)) return true;
  return false;
}

int run(const std::string& tool, const std::function<int()>& body) {
  try {
    return body();
  } catch (const UsageError& e) {
    std::cerr << tool << ": " << e.what() << "\n";
    return kExitUsage;
  } catch (const InputError& e) {
    std::cerr << tool << ": " << e.what() << "\n";
    return kExitInput;
  } catch (const std::bad_alloc&) {
    std::cerr << tool << ": out of memory\n";
    return kExitMeshing;
  } catch (const std::exception& e) {
    std::cerr << tool << ": meshing failed: " << e.what() << "\n";
    return kExitMeshing;
  }
}

}  // namespace lq::cli

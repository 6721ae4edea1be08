// The command-line conventions every tool shares (DESIGN.md, "Commands"):
// declared flags with generated --help, --version, exit codes 0/2/3/4 and a
// one-line error on stderr.
#pragma once

#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "classify/classify.hpp"
#include "core/model.hpp"
#include "core/stopwatch.hpp"
#include "io/mesh_io.hpp"
#include "optimize/regularize.hpp"
#include "optimize/smooth.hpp"
#include "points/points.hpp"
#include "quality/quality.hpp"

namespace lq::cli {

constexpr int kExitOk = 0, kExitUsage = 2, kExitInput = 3, kExitMeshing = 4;

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Flag {
  std::string name;  // "--size" or "-o"
  std::string arg;   // value placeholder ("H"); empty for a switch
  std::string help;
};

class CommandLine {
 public:
  CommandLine(std::string tool, std::string synopsis, std::vector<Flag> flags);
  // Parses argv; --help and --version print and return false (exit 0).
  bool parse(int argc, char** argv);

  bool has(const std::string& name) const { return values_.count(name) > 0; }
  std::string text(const std::string& name, const std::string& fallback = "") const;
  double number(const std::string& name, double fallback) const;  // finite, else UsageError
  int integer(const std::string& name, int fallback) const;
  const std::vector<std::string>& positional() const { return positional_; }
  // The one input path: the first positional argument, "-" when none.
  std::string input() const;
  const std::string& tool() const { return tool_; }
  bool quiet() const { return has("-q"); }

 private:
  std::string tool_, synopsis_;
  std::vector<Flag> flags_;
  std::map<std::string, std::string> values_;
  std::vector<std::string> positional_;
};

// Flags most tools take (DESIGN.md "Common flags").
std::vector<Flag> common_flags();
// Common flags plus the size request: --size, --size-rel, --quads.
std::vector<Flag> common_and_size_flags();
// The size request plus the size field's adaptations and clamps.
std::vector<Flag> common_and_size_field_flags();

// Reads the tool's input model ("-" = stdin) with the --weld-tol flag and
// prints the repairs on stderr unless -q.
template <class Mesh>
ModelT<Mesh> read_input(const CommandLine& cmd, const std::string& path);

// The classification of the common flags (--angle).
ClassifyOptions classify_options(const CommandLine& cmd);

// The point flags of quadmesh and quad-points: --alpha A, --relax N,
// --row-alignment R (PointOptions).
std::vector<Flag> point_flags();
PointOptions point_options(const CommandLine& cmd);

// The measuring flags of quad-stats and quad-report: --ref T0, --angle DEG,
// --samples N, --weld-tol D, -q.
std::vector<Flag> quality_flags();
QualityOptions quality_options(const CommandLine& cmd);
// The quality of a tool's input quad mesh, with the Hausdorff distance to
// the --ref surface when one is given.
QualityReport measure_input_quality(const CommandLine& cmd, const QuadModel& mesh, const QualityOptions& options);

// The optimisation flags of quadmesh and quad-smooth: --optimize L (0 none,
// 1 fast, 2 thorough) and --iterations N (smoothing passes; overrides L's).
std::vector<Flag> optimize_flags();
struct OptimizeOptions {
  SmoothOptions smooth;
  RegularizeOptions regularize;
  bool never_worse_than_default = false;  // level 2 (see PipelineOptions)
};
OptimizeOptions optimize_options(const CommandLine& cmd);

// Classifies a tool's input with classify_options(cmd) unless its sidecar
// says it already is.
void classify_input(const CommandLine& cmd, Model& model);

// Whether a flag of common_and_size_field_flags beyond the common ones was given.
bool size_field_requested(const CommandLine& cmd);

// The progress line of a long run on stderr: "quadmesh: remesh 20%", from the
// first stage that starts after a second, on a terminal unless -q, or with -v
// anywhere (one line a stage when stderr is not a terminal).
class ProgressLine {
 public:
  explicit ProgressLine(const CommandLine& cmd);
  ~ProgressLine() { finish(); }
  void operator()(const char* stage, double done);
  void finish();  // clears the line on a terminal, before other output

 private:
  std::string tool_;
  bool enabled_ = false, terminal_ = false, shown_ = false;
  Stopwatch clock_;
};

// Throws UsageError when -o names no mesh format we write (an unknown
// extension, or a CAD file): checked as the tool starts, not after its work.
Format check_mesh_output(const CommandLine& cmd);

// Writes the tool's output model to -o (default "-": OBJ on stdout).
template <class Mesh>
void write_output(const CommandLine& cmd, const ModelT<Mesh>& model);

// Runs a tool's body and maps exceptions onto exit codes with one line on stderr.
int run(const std::string& tool, const std::function<int()>& body);

}  // namespace lq::cli

// lq-stress: the whole pipeline on models under moves, noise and extreme
// scales, at several sizes; one CSV row per run on stdout (bench/stress runs
// it over whole folders). Results must not depend on a rigid motion or a
// scaling beyond round-off, and every run must end in an all-quad mesh with
// no inverted quad, or in a clear InputError for invalid input.
//   lq-stress MODEL... [--sizes 0.05,0.02,0.01,0.005] [--variants LIST] [--seed S] [--check]
//   lq-stress --header   (the CSV header alone)
// --dump DIR writes the moved input of every failed run to DIR/<model>-<variant>.obj,
// with its sidecar, for quadmesh to reproduce it.
// Sizes are fractions of the unmoved model's diagonal. Variants: plain, moved (random rotation, translation, scale 0.5-2), noise
// (each vertex displaced up to 1% of the mean edge length), tiny (scale 1e-6),
// huge (scale 1e6, moved 10 diagonals away). --check: exit 1 when a run
// fails (the ctest of CI).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/stopwatch.hpp"
#include "pipeline/pipeline.hpp"

namespace {

using lq::Vec3;

constexpr const char* kHeader =
    "model,variant,size_rel,size,exit,seconds,quads,non_quads,inverted,sj_min,sj_mean,hausdorff_rel,us_per_quad,message\n";

struct Motion {
  double rotation[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  double scale = 1;
  Vec3 translation{0, 0, 0};
  double noise_rel = 0;  // of the mean edge length
};

// A uniformly random rotation: the matrix of a random unit quaternion.
void random_rotation(std::mt19937& rng, double r[3][3]) {
  std::normal_distribution<double> normal;
  double q[4];
  double norm = 0;
  for (double& c : q) {
    c = normal(rng);
    norm += c * c;
  }
  norm = std::sqrt(norm);
  for (double& c : q) c /= norm;
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const double m[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                          {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                          {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[i][j] = m[i][j];
}

Motion motion_of(const std::string& variant, double diagonal, std::mt19937& rng) {
  Motion m;
  std::uniform_real_distribution<double> unit(-1, 1);
  const Vec3 direction(unit(rng), unit(rng), unit(rng));
  if (variant == "plain") return m;
  if (variant == "noise") {
    m.noise_rel = 0.01;
    return m;
  }
  random_rotation(rng, m.rotation);
  if (variant == "moved") {
    m.scale = std::exp2(unit(rng));
    m.translation = direction * diagonal;
  } else if (variant == "tiny") {
    m.scale = 1e-6;
    m.translation = direction * (diagonal * m.scale);
  } else if (variant == "huge") {
    m.scale = 1e6;
    m.translation = direction * (10 * diagonal * m.scale);
  } else {
    throw std::invalid_argument("unknown variant " + variant);
  }
  return m;
}

void apply(const Motion& m, lq::Model& model, std::mt19937& rng) {
  lq::TriMesh& mesh = model.mesh;
  double mean_edge = 0;
  for (auto e : mesh.edges()) mean_edge += mesh.calc_edge_length(e);
  mean_edge /= std::max<std::size_t>(1, mesh.n_edges());
  std::uniform_real_distribution<double> unit(-1, 1);
  for (auto v : mesh.vertices()) {
    Vec3 p = mesh.point(v);
    if (m.noise_rel > 0) p += Vec3(unit(rng), unit(rng), unit(rng)) * (m.noise_rel * mean_edge / std::sqrt(3.0));
    Vec3 q;
    for (int i = 0; i < 3; ++i) q[i] = m.rotation[i][0] * p[0] + m.rotation[i][1] * p[1] + m.rotation[i][2] * p[2];
    mesh.set_point(v, q * m.scale + m.translation);
  }
}

std::vector<std::string> split(const std::string& list) {
  std::vector<std::string> out;
  std::istringstream in(list);
  for (std::string item; std::getline(in, item, ',');) out.push_back(item);
  return out;
}

// Exit codes as quadmesh's: 3 invalid input, 4 a meshing failure, 5 any other
// exception; 6 a result that is not all-quad or has an inverted quad.
struct Run {
  int exit = 0;
  double seconds = 0;
  lq::QualityReport quality;
  std::string message;
};

// `size` is absolute: a fraction of the bounding-box diagonal would change
// under a rotation, the box being axis-aligned.
Run run_one(const lq::Model& input, double size) {
  Run run;
  lq::Stopwatch clock;
  try {
    lq::PipelineOptions options;
    options.size.size = size;
    lq::Stats stats;
    const lq::QuadModel quads = lq::run_pipeline(input, options, stats);
    run.seconds = clock.lap();
    lq::Model reference = input;
    lq::classify_stage(reference, options.classify);
    run.quality = lq::measure_quality(quads, reference);
    if (!run.quality.all_quad() || run.quality.inverted > 0) run.exit = 6;
  } catch (const lq::InputError& e) {
    run.exit = 3, run.message = e.what();
  } catch (const lq::MeshingError& e) {
    run.exit = 4, run.message = e.what();
  } catch (const std::exception& e) {
    run.exit = 5, run.message = e.what();
  }
  if (run.seconds == 0) run.seconds = clock.lap();
  return run;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> models, variants = {"plain", "moved", "noise", "tiny", "huge"};
  std::vector<double> sizes = {0.05, 0.02, 0.01, 0.005};
  unsigned seed = 1;
  bool check = false;
  std::string dump;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string word = argv[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw std::invalid_argument(word + " needs a value");
        return argv[++i];
      };
      if (word == "--sizes") {
        sizes.clear();
        for (const std::string& s : split(value())) sizes.push_back(std::stod(s));
      } else if (word == "--variants") {
        variants = split(value());
      } else if (word == "--seed") {
        seed = static_cast<unsigned>(std::stoul(value()));
      } else if (word == "--header") {
        std::cout << kHeader;
        return 0;
      } else if (word == "--dump") {
        dump = value();
      } else if (word == "--check") {
        check = true;
      } else if (!word.empty() && word[0] == '-') {
        throw std::invalid_argument("unknown option " + word);
      } else {
        models.push_back(word);
      }
    }
    if (models.empty()) throw std::invalid_argument("no model given");
  } catch (const std::exception& e) {
    std::cerr << "lq-stress: " << e.what() << "\n";
    return 2;
  }

  std::cout << kHeader;
  int failed = 0;
  for (const std::string& path : models) {
    const std::string name = path.substr(path.find_last_of('/') + 1);
    lq::Model original;
    std::string read_error;
    try {
      original = lq::read_model<lq::TriMesh>(path);
    } catch (const std::exception& e) {
      read_error = e.what();
    }
    const double diagonal = read_error.empty() ? lq::bbox_diagonal(original.mesh) : 0;
    for (const std::string& variant : variants) {
      std::mt19937 rng(seed);
      lq::Model model = original;
      const Motion motion = read_error.empty() ? motion_of(variant, diagonal, rng) : Motion{};
      // Handed over as a file would be, so that a dump reproduces the run exactly.
      if (read_error.empty()) apply(motion, model, rng), model = lq::handoff(model);
      for (double size : sizes) {
        const double h = size * diagonal * motion.scale;
        const Run run = read_error.empty() ? run_one(model, h) : Run{3, 0, {}, read_error};
        const lq::QualityReport& q = run.quality;
        std::string message = run.message.substr(0, run.message.find('\n'));
        for (char& c : message)
          if (c == ',') c = ';';
        std::printf("%s,%s,%g,%.17g,%d,%.3f,%d,%d,%d,%.4f,%.4f,%.3g,%.2f,%s\n", name.c_str(), variant.c_str(), size,
                    h, run.exit, run.seconds, q.quads, q.non_quads, q.inverted, q.sj_min, q.sj_mean, q.hausdorff_rel,
                    q.quads ? 1e6 * run.seconds / q.quads : 0.0, message.c_str());
        std::fflush(stdout);
        if (run.exit == 0) continue;
        ++failed;
        if (!dump.empty()) lq::write_model(dump + "/" + name.substr(0, name.rfind('.')) + "-" + variant + ".obj", model);
      }
    }
  }
  return check && failed ? 1 : 0;
}

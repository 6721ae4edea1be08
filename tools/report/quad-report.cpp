// quad-report MESH [--ref T0] -o report.html: one self-contained HTML page
// with a 3D view of the mesh (faces coloured by scaled Jacobian, irregular
// vertices, feature curves, labels and surfaces from the sidecar records),
// histograms of quality and valence, and the table quad-stats prints.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "io/model_io.hpp"
#include "pipeline/cli.hpp"
#include "quality/quality.hpp"

namespace lq::report {
// tools/report/src bundled by esbuild (three.js and our viewer), embedded by CMake.
extern const char kViewerScript[];
}  // namespace lq::report

namespace {

// A JSON string; '<' escaped too, so that no "</script>" can close the data block.
std::string json_string(const std::string& text) {
  std::string out = "\"";
  for (unsigned char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c < 0x20 || c == '<') {
      char buffer[8];
      std::snprintf(buffer, sizeof buffer, "\\u%04x", c);
      out += buffer;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out + "\"";
}

std::string html_text(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '&') out += "&amp;";
    else if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else out += c;
  }
  return out;
}

// Coordinates keep float precision (the viewer draws in float32), sj 5 digits.
constexpr int kCoordinateDigits = 7, kSjDigits = 5;

std::string file_name(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

// The viewer's data (tools/report/src/viewer.js reads these keys). Vertices
// are the mesh's vertex handles, copies included, so faces index them directly.
std::string report_data(const std::string& name, const lq::QuadModel& model, const lq::QualityReport& report,
                        double feature_angle) {
  const lq::PolyMesh& mesh = model.mesh;
  std::ostringstream out;
  out << "{\"name\":" << json_string(name) << ",\n\"positions\":[";
  std::vector<int> copy_of_model(model.num_model_vertices, -1);  // a vertex handle per model vertex
  bool labelled = false;
  for (auto v : mesh.vertices()) {
    const lq::Vec3& p = mesh.point(v);
    out << (v.idx() ? "," : "") << lq::json_number(p[0], kCoordinateDigits) << ','
        << lq::json_number(p[1], kCoordinateDigits) << ',' << lq::json_number(p[2], kCoordinateDigits);
    copy_of_model[model.model_vertex(v)] = v.idx();
    labelled |= model.label(v) != lq::QuadModel::kNone;
  }
  // Faces as [corners, v0, .., v(corners-1)] runs; sj null for a face that is no quad.
  std::ostringstream faces, sj, surfaces;
  bool first = true;
  for (auto f : mesh.faces()) {
    if (mesh.status(f).deleted()) continue;
    faces << (first ? "" : ",") << mesh.valence(f);
    for (auto v : mesh.fv_range(f)) faces << ',' << v.idx();
    sj << (first ? "" : ",") << lq::json_number(lq::scaled_jacobian(mesh, f), kSjDigits);
    surfaces << (first ? "" : ",") << model.surface(f);
    first = false;
  }
  out << "],\n\"faces\":[" << faces.str() << "],\n\"sj\":[" << sj.str() << "],\n\"surface\":[" << surfaces.str()
      << "],\n\"surfaceNames\":[";
  for (std::size_t i = 0; i < model.surface_names.size(); ++i)
    out << (i ? "," : "") << json_string(model.surface_names[i]);
  // Irregular vertex copies as [vertex, valence, interior 0/1] runs.
  out << "],\n\"irregular\":[";
  first = true;
  const std::vector<lq::VertexValence> valences = lq::vertex_valences(model, feature_angle);
  for (std::size_t v = 0; v < valences.size(); ++v) {
    if (valences[v].regular) continue;
    out << (first ? "" : ",") << v << ',' << valences[v].valence << ',' << valences[v].interior;
    first = false;
  }
  out << "],\n\"curves\":[";
  for (std::size_t c = 0; c < model.curves.size(); ++c) {
    out << (c ? "," : "") << '[';
    const std::vector<int>& chain = model.curves[c].vertices;
    for (std::size_t i = 0; i < chain.size(); ++i) out << (i ? "," : "") << copy_of_model[chain[i]];
    out << ']';
  }
  out << "],\n\"labels\":\"";
  if (labelled)
    for (auto v : mesh.vertices()) out << (model.label(v) == lq::QuadModel::kNone ? '-' : char('0' + model.label(v)));
  out << "\",\n\"stats\":" << lq::to_json(report) << ",\n\"table\":" << json_string(lq::to_table(report)) << "}";
  return out.str();
}

std::string report_page(const std::string& name, const std::string& data) {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<link rel=\"icon\" href=\"data:,\">\n<title>quad-report: " +
         html_text(name) + "</title>\n</head>\n<body>\n<script type=\"application/json\" id=\"lq-data\">\n" + data +
         "\n</script>\n<script>\n" + lq::report::kViewerScript + "\n</script>\n</body>\n</html>\n";
}

}  // namespace

int main(int argc, char** argv) {
  return lq::cli::run("quad-report", [&] {
    std::vector<lq::cli::Flag> flags = lq::cli::quality_flags();
    flags.insert(flags.begin(), {"-o", "OUT", "the HTML report (default -: stdout)"});
    lq::cli::CommandLine cmd("quad-report", "MESH [--ref T0] -o REPORT.html [options]", flags);
    if (!cmd.parse(argc, argv)) return lq::cli::kExitOk;
    if (cmd.positional().empty()) throw lq::cli::UsageError("a mesh file is needed (see --help)");

    const lq::QualityOptions options = lq::cli::quality_options(cmd);
    const lq::QuadModel mesh = lq::cli::read_input<lq::PolyMesh>(cmd, cmd.input());
    const lq::QualityReport report = lq::cli::measure_input_quality(cmd, mesh, options);
    const std::string name = file_name(cmd.input());
    const std::string page = report_page(name, report_data(name, mesh, report, options.feature_angle));
    const std::string out = cmd.text("-o", "-");
    if (out == "-")
      std::cout << page;
    else
      lq::write_text_file(out, page);
    return lq::cli::kExitOk;
  });
}

#include "io/model_io.hpp"

#include <cstdio>
#include <fstream>

#include "core/error.hpp"

namespace lq {
namespace {

std::vector<std::string> read_lines(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the sidecar file");
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

}  // namespace

template <class Mesh>
MeshSoup model_soup(const ModelT<Mesh>& model) {
  ModelT<Mesh> compacted = model;
  compact(compacted);
  MeshSoup soup = model_to_soup(compacted);
  soup.sidecar = format_sidecar(sidecar_of(compacted));
  for (std::size_t id = 0; id < compacted.curves.size(); ++id) {
    const auto& chain = compacted.curves[id].vertices;
    for (std::size_t i = 0; i + 1 < chain.size(); ++i) {
      soup.lines.push_back({chain[i], chain[i + 1]});
      soup.line_tag.push_back(static_cast<int>(id));
    }
  }
  return soup;
}

namespace {

template <class Mesh>
ModelT<Mesh> build_named(const MeshSoup& soup, const BuildOptions& options, BuildReport& report,
                         const std::string& name) {
  try {
    return build_model<Mesh>(soup, options, &report);
  } catch (const InputError& e) {
    throw InputError(name + ": " + e.what());  // the builder does not know the file
  }
}

// Whether compact() would leave the model as it is: nothing deleted (its
// garbage collection then moves no element) and the model vertex ids numbered
// by first appearance in vertex order (its renumbering is then the identity).
template <class Mesh>
bool is_compact(const ModelT<Mesh>& model) {
  const Mesh& mesh = model.mesh;
  auto none_deleted = [&](auto elements) {
    for (auto x : elements)
      if (mesh.status(x).deleted()) return false;
    return true;
  };
  if (!none_deleted(mesh.all_vertices()) || !none_deleted(mesh.all_edges()) || !none_deleted(mesh.all_faces()))
    return false;
  int next = 0;
  for (auto v : mesh.vertices()) {
    const int m = model.model_vertex(v);
    if (m > next) return false;
    next += m == next;
  }
  return next == model.num_model_vertices;
}

}  // namespace

void write_text_file(const std::string& path, const std::string& text) {
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary);
    out << text;
    if (!out) {
      std::remove(temporary.c_str());
      throw InputError(path + ": cannot write the file");
    }
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    std::remove(temporary.c_str());
    throw InputError(path + ": cannot write the file");
  }
}

std::string sidecar_path(const std::string& mesh_path) {
  const std::size_t slash = mesh_path.find_last_of('/');
  const std::size_t dot = mesh_path.find_last_of('.');
  const bool has_extension = dot != std::string::npos && (slash == std::string::npos || dot > slash);
  return (has_extension ? mesh_path.substr(0, dot) : mesh_path) + ".lq";
}

template <class Mesh>
ModelT<Mesh> read_model(const std::string& path, const ModelReadOptions& options, BuildReport* report) {
  ReadOptions read;
  read.format = options.format;
  read.cad = options.cad;
  const MeshSoup soup = read_mesh(path, read);
  std::vector<std::string> records = soup.sidecar;
  if (records.empty() && path != "-" && !is_cad_path(path)) {  // a CAD model has no records beside it
    const std::string side = sidecar_path(path);
    if (std::ifstream(side).good()) records = read_lines(side);
  }
  BuildReport local;
  ModelT<Mesh> model = build_named<Mesh>(soup, options.build, local, path);
  // Input lines (MSH curves) only mark features; recorded curves replace them.
  if (!records.empty()) apply_sidecar(parse_sidecar(records, path), local.point_model, model, path);
  if (report) *report = std::move(local);
  return model;
}

template <class Mesh>
void write_model(const std::string& path, const ModelT<Mesh>& model, const WriteOptions& options) {
  write_model_soup(path, model_soup(model), options);
}

void write_model_soup(const std::string& path, MeshSoup soup, const WriteOptions& options) {
  output_format(path, options.format);  // first: a path no writer takes leaves no sidecar behind either
  if (path == "-") {
    write_mesh(path, soup, options);  // records travel inside the OBJ stream
    return;
  }
  std::string records;
  for (const std::string& line : soup.sidecar) records += line + '\n';
  soup.sidecar.clear();
  write_text_file(sidecar_path(path), records);
  write_mesh(path, soup, options);
}

template <class Mesh>
ModelT<Mesh> handoff(const ModelT<Mesh>& model) {
  // A compact model (the remesh's T1 is one) is read as it is, not copied;
  // compact() would also relink the copy lists, which no step here reads.
  ModelT<Mesh> compacted;
  const ModelT<Mesh>* written = &model;
  if (!is_compact(model)) {
    compacted = model;
    compact(compacted);
    written = &compacted;
  }
  // No line elements: an OBJ stream carries none.
  BuildReport build;
  ModelT<Mesh> next = build_named<Mesh>(model_to_soup(*written), BuildOptions{}, build, "-");
  apply_sidecar(as_read_back(sidecar_of(*written)), build.point_model, next, "-");
  return next;
}

template Model read_model(const std::string&, const ModelReadOptions&, BuildReport*);
template QuadModel read_model(const std::string&, const ModelReadOptions&, BuildReport*);
template MeshSoup model_soup(const Model&);
template MeshSoup model_soup(const QuadModel&);
template void write_model(const std::string&, const Model&, const WriteOptions&);
template void write_model(const std::string&, const QuadModel&, const WriteOptions&);
template Model handoff(const Model&);
template QuadModel handoff(const QuadModel&);

}  // namespace lq

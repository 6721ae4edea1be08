#include "io/sidecar.hpp"

#include <charconv>

#include "core/error.hpp"
#include "core/records.hpp"

namespace lq {
namespace {

int to_int(const std::string& word, const std::string& where) {
  int value = 0;
  const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), value);
  if (error != std::errc() || end != word.data() + word.size() || value < 0)
    throw InputError(where + ": '" + word + "' is not a non-negative integer");
  return value;
}

}  // namespace

bool is_stage_record(const std::string& keyword) {
  for (const char* k : {"cross", "size", "singularity", "point", "parent"})
    if (keyword == k) return true;
  return false;
}

Sidecar parse_sidecar(const std::vector<std::string>& lines, const std::string& name) {
  Sidecar sidecar;
  for (std::size_t n = 0; n < lines.size(); ++n) {
    const std::vector<std::string> w = record_syntax::words(lines[n]);
    if (w.empty()) continue;
    const std::string where = name + ": sidecar line " + std::to_string(n + 1);
    const std::string& record = w[0];
    auto need = [&](std::size_t count) {
      if (w.size() < count) throw InputError(where + ": record '" + record + "' is too short");
    };
    if (record == "classified") {
      sidecar.classified = true;
    } else if (record == "surfaces") {
      need(2);
      sidecar.num_surfaces = to_int(w[1], where);
    } else if (record == "surface") {
      need(3);
      const int id = to_int(w[1], where);
      if (id >= sidecar.num_surfaces) throw InputError(where + ": surface id beyond 'surfaces'");
      sidecar.surface_names.resize(sidecar.num_surfaces);
      sidecar.surface_names[id] = w[2];
    } else if (record == "curve") {
      need(4);
      const int id = to_int(w[1], where);
      if (id > static_cast<int>(lines.size())) throw InputError(where + ": curve id out of range");
      if (id >= static_cast<int>(sidecar.curves.size())) sidecar.curves.resize(id + 1);
      for (std::size_t i = 2; i < w.size(); ++i) sidecar.curves[id].vertices.push_back(to_int(w[i], where));
    } else if (record == "corner") {
      need(3);
      const int id = to_int(w[1], where);
      if (id > static_cast<int>(lines.size())) throw InputError(where + ": corner id out of range");
      if (id >= static_cast<int>(sidecar.corners.size())) sidecar.corners.resize(id + 1, -1);
      sidecar.corners[id] = to_int(w[2], where);
    } else if (record == "labels") {
      need(2);
      sidecar.labels.reserve(w[1].size());
      for (char c : w[1]) {
        if (c != '0' && c != '1' && c != '-') throw InputError(where + ": labels must be 0, 1 or -");
        sidecar.labels.push_back(c == '-' ? -1 : c - '0');
      }
    } else if (is_stage_record(record)) {
      sidecar.stage_records.push_back(lines[n]);
    } else if (record != "lq-sidecar") {
      throw InputError(where + ": unknown record '" + record + "'");
    }
  }
  return sidecar;
}

std::vector<std::string> format_sidecar(const Sidecar& sidecar) {
  std::vector<std::string> lines{"lq-sidecar 1"};
  if (sidecar.classified) lines.push_back("classified");
  if (sidecar.num_surfaces > 0) lines.push_back("surfaces " + std::to_string(sidecar.num_surfaces));
  for (std::size_t i = 0; i < sidecar.surface_names.size(); ++i)
    if (!sidecar.surface_names[i].empty())
      lines.push_back("surface " + std::to_string(i) + " " + sidecar.surface_names[i]);
  for (std::size_t i = 0; i < sidecar.curves.size(); ++i) {
    std::string line = "curve " + std::to_string(i);
    for (int v : sidecar.curves[i].vertices) line += " " + std::to_string(v);
    lines.push_back(std::move(line));
  }
  for (std::size_t i = 0; i < sidecar.corners.size(); ++i)
    lines.push_back("corner " + std::to_string(i) + " " + std::to_string(sidecar.corners[i]));
  if (!sidecar.labels.empty()) {
    std::string line = "labels ";
    for (int l : sidecar.labels) line += l < 0 ? '-' : static_cast<char>('0' + l);
    lines.push_back(std::move(line));
  }
  lines.insert(lines.end(), sidecar.stage_records.begin(), sidecar.stage_records.end());
  return lines;
}

Sidecar as_read_back(Sidecar sidecar) {
  bool named = false;
  for (std::string& name : sidecar.surface_names) {
    const std::vector<std::string> w = record_syntax::words(name);
    name = w.empty() ? std::string() : w[0];
    named |= !name.empty();
  }
  if (named)
    sidecar.surface_names.resize(sidecar.num_surfaces);
  else
    sidecar.surface_names.clear();
  return sidecar;
}

template <class Mesh>
Sidecar sidecar_of(const ModelT<Mesh>& model) {
  Sidecar sidecar;
  sidecar.classified = model.classified;
  sidecar.num_surfaces = model.num_surfaces;
  sidecar.surface_names = model.surface_names;
  sidecar.curves = model.curves;
  sidecar.stage_records = model.stage_records;
  std::vector<int> labels(model.num_model_vertices, ModelT<Mesh>::kNone);
  bool any_label = false;
  for (auto v : model.mesh.vertices()) {
    if (v.deleted()) continue;
    if (model.is_corner(v)) {
      const int id = model.corner(v);
      if (id >= static_cast<int>(sidecar.corners.size())) sidecar.corners.resize(id + 1, -1);
      sidecar.corners[id] = model.model_vertex(v);
    }
    labels[model.model_vertex(v)] = model.label(v);
    any_label |= model.label(v) != ModelT<Mesh>::kNone;
  }
  if (any_label) sidecar.labels = std::move(labels);
  return sidecar;
}

template <class Mesh>
void apply_sidecar(const Sidecar& sidecar, const std::vector<int>& point_model, ModelT<Mesh>& model,
                   const std::string& name) {
  auto model_vertex = [&](int v) {
    if (v < 0 || v >= static_cast<int>(point_model.size()) || point_model[v] < 0)
      throw InputError(name + ": sidecar refers to vertex " + std::to_string(v) + " that the mesh lacks");
    return point_model[v];
  };
  std::vector<VertexHandle> rep(model.num_model_vertices);
  for (auto v : model.mesh.vertices()) rep[model.model_vertex(v)] = v;

  if (sidecar.num_surfaces > 0) model.num_surfaces = sidecar.num_surfaces;
  if (!sidecar.surface_names.empty()) model.surface_names = sidecar.surface_names;
  for (auto f : model.mesh.faces())
    if (model.surface(f) >= model.num_surfaces)
      throw InputError(name + ": face surface id beyond the sidecar's surface count");

  if (!sidecar.curves.empty()) {
    for (auto e : model.mesh.edges()) model.mesh.property(model.e_curve, e) = ModelT<Mesh>::kNone;
    for (std::size_t id = 0; id < sidecar.curves.size(); ++id) {
      const std::vector<int>& chain = sidecar.curves[id].vertices;
      for (std::size_t i = 0; i + 1 < chain.size(); ++i) {
        const int a = model_vertex(chain[i]), b = model_vertex(chain[i + 1]);
        bool found = false;
        model.for_each_copy(rep[a], [&](VertexHandle va) {
          for (auto h : model.mesh.voh_range(va))
            if (model.model_vertex(h.to()) == b) {
              model.mesh.property(model.e_curve, h.edge()) = static_cast<int>(id);
              found = true;
            }
        });
        if (!found)
          throw InputError(name + ": curve " + std::to_string(id) + " uses an edge the mesh lacks");
      }
    }
  }
  for (std::size_t id = 0; id < sidecar.corners.size(); ++id)
    if (sidecar.corners[id] >= 0) model.set_corner(rep[model_vertex(sidecar.corners[id])], static_cast<int>(id));
  if (!sidecar.labels.empty()) {
    if (sidecar.labels.size() != point_model.size())
      throw InputError(name + ": sidecar labels do not match the vertex count");
    for (std::size_t v = 0; v < sidecar.labels.size(); ++v)
      if (point_model[v] >= 0 && sidecar.labels[v] >= 0) model.set_label(rep[point_model[v]], sidecar.labels[v]);
  }
  update_curves(model);
  model.classified = sidecar.classified;
  model.stage_records = sidecar.stage_records;
}

template Sidecar sidecar_of(const Model&);
template Sidecar sidecar_of(const QuadModel&);
template void apply_sidecar(const Sidecar&, const std::vector<int>&, Model&, const std::string&);
template void apply_sidecar(const Sidecar&, const std::vector<int>&, QuadModel&, const std::string&);

}  // namespace lq

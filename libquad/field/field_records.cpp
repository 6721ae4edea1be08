#include "field/field_records.hpp"

#include <cmath>

#include "core/error.hpp"
#include "core/records.hpp"

namespace lq {
namespace {

// The first copy of every model vertex.
std::vector<VertexHandle> representatives(const Model& model) {
  std::vector<VertexHandle> rep(model.num_model_vertices);
  for (auto v : model.mesh.vertices())
    if (!v.deleted() && !rep.at(model.model_vertex(v)).is_valid()) rep[model.model_vertex(v)] = v;
  return rep;
}

}  // namespace

std::vector<std::string> cross_field_records(const CrossField& field, const Model& model) {
  std::vector<std::string> records;
  const std::vector<VertexHandle> rep = representatives(model);
  for (std::size_t m = 0; m < rep.size(); ++m) {
    if (!rep[m].is_valid()) continue;
    const Vec3 d = field.direction(rep[m]);
    records.push_back("cross " + std::to_string(m) + " " + record_syntax::format(d[0]) + " " + record_syntax::format(d[1]) + " " +
                      record_syntax::format(d[2]));
  }
  for (const Singularity& s : field.singularities())
    records.push_back(s.face.is_valid()
                          ? "singularity face " + std::to_string(s.face.idx()) + " " + std::to_string(s.index4)
                          : "singularity vertex " + std::to_string(model.model_vertex(s.vertex)) + " " +
                                std::to_string(s.index4));
  return records;
}

std::vector<std::string> size_field_records(const SizeField& sizes, const Model& model) {
  std::vector<std::string> records;
  const std::vector<VertexHandle> rep = representatives(model);
  for (std::size_t m = 0; m < rep.size(); ++m)
    if (rep[m].is_valid()) records.push_back("size " + std::to_string(m) + " " + record_syntax::format(sizes.at(rep[m])));
  return records;
}

CrossField cross_field_from_records(const std::vector<std::string>& records, const Model& model,
                                    const std::string& name) {
  std::vector<Vec3> by_model(model.num_model_vertices, Vec3(0, 0, 0));
  std::vector<char> seen(model.num_model_vertices, 0);
  for (std::size_t n = 0; n < records.size(); ++n) {
    const std::vector<std::string> w = record_syntax::words(records[n]);
    if (w.empty() || w[0] != "cross") continue;
    const std::string where = name + ": line " + std::to_string(n + 1);
    if (w.size() != 5) throw InputError(where + ": a cross record is 'cross V DX DY DZ'");
    const double id = record_syntax::number(w[1], where);
    if (id < 0 || id != std::floor(id) || id >= by_model.size()) throw InputError(where + ": no vertex " + w[1]);
    const Vec3 d(record_syntax::number(w[2], where), record_syntax::number(w[3], where), record_syntax::number(w[4], where));
    if (!(std::fabs(d.norm() - 1) < 1e-6)) throw InputError(where + ": the cross direction is not a unit vector");
    by_model[static_cast<std::size_t>(id)] = d;
    seen[static_cast<std::size_t>(id)] = 1;
  }
  std::vector<Vec3> directions(model.mesh.n_vertices(), Vec3(1, 0, 0));
  for (auto v : model.mesh.vertices()) {
    if (v.deleted()) continue;
    const int m = model.model_vertex(v);
    if (!seen[m]) throw InputError(name + ": no cross record for vertex " + std::to_string(m));
    directions[v.idx()] = by_model[m];
  }
  return cross_field_from_directions(model, std::move(directions));
}

SizeField size_field_from_records(const std::vector<std::string>& records, const Model& model,
                                  const std::string& name) {
  std::vector<std::string> sizes;
  for (const std::string& line : records)
    sizes.push_back(record_syntax::keyword(line) == "size" ? line : std::string());  // keep line numbers
  const std::vector<double> by_model = parse_sizes(sizes, model, name);
  std::vector<double> h(model.mesh.n_vertices(), 0.0);
  for (auto v : model.mesh.vertices())
    if (!v.deleted()) h[v.idx()] = by_model[model.model_vertex(v)];
  return SizeField(model, std::move(h));
}

std::vector<std::string> without_field_records(const std::vector<std::string>& records) {
  return record_syntax::without(records, {"cross", "singularity", "size"});
}

}  // namespace lq

// What the test folders share: the model files of a folder (the dev models
// of ../shared/models/dev when present, the bundled ones of models/) and the
// sheets of every curve, which every stage must keep.
#pragma once

#include <algorithm>
#include <dirent.h>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/model.hpp"

namespace lq::testing {

// The paths of the mesh files of `folder`, sorted; none when it is absent.
inline std::vector<std::string> models_in(const std::string& folder) {
  std::vector<std::string> files;
  if (DIR* dir = opendir(folder.c_str())) {
    while (dirent* entry = readdir(dir)) {
      const std::string name = entry->d_name;
      for (const char* ext : {".stl", ".obj", ".msh", ".off", ".ply"})
        if (name.size() > 4 && name.compare(name.size() - 4, 4, ext) == 0) files.push_back(folder + "/" + name);
    }
    closedir(dir);
  }
  std::sort(files.begin(), files.end());
  return files;
}

inline std::vector<std::string> dev_models() { return models_in(LQ_DEV_MODELS); }

// The file name of a path.
inline std::string file_name(const std::string& path) { return path.substr(path.find_last_of('/') + 1); }

// Per curve, the numbers of sheets (mesh edge copies) its model edges have.
template <class Mesh>
std::map<int, std::set<int>> sheets_per_curve(const ModelT<Mesh>& model) {
  std::map<std::pair<int, int>, int> copies, curve_of;
  for (auto e : model.mesh.edges()) {
    if (e.deleted() || !model.is_curve(e)) continue;
    const int a = model.model_vertex(e.v0()), b = model.model_vertex(e.v1());
    const std::pair<int, int> key(std::min(a, b), std::max(a, b));
    ++copies[key];
    curve_of[key] = model.curve(e);
  }
  std::map<int, std::set<int>> sheets;
  for (const auto& [edge, n] : copies) sheets[curve_of[edge]].insert(n);
  return sheets;
}

}  // namespace lq::testing

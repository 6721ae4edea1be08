// Shared helpers of the io tests: a private temporary folder and soup comparisons.
#pragma once

#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <unistd.h>
#include <algorithm>
#include <cstring>
#include <iterator>

#include "core/soup.hpp"

namespace lq::test {

// A folder of this test process, emptied on first use.
inline std::string temp_path(const std::string& file) {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("lq_io_test_" + std::to_string(::getpid()));
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    return d;
  }();
  return (dir / file).string();
}

inline std::string write_file(const std::string& file, const std::string& bytes) {
  const std::string path = temp_path(file);
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

inline std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Number of faces per surface id (-1: the soup has no surfaces).
inline std::map<int, int> surface_histogram(const MeshSoup& soup) {
  std::map<int, int> counts;
  for (std::size_t f = 0; f < soup.num_faces(); ++f) ++counts[soup.face_surface.empty() ? -1 : soup.face_surface[f]];
  return counts;
}

// Same faces in the same order with the same corner positions (within tol).
inline bool same_faces(const MeshSoup& a, const MeshSoup& b, double tol = 0) {
  if (a.num_faces() != b.num_faces()) return false;
  for (std::size_t f = 0; f < a.num_faces(); ++f) {
    if (a.face_size(f) != b.face_size(f)) return false;
    for (std::size_t i = 0; i < a.face_size(f); ++i)
      if ((a.points[a.face(f)[i]] - b.points[b.face(f)[i]]).norm() > tol) return false;
  }
  return true;
}

// Little-endian bytes of a value, to build binary test files by hand.
template <class T>
std::string bytes_of(T value, bool big_endian = false) {
  std::string s(sizeof(T), '\0');
  std::memcpy(s.data(), &value, sizeof(T));
  if (big_endian) std::reverse(s.begin(), s.end());
  return s;
}

}  // namespace lq::test

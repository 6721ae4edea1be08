#include "io/mesh_io.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sys/stat.h>
#include <unistd.h>

#include "core/error.hpp"
#include "io/parse.hpp"

namespace lq {
namespace {

Format resolve(Format format, const std::string& path) {
  return format == Format::Auto ? format_from_path(path) : format;
}

std::string read_all(std::istream& in, const std::string& name) {
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(name + ": read error");
  return data;
}

std::string read_file(const std::string& path) {
  struct stat info;
  if (::stat(path.c_str(), &info) != 0) throw InputError(path + ": cannot open: " + std::strerror(errno));
  if (S_ISDIR(info.st_mode)) throw InputError(path + ": is a directory");
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError(path + ": cannot open: " + std::strerror(errno));
  std::string data;
  if (S_ISREG(info.st_mode)) {
    data.resize(static_cast<std::size_t>(info.st_size));
    file.read(data.data(), static_cast<std::streamsize>(data.size()));
    if (file.gcount() != static_cast<std::streamsize>(data.size())) throw InputError(path + ": read error");
    return data;
  }
  return read_all(file, path);  // a pipe or device: no size known in advance
}

MeshSoup parse(std::string_view data, Format format, const std::string& name) {
  if (data.empty()) throw InputError(name + ": empty file");
  switch (format) {
    case Format::STL: return io::read_stl(data, name);
    case Format::OBJ: return io::read_obj(data, name);
    case Format::OFF: return io::read_off(data, name);
    case Format::PLY: return io::read_ply(data, name);
    case Format::MSH: return io::read_msh(data, name);
    case Format::CAD: throw InputError(name + ": a CAD model is read from a file, not a stream");
    case Format::Auto: break;
  }
  throw InputError(name + ": no mesh format given");
}

}  // namespace

Format format_from_path(const std::string& path) {
  if (path == "-") return Format::OBJ;
  const std::size_t slash = path.find_last_of('/');
  const std::size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
    throw InputError(path + ": no file extension to tell the mesh format (.stl .obj .off .ply .msh, CAD: .step .iges .brep .geo)");
  const std::string extension = path.substr(dot + 1);
  static const std::pair<const char*, Format> kExtensions[] = {
      {"stl", Format::STL}, {"obj", Format::OBJ}, {"off", Format::OFF}, {"ply", Format::PLY}, {"msh", Format::MSH}};
  for (const auto& [name, format] : kExtensions)
    if (io::iequals(extension, name)) return format;
  if (is_cad_path(path)) return Format::CAD;
  throw InputError(path + ": unknown mesh format '." + extension + "' (.stl .obj .off .ply .msh, CAD: .step .iges .brep .geo)");
}

MeshSoup read_mesh(const std::string& path, const ReadOptions& options) {
  const Format format = resolve(options.format, path);
  if (path == "-") return read_mesh(std::cin, format, "<stdin>");
  if (format == Format::CAD) return read_cad(path, options.cad);
  const std::string data = read_file(path);
  return parse(data, format, path);
}

MeshSoup read_mesh(std::istream& in, Format format, const std::string& name) {
  const std::string data = read_all(in, name);
  return parse(data, format == Format::Auto ? Format::OBJ : format, name);
}

void write_mesh(std::ostream& out, const MeshSoup& soup, Format format, bool binary) {
  io::check_soup_for_writing(soup);
  if (!soup.edge_nodes.empty() && format != Format::MSH)
    throw MeshingError("write_mesh: second-order elements are written to MSH only");
  switch (format) {
    case Format::STL: io::write_stl(out, soup, binary); break;
    case Format::Auto:
    case Format::OBJ: io::write_obj(out, soup); break;
    case Format::OFF: io::write_off(out, soup); break;
    case Format::PLY: io::write_ply(out, soup, binary); break;
    case Format::MSH: io::write_msh(out, soup, binary); break;
    case Format::CAD: throw MeshingError("write_mesh: CAD files are read only");
  }
}

Format output_format(const std::string& path, Format format) {
  format = resolve(format, path);
  if (format == Format::CAD) throw InputError(path + ": CAD files are read only: write .msh, .obj, .off, .ply or .stl");
  return format;
}

void write_mesh(const std::string& path, const MeshSoup& soup, const WriteOptions& options) {
  const Format format = output_format(path, options.format);
  if (path == "-") {
    write_mesh(std::cout, soup, format, options.binary);
    std::cout.flush();
    if (!std::cout) throw InputError("<stdout>: write error");
    return;
  }
  // A temporary name in the same folder, so that the rename cannot cross file systems.
  const std::string temp = path + ".tmp" + std::to_string(::getpid());
  try {
    {
      std::ofstream file(temp, std::ios::binary | std::ios::trunc);
      if (!file) throw InputError(path + ": cannot write: " + std::strerror(errno));
      write_mesh(file, soup, format, options.binary);
      file.close();
      if (!file) throw InputError(path + ": write error: " + std::strerror(errno));
    }
    if (std::rename(temp.c_str(), path.c_str()) != 0)
      throw InputError(path + ": cannot rename the written file into place: " + std::strerror(errno));
  } catch (...) {
    std::remove(temp.c_str());
    throw;
  }
}

}  // namespace lq

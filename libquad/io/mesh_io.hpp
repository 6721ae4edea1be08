// Readers and writers of mesh files (docs/FORMATS.md). Every reader checks
// what it reads and throws InputError("<name>: <cause>") for anything it
// cannot take: never a crash, a hang, or a silently wrong mesh.
#pragma once

#include <iosfwd>
#include <string>

#include "core/soup.hpp"
#include "io/cad.hpp"

namespace lq {

// CAD: a CAD file Gmsh triangulates (io/cad.hpp); read only, from a file.
enum class Format { Auto, STL, OBJ, OFF, PLY, MSH, CAD };

// The format named by a path's extension (case-insensitive); "-" is OBJ.
// Throws InputError for an unknown extension.
Format format_from_path(const std::string& path);

struct ReadOptions {
  Format format = Format::Auto;  // Auto: from the extension, OBJ on stdin
  CadOptions cad;                // how fine a CAD file is triangulated
};

// Reads a mesh file, or standard input when path is "-".
MeshSoup read_mesh(const std::string& path, const ReadOptions& options = {});
// Reads from a stream; `name` is used in error messages.
MeshSoup read_mesh(std::istream& in, Format format, const std::string& name);

struct WriteOptions {
  Format format = Format::Auto;  // Auto: from the extension, OBJ on stdout
  bool binary = false;           // PLY and MSH: binary instead of ASCII
};

// The format write_mesh writes `path` in: `format`, or the extension's for
// Auto ("-": OBJ). Throws InputError for an unknown extension and for a CAD
// format, which is read only.
Format output_format(const std::string& path, Format format = Format::Auto);

// Writes to a temporary file beside `path` and renames it into place, so a
// failure leaves nothing behind; "-" writes to standard output.
void write_mesh(const std::string& path, const MeshSoup& soup, const WriteOptions& options = {});
void write_mesh(std::ostream& out, const MeshSoup& soup, Format format, bool binary = false);

}  // namespace lq

// Reading and writing whole models: the mesh file plus its sidecar records,
// either beside it (out.obj + out.lq) or, on a pipe, inside the OBJ stream.
#pragma once

#include <string>

#include "core/build.hpp"
#include "io/mesh_io.hpp"
#include "io/sidecar.hpp"

namespace lq {

struct ModelReadOptions {
  Format format = Format::Auto;
  CadOptions cad;  // a CAD file: how fine Gmsh triangulates it
  BuildOptions build;
};

// Reads the mesh ("-" = stdin), builds the model (repairs in *report) and
// applies the sidecar records that come with it.
template <class Mesh>
ModelT<Mesh> read_model(const std::string& path, const ModelReadOptions& options = {},
                        BuildReport* report = nullptr);

// Writes mesh and records ("-" = stdout, records inline); files are written
// to temporary names and renamed, so a failure leaves nothing behind.
template <class Mesh>
void write_model(const std::string& path, const ModelT<Mesh>& model, const WriteOptions& options = {});

// The two halves of write_model, for a caller that adds to the soup (e.g.
// second-order nodes): the model compacted into a soup, point i = model
// vertex i, with its records in `sidecar` and its curves as line elements
// (line_tag = curve id); and the writing of such a soup, its records beside
// the mesh or, on a pipe, inline.
template <class Mesh>
MeshSoup model_soup(const ModelT<Mesh>& model);
void write_model_soup(const std::string& path, MeshSoup soup, const WriteOptions& options = {});

// What the next stage of a pipe would read: the model compacted and rebuilt
// from its soup (vertex, face and halfedge order of a read), with the records
// as the reader parses them, without the text (docs/algorithms/pipeline.md).
// quadmesh hands each stage's result over this way, so that it gives exactly
// the mesh of the piped tools. Unlike an OBJ reader, it names no unnamed
// surface "s<id>".
template <class Mesh>
ModelT<Mesh> handoff(const ModelT<Mesh>& model);

// Writes text to a temporary file beside path, then renames it into place.
void write_text_file(const std::string& path, const std::string& text);

// The path of the sidecar file that belongs to a mesh path: "a/b.obj" -> "a/b.lq".
std::string sidecar_path(const std::string& mesh_path);

}  // namespace lq

// CAD input through Gmsh's library (docs/FORMATS.md, "CAD models"): the
// model is triangulated by Gmsh with one surface per CAD face and one curve
// per CAD edge, and comes back as the soup an MSH file of it would give.
#pragma once

#include <string>

#include "core/soup.hpp"

namespace lq {

struct CadOptions {
  // The quads' size the triangulation is made for: size if set, else
  // size_rel times the bounding-box diagonal (the pipeline's own defaults).
  double size = 0;
  double size_rel = 0.01;
  // T0's triangles are at most this fraction of that size, so that T0 holds
  // the curved surfaces well below the quads' own deviation. (Gmsh's own
  // curvature sizing is not used: in Gmsh 4.8 it corrupts memory on some
  // models, Kurbelwelle.stp among them.)
  double triangle_fraction = 0.75;
  // Gmsh runs in a child process, stopped after this long (0: never), so
  // that a CAD file Gmsh hangs on cannot hang the run.
  int timeout_seconds = 600;
};

// Whether the path names a CAD file: .step .stp .iges .igs .brep .geo (any case).
bool is_cad_path(const std::string& path);

// Whether this build reads CAD files (built with LQ_WITH_GMSH).
bool cad_input_available();

// Triangulates the CAD model at path. Throws InputError for a file Gmsh
// cannot read or mesh, and when the build has no Gmsh (saying how to get it).
// A .geo file is a script Gmsh runs (it can run commands): read only those
// you trust. Gmsh runs in a forked child, so call this before starting
// threads of your own.
MeshSoup read_cad(const std::string& path, const CadOptions& options = {});

}  // namespace lq

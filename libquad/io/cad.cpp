#include "io/cad.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <stdexcept>
#include <string>
#include <string_view>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <unordered_map>
#include <vector>

#include "core/error.hpp"
#include "io/parse.hpp"

#ifdef LQ_WITH_GMSH
#include <dlfcn.h>
#include <gmshc.h>
#endif

namespace lq {

bool is_cad_path(const std::string& path) {
  const std::size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || path.find('/', dot) != std::string::npos) return false;
  const std::string_view extension = std::string_view(path).substr(dot + 1);
  for (const char* cad : {"step", "stp", "iges", "igs", "brep", "geo"})
    if (io::iequals(extension, cad)) return true;
  return false;
}

#ifndef LQ_WITH_GMSH

bool cad_input_available() { return false; }

MeshSoup read_cad(const std::string& path, const CadOptions&) {
  throw InputError(path +
                   ": CAD input needs libquad built with Gmsh's library: install libgmsh-dev (scripts/setup "
                   "does) and configure with -DLQ_WITH_GMSH=ON");
}

#else

bool cad_input_available() { return true; }

namespace {

// Gmsh's C API, loaded with dlopen in the child process that reads one file
// (triangulate_apart): the tools never map Gmsh's library and its hundred
// dependencies (OpenCASCADE, FLTK, X11) unless they read CAD, which keeps
// their start and memory as without it. Its errors are thrown as the last
// error's text (a std::string), as Gmsh's own C++ API does.
class Gmsh {
 public:
  Gmsh() {
    for (const char* name : {LQ_GMSH_LIBRARY, LQ_GMSH_SONAME})
      if ((library_ = ::dlopen(name, RTLD_NOW | RTLD_LOCAL))) break;
    if (!library_) throw std::string("cannot load Gmsh's library " LQ_GMSH_SONAME ": ") + ::dlerror();
    load(initialize_, "gmshInitialize");
    load(set_number_, "gmshOptionSetNumber");
    load(open_, "gmshOpen");
    load(bounding_box_, "gmshModelGetBoundingBox");
    load(clear_, "gmshModelMeshClear");
    load(generate_, "gmshModelMeshGenerate");
    load(get_nodes_, "gmshModelMeshGetNodes");
    load(get_entities_, "gmshModelGetEntities");
    load(get_elements_, "gmshModelMeshGetElementsByType");
    load(free_, "gmshFree");
    load(last_error_, "gmshLoggerGetLastError");
    int ierr = 0;
    initialize_(0, nullptr, 0, &ierr);  // no user configuration files: runs do not depend on them
    check(ierr);
    set("General.Terminal", 0);
    // One thread: the runs are reproducible, and Gmsh 4.8's parallel surface
    // meshing corrupts its heap on some models (Kurbelwelle.stp).
    set("General.NumThreads", 1);
    set("Mesh.MaxNumThreads2D", 1);
  }
  Gmsh(const Gmsh&) = delete;
  Gmsh& operator=(const Gmsh&) = delete;
  // No destructor: the child ends with _exit, and Gmsh is never finalised.

  void set(const char* option, double value) { call(set_number_, option, value); }
  void open(const std::string& path) { call(open_, path.c_str()); }
  std::array<double, 6> bounding_box() {
    std::array<double, 6> box{};
    call(bounding_box_, -1, -1, &box[0], &box[1], &box[2], &box[3], &box[4], &box[5]);
    return box;
  }
  void clear_mesh() { call(clear_, nullptr, std::size_t{0}); }
  void generate(int dim) { call(generate_, dim); }
  // All nodes: tags and coordinates (3 per node).
  void nodes(std::vector<std::size_t>& tags, std::vector<double>& coords) {
    std::size_t *t = nullptr, nt = 0, np = 0;
    double *c = nullptr, *parametric = nullptr;
    std::size_t nc = 0;
    call(get_nodes_, &t, &nt, &c, &nc, &parametric, &np, -1, -1, 0, 0);
    tags.assign(t, t + nt);
    coords.assign(c, c + nc);
    for (void* block : {static_cast<void*>(t), static_cast<void*>(c), static_cast<void*>(parametric)}) free_(block);
  }
  // The entity tags of a dimension, increasing.
  std::vector<int> entities(int dim) {
    int* pairs = nullptr;
    std::size_t n = 0;
    call(get_entities_, &pairs, &n, dim);
    std::vector<int> tags;
    for (std::size_t i = 1; i < n; i += 2) tags.push_back(pairs[i]);
    free_(pairs);
    std::sort(tags.begin(), tags.end());
    return tags;
  }
  // The node tags of an entity's elements of one type, concatenated.
  std::vector<std::size_t> element_nodes(int type, int entity) {
    std::size_t *elements = nullptr, *nodes = nullptr, ne = 0, nn = 0;
    call(get_elements_, type, &elements, &ne, &nodes, &nn, entity, std::size_t{0}, std::size_t{1});
    std::vector<std::size_t> result(nodes, nodes + nn);
    free_(elements);
    free_(nodes);
    return result;
  }

 private:
  template <class F>
  void load(F*& f, const char* name) {
    f = reinterpret_cast<F*>(::dlsym(library_, name));
    if (!f) throw std::string("Gmsh's library lacks ") + name;
  }
  template <class F, class... Args>
  void call(F* f, Args... args) {
    int ierr = 0;
    f(args..., &ierr);
    check(ierr);
  }
  void check(int ierr) {
    if (ierr == 0) return;
    char* text = nullptr;
    int ignored = 0;
    last_error_(&text, &ignored);
    std::string error = text ? text : "error " + std::to_string(ierr);
    free_(text);
    throw error;
  }

  void* library_ = nullptr;
  decltype(&::gmshInitialize) initialize_ = nullptr;
  decltype(&::gmshOptionSetNumber) set_number_ = nullptr;
  decltype(&::gmshOpen) open_ = nullptr;
  decltype(&::gmshModelGetBoundingBox) bounding_box_ = nullptr;
  decltype(&::gmshModelMeshClear) clear_ = nullptr;
  decltype(&::gmshModelMeshGenerate) generate_ = nullptr;
  decltype(&::gmshModelMeshGetNodes) get_nodes_ = nullptr;
  decltype(&::gmshModelGetEntities) get_entities_ = nullptr;
  decltype(&::gmshModelMeshGetElementsByType) get_elements_ = nullptr;
  decltype(&::gmshFree) free_ = nullptr;
  decltype(&::gmshLoggerGetLastError) last_error_ = nullptr;
};

// The nodes of every entity, as soup points: Gmsh node tag -> point index.
std::unordered_map<std::size_t, int> read_nodes(Gmsh& gmsh, MeshSoup& soup) {
  std::vector<std::size_t> tags;
  std::vector<double> coords;
  gmsh.nodes(tags, coords);
  std::unordered_map<std::size_t, int> index;
  index.reserve(tags.size());
  soup.points.reserve(tags.size());
  for (std::size_t i = 0; i < tags.size() && 3 * i + 2 < coords.size(); ++i) {
    const Vec3 p(coords[3 * i], coords[3 * i + 1], coords[3 * i + 2]);
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) continue;
    index.emplace(tags[i], static_cast<int>(soup.points.size()));
    soup.points.push_back(p);
  }
  return index;
}

MeshSoup triangulate(Gmsh& gmsh, const std::string& path, const CadOptions& options) {
  gmsh.open(path);
  // A .geo script may have meshed already, or set options that would make
  // another T0 than the one asked for: its mesh goes, and the options that
  // shape T0 are ours (its own point sizes still refine it).
  gmsh.clear_mesh();
  gmsh.set("Mesh.MeshSizeFactor", 1);
  gmsh.set("Mesh.MeshSizeMin", 0);
  gmsh.set("Mesh.ElementOrder", 1);
  gmsh.set("Mesh.RecombineAll", 0);
  gmsh.set("Mesh.SubdivisionAlgorithm", 0);
  const auto [x0, y0, z0, x1, y1, z1] = gmsh.bounding_box();
  const double diagonal = std::sqrt((x1 - x0) * (x1 - x0) + (y1 - y0) * (y1 - y0) + (z1 - z0) * (z1 - z0));
  if (!(diagonal > 0) || !std::isfinite(diagonal)) throw InputError(path + ": the CAD model is empty");
  const double h = options.size > 0 ? options.size : options.size_rel * diagonal;
  gmsh.set("Mesh.MeshSizeMax", options.triangle_fraction * h);
  gmsh.generate(2);

  MeshSoup soup;
  const std::unordered_map<std::size_t, int> index = read_nodes(gmsh, soup);
  const auto point = [&](std::size_t tag) {
    const auto it = index.find(tag);
    if (it == index.end()) throw InputError(path + ": Gmsh's mesh refers to a node it does not have");
    return it->second;
  };
  // Surfaces numbered 0..n-1 by increasing tag and named by it, as the MSH
  // reader does with an MSH file of the same mesh. Quads come from surfaces
  // a script recombines (its Recombine constraints survive the options
  // above): T0 takes each as two triangles.
  for (int tag : gmsh.entities(2)) {
    const std::vector<std::size_t> triangles = gmsh.element_nodes(2, tag), quads = gmsh.element_nodes(3, tag);
    if (triangles.empty() && quads.empty()) continue;
    const int id = static_cast<int>(soup.surface_names.size());
    soup.surface_names.push_back(std::to_string(tag));
    for (std::size_t e = 0; e + 3 <= triangles.size(); e += 3)
      soup.add_face({point(triangles[e]), point(triangles[e + 1]), point(triangles[e + 2])}, id);
    for (std::size_t e = 0; e + 4 <= quads.size(); e += 4) {
      soup.add_face({point(quads[e]), point(quads[e + 1]), point(quads[e + 2])}, id);
      soup.add_face({point(quads[e]), point(quads[e + 2]), point(quads[e + 3])}, id);
    }
  }
  // CAD edges become curves, but for seams (the edge where a periodic face,
  // a cylinder's, meets itself): no feature, only the face's parametrisation.
  std::unordered_map<std::uint64_t, std::vector<int>> edge_surfaces;
  for (std::size_t f = 0; f < soup.num_faces(); ++f)
    for (int i = 0; i < 3; ++i)
      edge_surfaces[edge_key(soup.face(f)[i], soup.face(f)[(i + 1) % 3])].push_back(soup.face_surface[f]);
  for (int tag : gmsh.entities(1)) {
    const std::vector<std::size_t> lines = gmsh.element_nodes(1, tag);
    for (std::size_t e = 0; e + 2 <= lines.size(); e += 2) {
      const int a = point(lines[e]), b = point(lines[e + 1]);
      const auto it = edge_surfaces.find(edge_key(a, b));
      if (it != edge_surfaces.end() && it->second.size() == 2 && it->second[0] == it->second[1]) continue;  // a seam
      soup.lines.push_back({a, b});
      soup.line_tag.push_back(tag);
    }
  }
  if (soup.num_faces() == 0) throw InputError(path + ": Gmsh made no surface triangles of it (a model without faces?)");
  return soup;
}

// The soup through a pipe: the child that ran Gmsh writes it, the parent
// reads it back. Plain native-endian bytes: both ends are this program.
class Blob {
 public:
  template <class T>
  void put(const std::vector<T>& items) {
    put_size(items.size());
    bytes_.append(reinterpret_cast<const char*>(items.data()), items.size() * sizeof(T));
  }
  void put(const std::string& text) {
    put_size(text.size());
    bytes_ += text;
  }
  void put_size(std::uint64_t n) { bytes_.append(reinterpret_cast<const char*>(&n), sizeof n); }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

class BlobReader {
 public:
  explicit BlobReader(std::string_view bytes) : rest_(bytes) {}
  template <class T>
  void get(std::vector<T>& items) {
    const std::uint64_t n = get_size();
    if (n > rest_.size() / sizeof(T)) throw std::runtime_error("truncated");
    items.resize(n);
    std::memcpy(items.data(), rest_.data(), n * sizeof(T));
    rest_.remove_prefix(n * sizeof(T));
  }
  void get(std::string& text) {
    const std::uint64_t n = get_size();
    if (n > rest_.size()) throw std::runtime_error("truncated");
    text.assign(rest_.data(), n);
    rest_.remove_prefix(n);
  }
  std::uint64_t get_size() {
    std::uint64_t n;
    if (rest_.size() < sizeof n) throw std::runtime_error("truncated");
    std::memcpy(&n, rest_.data(), sizeof n);
    rest_.remove_prefix(sizeof n);
    return n;
  }

 private:
  std::string_view rest_;
};

std::string encode(const MeshSoup& soup) {
  Blob blob;
  blob.put(soup.points);
  blob.put(soup.face_vertices);
  blob.put(soup.face_offsets);
  blob.put(soup.face_surface);
  blob.put_size(soup.surface_names.size());
  for (const std::string& name : soup.surface_names) blob.put(name);
  blob.put(soup.lines);
  blob.put(soup.line_tag);
  return blob.bytes();
}

MeshSoup decode(std::string_view bytes) {
  BlobReader in(bytes);
  MeshSoup soup;
  in.get(soup.points);
  in.get(soup.face_vertices);
  in.get(soup.face_offsets);
  in.get(soup.face_surface);
  soup.surface_names.resize(in.get_size());
  for (std::string& name : soup.surface_names) in.get(name);
  in.get(soup.lines);
  in.get(soup.line_tag);
  return soup;
}

void write_all(int fd, const std::string& bytes) {
  for (std::size_t done = 0; done < bytes.size();) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    done += static_cast<std::size_t>(n);
  }
}

// Runs Gmsh in a child process: a crash inside Gmsh's library (4.8 has some,
// e.g. its curvature sizing on Kurbelwelle.stp) then becomes an error of
// this one input instead of killing the run. The child sends back a status
// byte ('+' soup, '-' error text) and the payload.
MeshSoup triangulate_apart(const std::string& path, const CadOptions& options) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw InputError(path + ": cannot start Gmsh: " + std::strerror(errno));
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t child = ::fork();
  if (child < 0) {
    ::close(fds[0]), ::close(fds[1]);
    throw InputError(path + ": cannot start Gmsh: " + std::strerror(errno));
  }
  if (child == 0) {
    ::close(fds[0]);
    if (options.timeout_seconds > 0) ::alarm(static_cast<unsigned>(options.timeout_seconds));  // a hang ends here
    std::string message;
    try {
      // OpenCASCADE prints its errors on standard output, which may be the
      // pipe our mesh goes to: away with it; the error comes back in `message`.
      const int null = ::open("/dev/null", O_WRONLY);
      if (null >= 0) ::dup2(null, STDOUT_FILENO), ::close(null);
      Gmsh gmsh;
      message = '+' + encode(triangulate(gmsh, path, options));
    } catch (const std::string& gmsh_error) {  // Gmsh's library throws its last error as a string
      message = "-Gmsh: " + gmsh_error;
    } catch (const std::exception& e) {
      message = std::string("-") + e.what();
    } catch (...) {
      message = "-Gmsh failed on it";
    }
    write_all(fds[1], message);
    ::_exit(0);  // no finalize, no destructors or atexit handlers of the parent's state
  }
  ::close(fds[1]);
  std::string reply;
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fds[0], buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    reply.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFSIGNALED(status) && WTERMSIG(status) == SIGALRM)
    throw InputError(path + ": Gmsh did not triangulate it within " + std::to_string(options.timeout_seconds) + " s");
  if (WIFSIGNALED(status))
    throw InputError(path + ": Gmsh crashed while triangulating it (signal " + std::to_string(WTERMSIG(status)) + ")");
  if (reply.empty()) throw InputError(path + ": Gmsh ended without a result");
  if (reply[0] == '-') {
    std::string cause = reply.substr(1);
    // Errors raised by our own checks already name the file.
    if (cause.rfind(path + ": ", 0) == 0) cause.erase(0, path.size() + 2);
    throw InputError(path + ": " + cause);
  }
  try {
    return decode(std::string_view(reply).substr(1));
  } catch (const std::runtime_error&) {
    throw InputError(path + ": Gmsh's result came back truncated");
  }
}

}  // namespace

MeshSoup read_cad(const std::string& path, const CadOptions& options) {
  struct stat info;
  if (::stat(path.c_str(), &info) != 0 || !S_ISREG(info.st_mode) || ::access(path.c_str(), R_OK) != 0)
    throw InputError(path + ": cannot open the CAD file");
  return triangulate_apart(path, options);
}

#endif

}  // namespace lq

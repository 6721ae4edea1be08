// handoff hands a model over in memory: it must give the model that the
// written text (mesh soup plus sidecar lines) gives when read back.
#include <catch2/catch.hpp>

#include "classify/classify.hpp"
#include "core/build.hpp"
#include "core/shapes.hpp"
#include "io/model_io.hpp"
#include "pipeline/pipeline.hpp"

using namespace lq;

namespace {

// The text route handoff stands for: the records formatted and parsed back.
template <class Mesh>
ModelT<Mesh> through_text(const ModelT<Mesh>& model) {
  ModelT<Mesh> compacted = model;
  compact(compacted);
  BuildReport build;
  ModelT<Mesh> back = build_model<Mesh>(model_to_soup(compacted), BuildOptions{}, &build);
  apply_sidecar(parse_sidecar(format_sidecar(sidecar_of(compacted)), "text"), build.point_model, back, "text");
  return back;
}

// Same elements in the same order, the same halfedge structure and the same
// model properties.
template <class Mesh>
void check_same_model(const ModelT<Mesh>& a, const ModelT<Mesh>& b) {
  REQUIRE(a.mesh.n_vertices() == b.mesh.n_vertices());
  REQUIRE(a.mesh.n_halfedges() == b.mesh.n_halfedges());
  REQUIRE(a.mesh.n_faces() == b.mesh.n_faces());
  CHECK(a.num_model_vertices == b.num_model_vertices);
  int differences = 0;
  for (auto v : a.mesh.vertices()) {
    const VertexHandle w(v.idx());
    differences += a.mesh.point(v) != b.mesh.point(w) || a.model_vertex(v) != b.model_vertex(w) ||
                   a.label(v) != b.label(w) || a.corner(v) != b.corner(w) ||
                   a.mesh.halfedge_handle(v).idx() != b.mesh.halfedge_handle(w).idx();
  }
  for (auto h : a.mesh.halfedges()) {
    const HalfedgeHandle g(h.idx());
    differences += a.mesh.to_vertex_handle(h).idx() != b.mesh.to_vertex_handle(g).idx() ||
                   a.mesh.next_halfedge_handle(h).idx() != b.mesh.next_halfedge_handle(g).idx() ||
                   a.mesh.face_handle(h).idx() != b.mesh.face_handle(g).idx() || a.curve(h) != b.curve(g);
  }
  for (auto f : a.mesh.faces())
    differences += a.surface(f) != b.surface(FaceHandle(f.idx())) ||
                   a.mesh.halfedge_handle(f).idx() != b.mesh.halfedge_handle(FaceHandle(f.idx())).idx();
  CHECK(differences == 0);
  CHECK(a.num_surfaces == b.num_surfaces);
  CHECK(a.surface_names == b.surface_names);
  CHECK(a.classified == b.classified);
  CHECK(a.stage_records == b.stage_records);
  REQUIRE(a.curves.size() == b.curves.size());
  for (std::size_t c = 0; c < a.curves.size(); ++c) CHECK(a.curves[c].vertices == b.curves[c].vertices);
}

// Two boxes, classified, with surface names the text cuts or drops and stage
// records that travel verbatim.
Model named_boxes() {
  Model model = build_model<TriMesh>(shapes::two_boxes(3));
  classify(model);
  model.classified = true;
  REQUIRE(model.num_surfaces > 4);
  model.surface_names.assign(model.num_surfaces, "");
  model.surface_names[0] = "outer wall";
  model.surface_names[2] = " lid";
  model.surface_names[3] = "s3";
  model.stage_records = {"size 0 0.25", "size 1 0.5"};
  return model;
}

}  // namespace

TEST_CASE("as_read_back is the sidecar parse_sidecar reads from format_sidecar", "[io][sidecar]") {
  Sidecar sidecar;
  sidecar.classified = true;
  sidecar.num_surfaces = 5;
  sidecar.surface_names = {"outer wall", "", " lid", "s3"};
  sidecar.curves = {Curve{{0, 1, 2}}, Curve{{3, 4, 5, 3}}};
  sidecar.corners = {7, 2};
  sidecar.labels = {0, 1, -1, 1, 0, 0, 1, 1};
  sidecar.stage_records = {"cross 0 1 0 0", "point corner 7 0"};
  auto check_same = [](const Sidecar& a, const Sidecar& b) {
    CHECK(a.classified == b.classified);
    CHECK(a.num_surfaces == b.num_surfaces);
    CHECK(a.surface_names == b.surface_names);
    REQUIRE(a.curves.size() == b.curves.size());
    for (std::size_t c = 0; c < a.curves.size(); ++c) CHECK(a.curves[c].vertices == b.curves[c].vertices);
    CHECK(a.corners == b.corners);
    CHECK(a.labels == b.labels);
    CHECK(a.stage_records == b.stage_records);
  };
  const Sidecar back = as_read_back(sidecar);
  CHECK(back.surface_names == std::vector<std::string>{"outer", "", "lid", "s3", ""});
  check_same(back, parse_sidecar(format_sidecar(sidecar), "text"));
  SECTION("no surface named: no names") {
    sidecar.surface_names = {"", ""};
    CHECK(as_read_back(sidecar).surface_names.empty());
    check_same(as_read_back(sidecar), parse_sidecar(format_sidecar(sidecar), "text"));
  }
}

TEST_CASE("handoff gives the model of the text route", "[io][handoff]") {
  const Model t0 = named_boxes();
  const Model handed = handoff(t0);
  check_same_model(handed, through_text(t0));
  CHECK(handed.surface_names[0] == "outer");  // as a reader of the sidecar gets it
  // Handing over again changes nothing.
  check_same_model(handoff(handed), handed);

  SECTION("a model with a deleted vertex: compacted first") {
    Model holed = handed;
    VertexHandle inner;
    for (auto v : holed.mesh.vertices()) {
      bool on_curve = holed.is_corner(v);
      for (auto e : v.edges()) on_curve = on_curve || holed.curve(e) != Model::kNone;
      if (!on_curve) inner = v;
    }
    REQUIRE(inner.is_valid());
    holed.mesh.delete_vertex(inner);
    const Model back = handoff(holed);
    check_same_model(back, through_text(holed));
    CHECK(back.num_model_vertices == handed.num_model_vertices - 1);
  }
  SECTION("paired quads with labels") {
    Model t1 = handed;
    PairReport report;
    QuadModel quads = pair_stage(t1, SizeRequest{0.3, 0, 0}, PairOptions{}, &report);
    REQUIRE(quads.mesh.n_faces() > 20);
    check_same_model(handoff(quads), through_text(quads));
  }
}

// Mesh types of libquad: OpenMesh kernels with double-precision points and
// the status attributes that delete/collapse need.
#pragma once

#include <limits>

#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

namespace lq {

struct MeshTraits : public OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
  VertexAttributes(OpenMesh::Attributes::Status);
  HalfedgeAttributes(OpenMesh::Attributes::Status | OpenMesh::Attributes::PrevHalfedge);
  EdgeAttributes(OpenMesh::Attributes::Status);
  FaceAttributes(OpenMesh::Attributes::Status);
};

using TriMesh = OpenMesh::TriMesh_ArrayKernelT<MeshTraits>;
using PolyMesh = OpenMesh::PolyMesh_ArrayKernelT<MeshTraits>;
using Vec3 = OpenMesh::Vec3d;
using OpenMesh::EdgeHandle;
using OpenMesh::FaceHandle;
using OpenMesh::HalfedgeHandle;
using OpenMesh::VertexHandle;

// The diagonal of the axis-aligned bounding box of the live vertices; 0 without any.
template <class Mesh>
double bbox_diagonal(const Mesh& mesh) {
  Vec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
  for (auto v : mesh.vertices())
    if (!mesh.status(v).deleted()) lo.minimize(mesh.point(v)), hi.maximize(mesh.point(v));
  return lo[0] <= hi[0] ? (hi - lo).norm() : 0.0;
}

}  // namespace lq

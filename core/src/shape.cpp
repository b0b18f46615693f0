// shape.cpp — bounds of triangle meshes, primitive shapes and placed shape instances.
#include "pliant/core/shape.h"

namespace pliant::core {

Eigen::AlignedBox3d TriangleMesh::bounds() const {
  Eigen::AlignedBox3d box;  // empty
  for (const Eigen::Vector3d& v : vertices) box.extend(v);
  return box;
}

Eigen::AlignedBox3d Shape::local_bounds() const {
  switch (kind) {
    case Kind::Box:
      return Eigen::AlignedBox3d(-0.5 * size, 0.5 * size);
    case Kind::Sphere:
      return Eigen::AlignedBox3d(Eigen::Vector3d::Constant(-radius), Eigen::Vector3d::Constant(radius));
    case Kind::Cylinder:
      return Eigen::AlignedBox3d(Eigen::Vector3d(-radius, -radius, -0.5 * height),
                                 Eigen::Vector3d(radius, radius, 0.5 * height));
    case Kind::Mesh:
      return mesh ? mesh->bounds() : Eigen::AlignedBox3d();
  }
  return Eigen::AlignedBox3d();
}

Eigen::AlignedBox3d ShapeInstance::world_bounds() const {
  const Eigen::AlignedBox3d local = shape.local_bounds();
  Eigen::AlignedBox3d world;  // empty
  if (local.isEmpty()) return world;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner((c & 1) ? local.max().x() : local.min().x(),
                                 (c & 2) ? local.max().y() : local.min().y(),
                                 (c & 4) ? local.max().z() : local.min().z());
    world.extend(pose * corner);
  }
  return world;
}

const char* to_string(Shape::Kind k) {
  switch (k) {
    case Shape::Kind::Box:
      return "box";
    case Shape::Kind::Sphere:
      return "sphere";
    case Shape::Kind::Cylinder:
      return "cylinder";
    case Shape::Kind::Mesh:
      return "mesh";
  }
  return "unknown";
}

}  // namespace pliant::core

// shape.h — geometry the scenarios are built from: primitives and triangle meshes.
// Meshes come from assimp (mesh_io.cpp); all shapes are solids in their own frame.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

namespace pliant::core {

/// @brief Indexed triangle mesh in metres, in the shape's own frame.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> faces;  ///< counter-clockwise seen from outside (not relied upon)
  std::string source;                  ///< file it was loaded from (for messages)

  Eigen::AlignedBox3d bounds() const;
};

/// @brief A solid: box (full edge lengths `size`), sphere (`radius`), cylinder along local z
/// (`radius`, `height`, centred at the origin) or a closed triangle mesh.
struct Shape {
  enum class Kind { Box, Sphere, Cylinder, Mesh };
  Kind kind = Kind::Box;
  Eigen::Vector3d size{0.0, 0.0, 0.0};
  double radius = 0.0;
  double height = 0.0;
  std::shared_ptr<const TriangleMesh> mesh;

  static Shape box(const Eigen::Vector3d& size) {
    Shape s;
    s.kind = Kind::Box;
    s.size = size;
    return s;
  }
  static Shape sphere(double r) {
    Shape s;
    s.kind = Kind::Sphere;
    s.radius = r;
    return s;
  }
  static Shape cylinder(double r, double h) {
    Shape s;
    s.kind = Kind::Cylinder;
    s.radius = r;
    s.height = h;
    return s;
  }
  static Shape from_mesh(std::shared_ptr<const TriangleMesh> m) {
    Shape s;
    s.kind = Kind::Mesh;
    s.mesh = std::move(m);
    return s;
  }

  /// @brief Axis-aligned bounds in the shape frame.
  Eigen::AlignedBox3d local_bounds() const;
};

/// @brief A shape placed in the world.
struct ShapeInstance {
  Shape shape;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< shape frame -> world

  Eigen::AlignedBox3d world_bounds() const;
};

const char* to_string(Shape::Kind k);

}  // namespace pliant::core

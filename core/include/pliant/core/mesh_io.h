// mesh_io.h — loading triangle meshes with assimp (OBJ, STL, PLY, OFF, DAE, glTF/GLB, ...).
#pragma once

#include <memory>
#include <string>

#include "pliant/core/shape.h"

namespace pliant::core {

/// @brief Options applied while loading a mesh.
struct MeshLoadOptions {
  double scale = 1.0;  ///< multiply every vertex (use 0.001 for a file in millimetres)
};

/// @brief Load all meshes of a file into one triangle mesh (node transforms applied, vertices merged).
/// @throws Error naming the file when it is missing, unreadable, of an unknown format, or has no faces.
std::shared_ptr<const TriangleMesh> load_mesh(const std::string& path, const MeshLoadOptions& options = {});

}  // namespace pliant::core

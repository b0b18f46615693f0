// mesh_io.cpp — load_mesh: any assimp-readable mesh file (OBJ, STL, PLY, OFF, DAE, glTF/GLB, ...)
// into one welded, world-of-the-file TriangleMesh, with one-line "<path>: <problem>" errors.
#include "pliant/core/mesh_io.h"

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unordered_map>

#include "pliant/core/error.h"
#include "pliant/core/text.h"

namespace pliant::core {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& problem) {
  throw Error(format_error(path, "", problem));
}

Eigen::Matrix4d to_eigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d e;
  e << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3, m.d4;
  return e;
}

/// Exact-position key for welding vertices (per-face normals or UVs keep assimp from merging them).
struct PositionKey {
  std::uint64_t x, y, z;
  bool operator==(const PositionKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct PositionKeyHash {
  std::size_t operator()(const PositionKey& k) const {
    std::uint64_t h = k.x * 0x9E3779B97F4A7C15ull;
    h ^= k.y + 0x7F4A7C159E3779B9ull + (h << 6) + (h >> 2);
    h ^= k.z + 0x94D049BB133111EBull + (h << 6) + (h >> 2);
    return std::size_t(h);
  }
};
std::uint64_t bits(double v) {
  v += 0.0;  // -0.0 -> +0.0
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

/// Collects the triangles of a scene, applying node transforms and the load scale.
class SceneCollector {
 public:
  SceneCollector(const std::string& path, const aiScene& scene, double scale)
      : path_(path), scene_(scene), scale_(scale) {}

  void collect(const aiNode& node, const Eigen::Matrix4d& parent) {
    const Eigen::Matrix4d global = parent * to_eigen(node.mTransformation);
    for (unsigned m = 0; m < node.mNumMeshes; ++m) {
      const unsigned mesh_index = node.mMeshes[m];
      if (mesh_index >= scene_.mNumMeshes || !scene_.mMeshes[mesh_index]) continue;
      add_mesh(*scene_.mMeshes[mesh_index], mesh_index, global);
    }
    for (unsigned c = 0; c < node.mNumChildren; ++c)
      if (node.mChildren[c]) collect(*node.mChildren[c], global);
  }

  TriangleMesh take() { return std::move(mesh_); }

 private:
  void add_mesh(const aiMesh& mesh, unsigned mesh_index, const Eigen::Matrix4d& transform) {
    if (!(mesh.mPrimitiveTypes & aiPrimitiveType_TRIANGLE) || !mesh.mVertices) return;
    std::vector<int> remap(mesh.mNumVertices, -1);
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines are not part of the solid
      Eigen::Vector3i tri;
      for (int c = 0; c < 3; ++c) {
        const unsigned vi = face.mIndices[c];
        if (vi >= mesh.mNumVertices) {
          std::ostringstream msg;
          msg << "face " << f << " of mesh " << mesh_index << " refers to missing vertex " << vi;
          fail(path_, msg.str());
        }
        if (remap[vi] < 0) remap[vi] = weld(mesh.mVertices[vi], mesh_index, vi, transform);
        tri[c] = remap[vi];
      }
      mesh_.faces.push_back(tri);
    }
  }

  int weld(const aiVector3D& v, unsigned mesh_index, unsigned vertex_index, const Eigen::Matrix4d& transform) {
    const Eigen::Vector4d h = transform * Eigen::Vector4d(double(v.x), double(v.y), double(v.z), 1.0);
    const Eigen::Vector3d p = scale_ * h.head<3>() / (h.w() == 0.0 ? 1.0 : h.w());
    if (!p.allFinite()) {
      std::ostringstream msg;
      msg << "vertex " << vertex_index << " of mesh " << mesh_index << " has a non-finite coordinate (" << v.x << ", "
          << v.y << ", " << v.z << ")";
      fail(path_, msg.str());
    }
    const PositionKey key{bits(p.x()), bits(p.y()), bits(p.z())};
    const auto [it, inserted] = index_.emplace(key, int(mesh_.vertices.size()));
    if (inserted) mesh_.vertices.push_back(p);
    return it->second;
  }

  const std::string& path_;
  const aiScene& scene_;
  double scale_;
  TriangleMesh mesh_;
  std::unordered_map<PositionKey, int, PositionKeyHash> index_;
};

[[noreturn]] void import_failed(const std::string& path, const Assimp::Importer& importer) {
  const std::string why = one_line(importer.GetErrorString());
  fail(path, "assimp import failed: " + (why.empty() ? std::string("unknown error") : why));
}

/// Does any mesh of the raw scene hold a face with three or more corners?
bool has_polygon(const aiScene& scene) {
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh* mesh = scene.mMeshes[m];
    if (!mesh) continue;
    for (unsigned f = 0; f < mesh->mNumFaces; ++f)
      if (mesh->mFaces[f].mNumIndices >= 3) return true;
  }
  return false;
}

/// Drop repeated-index and zero-area triangles, then unreferenced vertices.
void drop_degenerate(TriangleMesh& mesh) {
  std::vector<Eigen::Vector3i> kept;
  kept.reserve(mesh.faces.size());
  for (const Eigen::Vector3i& f : mesh.faces) {
    if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2]) continue;
    const Eigen::Vector3d& a = mesh.vertices[std::size_t(f[0])];
    const Eigen::Vector3d& b = mesh.vertices[std::size_t(f[1])];
    const Eigen::Vector3d& c = mesh.vertices[std::size_t(f[2])];
    const double longest2 = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
    // zero area up to rounding: |(b-a) x (c-a)| = 2 * area <= 1e-12 * longest edge^2
    if (!((b - a).cross(c - a).norm() > 1e-12 * longest2)) continue;
    kept.push_back(f);
  }
  mesh.faces = std::move(kept);

  std::vector<int> remap(mesh.vertices.size(), -1);
  std::vector<Eigen::Vector3d> vertices;
  vertices.reserve(mesh.vertices.size());
  for (Eigen::Vector3i& f : mesh.faces) {
    for (int c = 0; c < 3; ++c) {
      int& r = remap[std::size_t(f[c])];
      if (r < 0) {
        r = int(vertices.size());
        vertices.push_back(mesh.vertices[std::size_t(f[c])]);
      }
      f[c] = r;
    }
  }
  mesh.vertices = std::move(vertices);
}

}  // namespace

std::shared_ptr<const TriangleMesh> load_mesh(const std::string& path, const MeshLoadOptions& options) {
  if (!std::isfinite(options.scale) || options.scale <= 0.0) {
    std::ostringstream msg;
    msg << "scale must be a positive finite number (got " << options.scale << ")";
    fail(path, msg.str());
  }

  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path file(path);
  const fs::file_status status = fs::status(file, ec);
  if (!fs::exists(status)) fail(path, "file not found");
  if (!fs::is_regular_file(status)) fail(path, "unreadable: not a regular file");
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) fail(path, "unreadable: cannot open the file for reading");
  }
  if (fs::file_size(file, ec) == 0 && !ec) fail(path, "unreadable: file is empty");

  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });

  Assimp::Importer importer;
  if (ext.empty() || ext == ".") fail(path, "unsupported mesh format: the file name has no extension");
  if (!importer.IsExtensionSupported(ext.c_str())) fail(path, "unsupported mesh format '" + ext + "'");

  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  // Keep Collada files in their authored axes (robotics files are Z-up); units are still applied.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  // Import first, post-process second: a file with only points and lines would otherwise fail
  // inside SortByPType ("No meshes remaining") instead of being reported as having no faces.
  const aiScene* scene = importer.ReadFile(path, 0);
  if (!scene) import_failed(path, importer);
  // A file assimp cannot make sense of (e.g. a text file named .obj) gives a scene with no meshes.
  if (!scene->mRootNode || !has_polygon(*scene)) fail(path, "mesh has no faces");
  scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (!scene) import_failed(path, importer);
  if (scene->mNumMeshes == 0 || !scene->mRootNode) fail(path, "mesh has no faces");

  SceneCollector collector(path, *scene, options.scale);
  collector.collect(*scene->mRootNode, Eigen::Matrix4d::Identity());
  TriangleMesh mesh = collector.take();
  drop_degenerate(mesh);
  if (mesh.faces.empty()) fail(path, "mesh has no faces");
  mesh.source = path;
  return std::make_shared<const TriangleMesh>(std::move(mesh));
}

}  // namespace pliant::core

// tet_mesh.cpp — Kuhn 6-tet split of voxel cubes with shared nodes, and volume measures.
#include "pliant/sim_validator/tet_mesh.h"

#include <Eigen/Geometry>
#include <map>
#include <stdexcept>

namespace pliant::sim_validator {

namespace {
struct Less {
  bool operator()(const Eigen::Vector3i& a, const Eigen::Vector3i& b) const {
    if (a.x() != b.x()) return a.x() < b.x();
    if (a.y() != b.y()) return a.y() < b.y();
    return a.z() < b.z();
  }
};
}  // namespace

TetMesh tetrahedralize_voxels(const std::vector<Eigen::Vector3i>& lattice, double resolution) {
  if (!(resolution > 0.0)) throw std::invalid_argument("tetrahedralize_voxels: resolution must be > 0");
  TetMesh mesh;
  std::map<Eigen::Vector3i, int, Less> node_of;
  const auto node = [&](const Eigen::Vector3i& c) {
    auto it = node_of.find(c);
    if (it != node_of.end()) return it->second;
    const int id = int(mesh.nodes.size());
    mesh.nodes.push_back(c.cast<double>() * resolution);
    node_of.emplace(c, id);
    return id;
  };
  // The 6 monotone paths from corner 000 to 111, one per permutation of the axes.
  static const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (const Eigen::Vector3i& k : lattice) {
    for (const auto& p : perms) {
      Eigen::Vector3i c = k;
      std::array<int, 4> t{};
      t[0] = node(c);
      for (int s = 0; s < 3; ++s) {
        c[p[s]] += 1;
        t[std::size_t(s) + 1] = node(c);
      }
      // make orientation positive
      const Eigen::Vector3d a = mesh.nodes[std::size_t(t[1])] - mesh.nodes[std::size_t(t[0])];
      const Eigen::Vector3d b = mesh.nodes[std::size_t(t[2])] - mesh.nodes[std::size_t(t[0])];
      const Eigen::Vector3d d = mesh.nodes[std::size_t(t[3])] - mesh.nodes[std::size_t(t[0])];
      if (a.cross(b).dot(d) < 0) std::swap(t[1], t[2]);
      mesh.tets.push_back(t);
    }
  }
  return mesh;
}

double tet_volume(const TetMesh& mesh, std::size_t t, const std::vector<Eigen::Vector3d>& x) {
  const auto& q = mesh.tets[t];
  const Eigen::Vector3d a = x[std::size_t(q[1])] - x[std::size_t(q[0])];
  const Eigen::Vector3d b = x[std::size_t(q[2])] - x[std::size_t(q[0])];
  const Eigen::Vector3d c = x[std::size_t(q[3])] - x[std::size_t(q[0])];
  return a.cross(b).dot(c) / 6.0;
}

double total_volume(const TetMesh& mesh, const std::vector<Eigen::Vector3d>& x) {
  double v = 0.0;
  for (std::size_t t = 0; t < mesh.tets.size(); ++t) v += tet_volume(mesh, t, x);
  return v;
}

std::size_t count_inverted(const TetMesh& mesh, const std::vector<Eigen::Vector3d>& x) {
  std::size_t n = 0;
  for (std::size_t t = 0; t < mesh.tets.size(); ++t) n += tet_volume(mesh, t, x) <= 0.0 ? 1 : 0;
  return n;
}

}  // namespace pliant::sim_validator

// tearing.cpp — material failure in the FEM replay. A rigid robot pushed through a solid soft wall
// cannot be followed by a tetrahedral mesh that keeps its connectivity: the tets it squeezes invert and
// the ones at its edges stretch without bound, and the explicit solver then diverges. Real foam tears.
// After every step each intact tet's deformation gradient F = Ds·Dm⁻¹ is checked: a tet whose largest
// principal stretch (largest singular value of F) exceeds tear_stretch leaves the mesh. Compression is
// not a failure criterion: Bullet's Neo-Hookean force restores even inverted tets (a soft cube pressed
// into foam inverts ~100 tets and recovers fully), whereas a rigid body pushed through a wall stretches
// the ring of foam around it without bound, and that is where the explicit solver diverged. Bullet's Neo-Hookean force
// scales every per-tet term (force, damping, differential) by Tetra::m_element_measure, so setting it
// to 0 removes the tet from the elastic problem; its whole rest volume is counted as lost (torn). A node
// with no intact tet left is debris: it is given mass 0, which takes it out of Bullet's contact
// handling (contacts need a non-zero inverse mass) and freezes it. Only environment bodies tear: a soft
// robot squeezed through a rigid hole (wall_6dof) passes 2x stretch locally at the hole's edges and
// recovers, and the paper's soft robot is elastic.
#include <Eigen/Eigenvalues>
#include <cmath>

#include "scene.h"

namespace pliant::sim_validator::detail {

void Scene::tear() {
  const double smax2 = cfg_.tear_stretch * cfg_.tear_stretch;
  for (const auto& sp : bullet_.soft()) {
    if (sp->robot) continue;  // the robot is the user's device: its deformation stays elastic
    SoftBody& s = *sp;
    btSoftBody* b = s.body;
    for (std::size_t t = 0; t < s.mesh.tets.size(); ++t) {
      if (s.torn[t]) continue;
      const auto& q = s.mesh.tets[t];
      const Eigen::Vector3d x0 = ei(b->m_nodes[q[0]].m_x);
      Eigen::Matrix3d ds;
      for (int c = 0; c < 3; ++c) ds.col(c) = ei(b->m_nodes[q[c + 1]].m_x) - x0;
      const Eigen::Matrix3d f = ds * s.dm_inv[t];
      const Eigen::Matrix3d c = f.transpose() * f;  // right Cauchy-Green tensor: eigenvalues = stretch²
      if (!(c.trace() > smax2)) continue;           // cheap bound first: λ_max² ≤ trace (NaN: divergence guard)
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
      es.computeDirect(c, Eigen::EigenvaluesOnly);
      if (es.eigenvalues()(2) <= smax2) continue;
      s.torn[t] = 1;
      ++s.torn_tets;
      s.torn_volume += s.rest_volume[t];
      b->m_tetras[int(t)].m_element_measure = 0;
      for (int n : q)
        if (--s.alive_tets[std::size_t(n)] == 0 && b->m_nodes[n].m_im > 0 && !b->m_nodes[n].m_battach) {
          b->setMass(n, 0);
          b->m_nodes[n].m_v.setZero();
        }
    }
  }
}

}  // namespace pliant::sim_validator::detail

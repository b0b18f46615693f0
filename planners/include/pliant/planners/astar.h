// astar.h — `astar`: the p-weighted A* of the paper's Algorithm 1 over 3-D translation.
//
// Reference: "A Representation Of Deformable Objects For Motion Planning With No
// Physical Simulation", §III-C, Algorithm 1. Node value
//     f(s) = (1 − p)·(g(s) + h(s)) + p·DEFORM(s),
// g = path length in voxel steps (1, √2, √3), h = Euclidean distance to the goal in voxel steps,
// DEFORM = sum of the Eq. 1 costs of the states along the path (start included). The robot keeps
// the start orientation and moves on the grid lattice through the start position (26- or
// 6-connected). Because (1 − p)·h is a consistent heuristic for the edge cost
// (1 − p)·step + p·cost(next), the search returns the exact optimum of
// (1 − p)·length + p·deformation over lattice paths (tested against exhaustive Dijkstra).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "pliant/core/planner.h"

namespace pliant::planners {

/// @brief Eq. 1 cost of every lattice state of one world and orientation (NaN = infeasible),
/// computed lazily or all at once, shared read-only between planner runs (e.g. a p sweep).
class LatticeCosts {
 public:
  LatticeCosts(const core::World& world, const core::Pose& start);
  /// @brief Evaluate every state now, on `threads` threads.
  void fill_all(unsigned threads);
  bool complete() const { return complete_; }
  const core::GridSpec& lattice() const { return lattice_; }
  Eigen::Vector3i start_node() const { return start_node_; }
  /// @brief World pose of lattice node ijk (start orientation).
  core::Pose pose(const Eigen::Vector3i& ijk) const;
  /// @brief Cost of node (computed on first use when not complete).
  float cost(std::size_t node, std::size_t* evaluated);

 private:
  const core::World* world_;
  core::Pose start_;
  core::GridSpec lattice_;
  Eigen::Vector3i start_node_;
  std::vector<float> cost_;
  std::vector<std::uint8_t> known_;
  bool complete_ = false;
};

/// @brief Algorithm 1. Parameters: p, connectivity, swept_moves, max_expansions.
/// With swept_moves (default), a diagonal move is taken only when every lattice state it sweeps past
/// (the other corners of its unit box) is feasible and costs no more than its end state: the robot's
/// voxels then never cut across the corner of an occupied voxel on a move the path charges nothing
/// for (docs/planners.md, docs/protocol.md "Contact convention").
class AStarPlanner : public core::Planner {
 public:
  AStarPlanner();
  core::PlanResult solve(const core::PlanRequest& request) override;
  /// @brief Use precomputed state costs (must belong to the request's world and start).
  void set_lattice_costs(std::shared_ptr<LatticeCosts> costs) { shared_ = std::move(costs); }

 private:
  double p_ = 0.5;
  long long connectivity_ = 26;
  long long swept_moves_ = 1;
  long long max_expansions_ = 0;
  std::shared_ptr<LatticeCosts> shared_;
};

}  // namespace pliant::planners

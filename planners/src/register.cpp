// register.cpp — the built-in planner table.
#include "pliant/planners/register.h"

#include <mutex>

#include "pliant/planners/astar.h"
#include "pliant/planners/direct.h"
#include "pliant/planners/sampling.h"

namespace pliant::planners {

void register_builtin_planners() {
  static std::once_flag once;
  std::call_once(once, [] {
    core::register_planner({"astar",
                            "p-weighted A* over 3-D translation (Algorithm 1): optimum of (1-p)*length + p*deformation",
                            [] { return std::make_unique<AStarPlanner>(); }});
    core::register_planner({"trrt", "T-RRT with nFailMax (Jaillet, Cortes, Simeon 2010), 6-DOF over SE(3)",
                            [] { return make_sampling_planner("trrt"); }});
    core::register_planner({"gradient_trrt", "GradienT-RRT (Berenson, Simeon, Srinivasa 2011) on the Eq. 2 gradient",
                            [] { return make_sampling_planner("gradient_trrt"); }});
    core::register_planner({"ompl_trrt", "OMPL 1.5's geometric::TRRT on the same cost space (benchmark peer)",
                            [] { return make_sampling_planner("ompl_trrt"); }});
    core::register_planner({"direct", "straight SE(3) segment from start to goal, every sample checked",
                            [] { return std::make_unique<DirectPlanner>(); }});
  });
}

}  // namespace pliant::planners

// main.cpp — downstream use of an installed pliant: load a scenario, plan by name, print the cost.
#include <pliant/core/planner.h>
#include <pliant/core/trajectory.h>
#include <pliant/planners/register.h>

#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  pliant::planners::register_builtin_planners();
  auto world = pliant::core::build_world(pliant::core::load_scenario(argv[1]));
  auto planner = pliant::core::create_planner("direct");
  pliant::core::PlanRequest req;
  req.world = world.get();
  req.start = world->config.start;
  req.goal = world->config.goal;
  const auto res = planner->solve(req);
  const auto totals = pliant::core::compute_totals(res.waypoints, world->robot.radius());
  std::printf("status=%s deformation=%g\n", pliant::core::to_string(res.status), totals.deformation);
  return res.status == pliant::core::PlanStatus::Solved ? 0 : 1;
}

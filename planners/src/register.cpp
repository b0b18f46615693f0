// register.cpp — the built-in planner table.
#include "pliant/planners/register.h"

#include "pliant/planners/direct.h"

#include <mutex>

namespace pliant::planners {

void register_builtin_planners() {
  static std::once_flag once;
  std::call_once(once, [] {
    core::register_planner({"direct", "straight SE(3) segment from start to goal, every sample checked",
                            [] { return std::make_unique<DirectPlanner>(); }});
  });
}

}  // namespace pliant::planners

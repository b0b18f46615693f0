// register.h — adds pliant's built-in planners to the core registry.
#pragma once

namespace pliant::planners {

/// @brief Register every built-in planner (idempotent). Call once before create_planner().
void register_builtin_planners();

}  // namespace pliant::planners

# pliant::planners — planner implementations registered by name in pliant::core's registry.
pliant_add_library(pliant_planners planners)
target_link_libraries(pliant_planners PUBLIC pliant::core)

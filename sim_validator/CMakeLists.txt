# pliant::sim_validator — the Bullet validation side (issue 5). Today: tetrahedral meshes of the
# planner's voxels and their volume measures, which the Bullet replay builds on. Bullet is linked
# only here once the server lands.
pliant_add_library(pliant_sim_validator sim_validator)
target_link_libraries(pliant_sim_validator PUBLIC Eigen3::Eigen)

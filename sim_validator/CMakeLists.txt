# pliant::sim_validator — the Bullet validation side (issue 5): tetrahedral meshes of the planner's
# voxels, volume measures and the Bullet replay (src/). Bullet is linked only here, privately, in
# double precision (bullet-float64); no Bullet header is public. The gRPC service lives in proto/
# (generated code), client/ (pliant::validator_client) and tools/ (the pliant-validator program).
pliant_add_library(pliant_sim_validator sim_validator)
target_link_libraries(pliant_sim_validator PUBLIC pliant::core Eigen3::Eigen
  PRIVATE ${BULLET64_LINK_LIBRARIES} nlohmann_json::nlohmann_json)
target_include_directories(pliant_sim_validator SYSTEM PRIVATE ${BULLET64_INCLUDE_DIRS})
target_compile_options(pliant_sim_validator PRIVATE ${BULLET64_CFLAGS_OTHER})
# Bullet's own templates (btSoftBody::TetraScratch) trip -Wmaybe-uninitialized when instantiated here.
set_source_files_properties(src/replay.cpp src/bullet_world.cpp src/scene_build.cpp src/scene_step.cpp
  src/tearing.cpp src/measures.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
add_subdirectory(proto)
add_subdirectory(client)
add_subdirectory(tools)
# Replays in one process are identical only if Bullet's soft-soft contact shuffle uses the seed that
# bullet_world.cpp resets (see the comment there): export that inline function from every executable so the
# library binds to our copy.
target_link_options(pliant_sim_validator INTERFACE "LINKER:--export-dynamic-symbol=_ZN10btSoftBody19applyRepulsionForceEdb")

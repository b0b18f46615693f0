# pliant::sim_validator — the Bullet validation side (issue 5). Today: tetrahedral meshes of the
# planner's voxels and their volume measures, which the Bullet replay builds on. Bullet is linked
# only here once the server lands.
file(GLOB PLIANT_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(pliant_sim_validator ${PLIANT_SIM_SOURCES})
add_library(pliant::sim_validator ALIAS pliant_sim_validator)
set_target_properties(pliant_sim_validator PROPERTIES EXPORT_NAME sim_validator OUTPUT_NAME pliant_sim_validator)
target_include_directories(pliant_sim_validator PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_options(pliant_sim_validator PRIVATE ${PLIANT_WARNINGS})
target_link_libraries(pliant_sim_validator PUBLIC Eigen3::Eigen)
install(TARGETS pliant_sim_validator EXPORT pliantTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

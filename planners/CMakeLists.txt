# pliant::planners — planner implementations registered by name in pliant::core's registry.
file(GLOB PLIANT_PLANNER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(pliant_planners ${PLIANT_PLANNER_SOURCES})
add_library(pliant::planners ALIAS pliant_planners)
set_target_properties(pliant_planners PROPERTIES EXPORT_NAME planners OUTPUT_NAME pliant_planners)
target_include_directories(pliant_planners PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_options(pliant_planners PRIVATE ${PLIANT_WARNINGS})
target_link_libraries(pliant_planners PUBLIC pliant::core)
install(TARGETS pliant_planners EXPORT pliantTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

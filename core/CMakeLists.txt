# pliant::core — representation (grid, materials, robot points), Eq. 1 cost, SDF, meshes,
# scenarios, trajectory I/O and the planner registry. Depends on nothing else of ours.
file(GLOB PLIANT_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM PLIANT_CORE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/cost_kernel_avx2.cpp)
add_library(pliant_core ${PLIANT_CORE_SOURCES} src/cost_kernel_avx2.cpp)
add_library(pliant::core ALIAS pliant_core)
set_target_properties(pliant_core PROPERTIES EXPORT_NAME core OUTPUT_NAME pliant_core)
# The AVX2 kernel is compiled for AVX2+FMA and only called after a runtime CPU check; it includes
# no Eigen or FCL headers, so the ABI of the rest of the library is unaffected.
set_source_files_properties(src/cost_kernel_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma;-ffp-contract=off")
set_source_files_properties(src/cost_kernel.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
target_include_directories(pliant_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_options(pliant_core PRIVATE ${PLIANT_WARNINGS})
target_link_libraries(pliant_core
  PUBLIC Eigen3::Eigen Threads::Threads
  PRIVATE fcl assimp::assimp yaml-cpp nlohmann_json::nlohmann_json fmt::fmt spdlog::spdlog ZLIB::ZLIB)
target_compile_definitions(pliant_core PRIVATE PLIANT_VERSION="${PROJECT_VERSION}")
install(TARGETS pliant_core EXPORT pliantTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

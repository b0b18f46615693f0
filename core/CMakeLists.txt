# pliant::core — representation (grid, materials, robot points), Eq. 1 cost, SDF, meshes,
# scenarios, trajectory I/O and the planner registry. Depends on nothing else of ours.
pliant_add_library(pliant_core core)
# The AVX2 kernel is compiled for AVX2+FMA and only called after a runtime CPU check; it includes
# no Eigen or FCL headers, so the ABI of the rest of the library is unaffected. No FP contraction
# anywhere in the kernels, so the scalar and AVX2 paths give bit-identical sums.
set_source_files_properties(src/cost_kernel_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma;-ffp-contract=off")
set_source_files_properties(src/cost_kernel.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
target_link_libraries(pliant_core
  PUBLIC Eigen3::Eigen Threads::Threads
  PRIVATE fcl assimp::assimp yaml-cpp nlohmann_json::nlohmann_json ZLIB::ZLIB)
target_compile_definitions(pliant_core PRIVATE PLIANT_VERSION="${PROJECT_VERSION}")

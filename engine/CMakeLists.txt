# mudcrack_engine: the simulation library (no gRPC, no SQLite). Sources are every .cpp under src/.
file(GLOB_RECURSE MUDCRACK_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(mudcrack_engine STATIC ${MUDCRACK_ENGINE_SOURCES})
target_include_directories(mudcrack_engine
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(mudcrack_engine
  PUBLIC Eigen3::Eigen mudcrack_options
  PRIVATE OpenMP::OpenMP_CXX hdf5::hdf5 hdf5::hdf5_cpp PNG::PNG nlohmann_json::nlohmann_json Threads::Threads
          NLopt::nlopt)
target_compile_definitions(mudcrack_engine PRIVATE H5_USE_110_API)
# engine internals are visible to the tests (they mirror engine/src/)
add_library(mudcrack_engine_internal INTERFACE)
target_include_directories(mudcrack_engine_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(mudcrack_engine_internal INTERFACE mudcrack_engine OpenMP::OpenMP_CXX)
# the paper's bond law's batched kernel is compiled for AVX2 and the baseline, picked at load time
# (target_clones): without contraction into FMA both give the same bits; without errno (which a square
# root of a distance never sets) the lanes' four roots are one vector instruction. The default kernel's
# bond kinematics (bond_batch.cpp) are built the same way.
set_source_files_properties(src/contact/cohesive_frictional_lanes.cpp src/step/bond_batch.cpp
  PROPERTIES COMPILE_OPTIONS "-ffp-contract=off;-fno-math-errno")

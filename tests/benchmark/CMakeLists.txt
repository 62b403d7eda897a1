# mudcrack_bench: throughput of the bonded DEM step (particle-steps/s, bond-steps/s) in an elastic and a
# damage load case, memory per particle, and the box's memory bandwidth (a STREAM triad) with the bound it
# sets, on the peers' packings (../shared/peers/pack{20k,60k}.spheres). Plain executable: see
# mudcrack_bench.cpp for the options; results per machine in results-<machine>.csv.
add_executable(mudcrack_bench mudcrack_bench.cpp)
target_link_libraries(mudcrack_bench PRIVATE mudcrack_engine_internal mudcrack_options)
set_target_properties(mudcrack_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

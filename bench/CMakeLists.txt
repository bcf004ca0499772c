# Benchmark programs (issue 4). Not part of the test suite: run them by hand or through the
# scripts in this folder (docs/benchmarks.md).
add_executable(dem_phases dem_phases.cpp)
target_link_libraries(dem_phases PRIVATE magpile_particles magpile_core magpile_warnings)
add_executable(mts_accuracy mts_accuracy.cpp)
target_link_libraries(mts_accuracy PRIVATE magpile_particles magpile_core magpile_warnings)

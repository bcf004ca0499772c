# Benchmark programs. Not part of the test suite: run them by hand or through the
# scripts in this folder (docs/benchmarks.md).
add_executable(dem_phases dem_phases.cpp)
target_link_libraries(dem_phases PRIVATE magpile_particles magpile_core magpile_warnings)
add_executable(dipole_sum_bench dipole_sum_bench.cpp)
target_link_libraries(dipole_sum_bench PRIVATE magpile_particles magpile_core magpile_warnings)
add_executable(mts_accuracy mts_accuracy.cpp)
target_link_libraries(mts_accuracy PRIVATE magpile_particles magpile_core magpile_warnings)
add_executable(thread_probe thread_probe.cpp)
target_link_libraries(thread_probe PRIVATE OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json magpile_warnings)
# CI runs the programs in a tiny mode (they build and run; timings are not tested).
add_test(NAME bench_tiny COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tiny.sh ${PROJECT_BINARY_DIR})
set_tests_properties(bench_tiny PROPERTIES TIMEOUT 300)

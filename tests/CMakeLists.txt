# One Catch2 executable per source folder's tests (tests/test_*.cpp), discovered into CTest.
include(Catch)
file(GLOB MAGPILE_TEST_SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(magpile_tests catch_main.cpp ${MAGPILE_TEST_SRC})
target_link_libraries(magpile_tests PRIVATE magpile_core ${MAGPILE_LIBS} Catch2::Catch2 magpile_warnings)
target_compile_definitions(magpile_tests PRIVATE MAGPILE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MAGPILE_BINARY="$<TARGET_FILE:magpile>")
add_dependencies(magpile_tests magpile)
catch_discover_tests(magpile_tests PROPERTIES TIMEOUT 600)
# A ';' in a test case's name is a CMake list separator: catch_discover_tests then registers the pieces,
# whose filters match nothing, and they "pass" without running. No test name may hold one.
add_test(NAME test_names_without_semicolons COMMAND bash -c "! grep -n 'TEST_CASE(\"[^\"]*;' ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")

# CLI behaviour (exit codes, JSON) is tested by a shell script against the built binary.
add_test(NAME cli_contract COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_contract.sh $<TARGET_FILE:magpile>)
add_test(NAME continuum_mpi2 COMMAND mpirun --allow-run-as-root --oversubscribe -n 2 $<TARGET_FILE:magpile_tests> "[mpi]")

# The quick paired study (fast mode) end to end, with the regression test of decay lengths.
add_test(NAME study_quick_paired_fast COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/study_quick_paired.sh
  $<TARGET_FILE:magpile> ${PROJECT_SOURCE_DIR})
set_tests_properties(study_quick_paired_fast PROPERTIES TIMEOUT 900 PROCESSORS 2)

# The 3D pile through the study runner, with the regression test of its angles.
add_test(NAME study_3d_fast COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/study_3d_fast.sh $<TARGET_FILE:magpile> ${PROJECT_SOURCE_DIR})
set_tests_properties(study_3d_fast PROPERTIES TIMEOUT 600 PROCESSORS 2)

# Realisation ensembles end to end, and the regression check of angles and decay lengths against the stored
# fast references (tests/reference/ledger-fast).
add_test(NAME study_fig4_5_fast COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/study_fig4_5_fast.sh $<TARGET_FILE:magpile> ${PROJECT_SOURCE_DIR})
set_tests_properties(study_fig4_5_fast PROPERTIES TIMEOUT 600 PROCESSORS 2)

# The main job's study (fig4_5_quick) in fast mode: points continue the shipped piles, the campaign beside.
add_test(NAME study_fig4_5_quick_fast COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/study_fig4_5_quick_fast.sh $<TARGET_FILE:magpile> ${PROJECT_SOURCE_DIR})
set_tests_properties(study_fig4_5_quick_fast PROPERTIES TIMEOUT 600 PROCESSORS 2 ENVIRONMENT MAGPILE_PYTHON=${MAGPILE_PYTHON})

# Studies drawn as profiles ([plot] script): fig4_10_12 and fig4_13 in fast mode, their figures and mean profiles.
add_test(NAME study_profiles_fast COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/study_profiles_fast.sh $<TARGET_FILE:magpile> ${PROJECT_SOURCE_DIR})
set_tests_properties(study_profiles_fast PROPERTIES TIMEOUT 300 PROCESSORS 2 ENVIRONMENT MAGPILE_PYTHON=${MAGPILE_PYTHON})

# study run --plan: writes nothing, says what is left, estimates it from the ledger.
add_test(NAME study_plan COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/study_plan.sh $<TARGET_FILE:magpile> ${PROJECT_SOURCE_DIR})
set_tests_properties(study_plan PROPERTIES TIMEOUT 300 PROCESSORS 2 ENVIRONMENT MAGPILE_PYTHON=${MAGPILE_PYTHON})

# docs/results.md is what the ledger generates (no result number typed by hand).
add_test(NAME results_docs_generated COMMAND $<TARGET_FILE:magpile> results docs --check --template docs/results.md.in
  --ledger results --studies studies WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# The continuum's prediction from the ledger: report, JSON, figure, no overwriting.
add_test(NAME results_predict_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/results_predict_cli.sh $<TARGET_FILE:magpile> ${PROJECT_SOURCE_DIR})
set_tests_properties(results_predict_cli PROPERTIES TIMEOUT 120 ENVIRONMENT MAGPILE_PYTHON=${MAGPILE_PYTHON})

# The study runner under signals and a second runner on the same folder.
add_test(NAME study_signals COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/study_signals.sh $<TARGET_FILE:magpile>)
set_tests_properties(study_signals PROPERTIES TIMEOUT 300 PROCESSORS 2)

# Bad input across the commands (exit 2, the field named, the folder left as it was), and what runs
# leave behind when a write fails, a signal comes or two runs share an output.
add_test(NAME bad_input_matrix COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_input_matrix.sh $<TARGET_FILE:magpile>)
set_tests_properties(bad_input_matrix PROPERTIES TIMEOUT 300)
add_test(NAME run_contract COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_contract.sh $<TARGET_FILE:magpile>)
set_tests_properties(run_contract PROPERTIES TIMEOUT 300)

# The installed tree: a project outside magpile built with find_package(magpile), the installed CLI's study files.
add_test(NAME install_consumer COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer.sh ${PROJECT_BINARY_DIR}
  ${PROJECT_SOURCE_DIR} ${CMAKE_COMMAND} ${MAGPILE_PYTHON})
set_tests_properties(install_consumer PROPERTIES TIMEOUT 300 PROCESSORS 2)

# The Python HDF5 reader (python/magpile_reader) on small files of each kind, and a plot script drawing through it.
add_test(NAME python_reader COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python_reader.sh $<TARGET_FILE:magpile>
  ${MAGPILE_PYTHON} ${PROJECT_SOURCE_DIR})
set_tests_properties(python_reader PROPERTIES TIMEOUT 300)

# A study under mpirun: one summary on stdout (rank 0), the runs shared between the ranks.
add_test(NAME study_mpi2 COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/study_mpi.sh $<TARGET_FILE:magpile> ${PROJECT_SOURCE_DIR})
set_tests_properties(study_mpi2 PROPERTIES TIMEOUT 300 PROCESSORS 2)

# `cmake --install build --prefix P`: the CLI (P/bin/magpile), the study files and plot scripts
# (P/share/magpile/studies), the results ledger (P/share/magpile/results), the HDF5 reader for Python (P/share/magpile/python/magpile_reader), and the
# libraries with their headers (P/lib, P/include/magpile/<folder>/*.hpp) as the CMake package `magpile`:
# find_package(magpile CONFIG REQUIRED) gives the imported targets magpile::core, magpile::particles,
# magpile::continuum, magpile::slipmodel, magpile::coupling and magpile::studies.
include(CMakePackageConfigHelpers)

set(MAGPILE_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/magpile)
set(MAGPILE_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/magpile)

# The binary keeps the run path of libraries outside the system folders (PETSc's, for one).
set_target_properties(magpile PROPERTIES INSTALL_RPATH_USE_LINK_PATH TRUE)
install(TARGETS magpile RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# with the grown piles the main job continues (studies/piles/*.h5), and the results ledger beside them, from
# which a quick study reads its campaign's values
install(DIRECTORY studies/ DESTINATION ${MAGPILE_INSTALL_DATADIR}/studies
        FILES_MATCHING PATTERN "*.toml" PATTERN "*.py" PATTERN "*.h5")
install(DIRECTORY results/ DESTINATION ${MAGPILE_INSTALL_DATADIR}/results FILES_MATCHING PATTERN "*.json")
install(DIRECTORY python/magpile_reader DESTINATION ${MAGPILE_INSTALL_DATADIR}/python
        PATTERN "__pycache__" EXCLUDE)

set(_magpile_libs magpile_core ${MAGPILE_LIBS})
foreach(lib ${_magpile_libs})
  string(REGEX REPLACE "^magpile_" "" _folder ${lib})
  set_target_properties(${lib} PROPERTIES EXPORT_NAME ${_folder})
  add_library(magpile::${_folder} ALIAS ${lib})
  install(DIRECTORY ${_folder}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/magpile/${_folder} FILES_MATCHING PATTERN "*.hpp")
endforeach()
install(TARGETS ${_magpile_libs} EXPORT magpileTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT magpileTargets NAMESPACE magpile:: DESTINATION ${MAGPILE_INSTALL_CMAKEDIR})

configure_package_config_file(cmake/magpileConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/magpileConfig.cmake
                              INSTALL_DESTINATION ${MAGPILE_INSTALL_CMAKEDIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/magpileConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/magpileConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/magpileConfigVersion.cmake
        DESTINATION ${MAGPILE_INSTALL_CMAKEDIR})

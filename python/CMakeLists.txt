# The Python package `dqlcs` (docs/python.md): the compiled module dqlcs._dqlcs (pybind11) and the
# package's Python files, laid out in the build tree as an importable package:
#   PYTHONPATH=build/release/python /usr/bin/python3 -c "import dqlcs"
# and installed by `cmake --install` where Debian's python3 finds it.
set(PYBIND11_FINDPYTHON ON)
set(Python_EXECUTABLE ${DQLCS_PYTHON})
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 REQUIRED CONFIG)

set(DQLCS_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/dqlcs)
# NO_EXTRAS: no link-time optimisation (GCC 12's LTO warns inside std::string; the build is
# slower and the numbers must be the tool's anyway) and no stripping.
pybind11_add_module(dqlcs_python MODULE NO_EXTRAS src/module.cpp src/vector.cpp src/measure.cpp)
set_target_properties(dqlcs_python PROPERTIES OUTPUT_NAME _dqlcs LIBRARY_OUTPUT_DIRECTORY ${DQLCS_PYTHON_PACKAGE_DIR}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(dqlcs_python PRIVATE dqlcs::app dqlcs_warnings dqlcs_determinism dqlcs_codegen)

# The package's Python files, copied beside the module whenever they change.
set(DQLCS_PYTHON_FILES __init__.py env.py group.py results.py spaces.py picture.py vector.py)
set(copied)
foreach(f ${DQLCS_PYTHON_FILES})
  add_custom_command(OUTPUT ${DQLCS_PYTHON_PACKAGE_DIR}/${f}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/dqlcs/${f} ${DQLCS_PYTHON_PACKAGE_DIR}/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dqlcs/${f})
  list(APPEND copied ${DQLCS_PYTHON_PACKAGE_DIR}/${f})
endforeach()
# _paths.py: where the shipped scenarios are, relative to the package, in the build tree (the
# link <build>/share/dqlcs/scenarios) and under the prefix (share/dqlcs/scenarios).
file(RELATIVE_PATH DQLCS_SCENARIOS_RELATIVE ${DQLCS_PYTHON_PACKAGE_DIR} ${PROJECT_BINARY_DIR}/share/dqlcs/scenarios)
configure_file(dqlcs/_paths.py.in ${DQLCS_PYTHON_PACKAGE_DIR}/_paths.py @ONLY)
add_custom_target(dqlcs_python_files ALL DEPENDS ${copied})
add_dependencies(dqlcs_python dqlcs_python_files)

# Where Debian's python3 finds a package installed under the prefix (/usr/local by default).
set(DQLCS_PYTHON_INSTALL_DIR lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages
  CACHE STRING "Where cmake --install puts the dqlcs Python package, under the prefix")
install(TARGETS dqlcs_python LIBRARY DESTINATION ${DQLCS_PYTHON_INSTALL_DIR}/dqlcs)
list(TRANSFORM DQLCS_PYTHON_FILES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/dqlcs/)
install(FILES ${DQLCS_PYTHON_FILES} DESTINATION ${DQLCS_PYTHON_INSTALL_DIR}/dqlcs)
file(RELATIVE_PATH DQLCS_SCENARIOS_RELATIVE ${CMAKE_INSTALL_PREFIX}/${DQLCS_PYTHON_INSTALL_DIR}/dqlcs
  ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/dqlcs/scenarios)
configure_file(dqlcs/_paths.py.in ${CMAKE_CURRENT_BINARY_DIR}/install/_paths.py @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/install/_paths.py DESTINATION ${DQLCS_PYTHON_INSTALL_DIR}/dqlcs)

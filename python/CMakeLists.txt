# The Python module `arplace` (docs/python.md, docs/design.md §11): a package directory
# build/python/arplace/ with the pybind11 extension `_arplace` and the pure-Python files of
# python/arplace/ (the package's __init__.py, its type stubs and py.typed), so that
# PYTHONPATH=build/python /usr/bin/python3 -c "import arplace" works after `make`.
#
# The interpreter is Debian's /usr/bin/python3 (python3-dev, python3-numpy, pybind11-dev): the
# python3 first on PATH may be another one without headers (pyenv).
set(ARPLACE_PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter the module is built for")
set(Python_EXECUTABLE ${ARPLACE_PYTHON_EXECUTABLE})
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG REQUIRED)

set(ARPLACE_PYTHON_DIR ${PROJECT_BINARY_DIR}/python/arplace)
pybind11_add_module(arplace_python MODULE NO_EXTRAS arplace_module.cpp)
set_target_properties(arplace_python PROPERTIES OUTPUT_NAME _arplace LIBRARY_OUTPUT_DIRECTORY ${ARPLACE_PYTHON_DIR})
target_link_libraries(arplace_python PRIVATE arplace::arplace arplace::io arplace::learn arplace::sim arplace::eval)
arplace_target_flags(arplace_python)

# The package's Python files, copied whenever they change.
set(ARPLACE_PYTHON_FILES __init__.py __init__.pyi py.typed)
set(copied)
foreach(f IN LISTS ARPLACE_PYTHON_FILES)
  add_custom_command(OUTPUT ${ARPLACE_PYTHON_DIR}/${f}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/arplace/${f} ${ARPLACE_PYTHON_DIR}/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/arplace/${f})
  list(APPEND copied ${ARPLACE_PYTHON_DIR}/${f})
endforeach()
add_custom_target(arplace_python_files ALL DEPENDS ${copied})
add_dependencies(arplace_python arplace_python_files)

# cmake --install: <prefix>/lib/python3/dist-packages/arplace (Debian's layout for python3 packages).
set(ARPLACE_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING "Where cmake --install puts the package")
install(TARGETS arplace_python LIBRARY DESTINATION ${ARPLACE_PYTHON_INSTALL_DIR}/arplace)
foreach(f IN LISTS ARPLACE_PYTHON_FILES)
  install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/arplace/${f} DESTINATION ${ARPLACE_PYTHON_INSTALL_DIR}/arplace)
endforeach()

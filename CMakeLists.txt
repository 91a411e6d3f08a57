cmake_minimum_required(VERSION 3.22)
project(arplace VERSION 0.1.0 DESCRIPTION "Action-Related Places for mobile manipulation" LANGUAGES CXX)

option(ARPLACE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ARPLACE_BUILD_BENCH "Build the Google Benchmark suite" ON)
option(ARPLACE_BUILD_APPS "Build the arplace program" ON)
option(ARPLACE_BUILD_PYTHON "Build the Python module arplace (pybind11, python/)" ON)
option(ARPLACE_BUILD_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(ARPLACE_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ARPLACE_FUZZ_COVERAGE "Instrument the library for libFuzzer's coverage (clang; with ARPLACE_BUILD_FUZZ)" OFF)
option(ARPLACE_UNITY_BUILD "Compile each target in a few large translation units (faster full builds)" OFF)
set(ARPLACE_UNITY_BUILD_BATCH 8 CACHE STRING "Source files per translation unit of a unity build")
# Which tests the suite builds: all of them, only those that must run uninstrumented (the KDL-based
# kinematics, the allocation counter; tests/CMakeLists.txt says why), or all but those.
set(ARPLACE_TESTS all CACHE STRING "all | uninstrumented | instrumented")
set_property(CACHE ARPLACE_TESTS PROPERTY STRINGS all uninstrumented instrumented)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(cmake/ArplaceModules.cmake)
# The Python module is a shared object that links the static module libraries.
if(ARPLACE_BUILD_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

find_package(Eigen3 3.3 REQUIRED CONFIG)
find_package(Threads REQUIRED)

# ---------------------------------------------------------------------------
# The module layers (src/layers.txt): one library per module, linking only the modules below it.
arplace_read_layers(${PROJECT_SOURCE_DIR}/src/layers.txt)

# Core: Eigen and the standard library only, no I/O.
arplace_add_module(base)
target_link_libraries(arplace_base PUBLIC Eigen3::Eigen Threads::Threads)
foreach(m geometry grid gsm robot experience place utility pipeline)
  arplace_add_module(${m})
endforeach()
# arplace::arplace: the whole core in one name.
add_library(arplace INTERFACE)
add_library(arplace::arplace ALIAS arplace)
foreach(m base geometry grid gsm robot experience place utility pipeline)
  target_link_libraries(arplace INTERFACE arplace_${m})
endforeach()
set_property(GLOBAL APPEND PROPERTY ARPLACE_COMPONENT_core_TARGETS arplace)

# Adapters. io: the files (YAML scenes, catalogs, robot files; JSON models, grids and results; the
# SQLite/CSV experience store; map_server maps, their PNG images through libpng). Its strict YAML reader is public (sim and eval parse their configs
# with it), so yaml-cpp is part of its interface.
find_package(nlohmann_json 3.10 REQUIRED CONFIG)
find_package(yaml-cpp REQUIRED CONFIG)
find_package(SQLite3 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PNG REQUIRED)
# urdfdom (URDF robot descriptions, docs/design.md §9) has a CMake config without imported
# targets: its libraries and include directories.
find_package(urdfdom CONFIG REQUIRED)
arplace_add_module(io)
target_link_libraries(arplace_io PUBLIC yaml-cpp PRIVATE nlohmann_json::nlohmann_json SQLite::SQLite3 ZLIB::ZLIB PNG::PNG
                      ${urdfdom_LIBRARIES})
target_include_directories(arplace_io PRIVATE ${urdfdom_INCLUDE_DIRS})

# render: pictures (Cairo PNG).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
arplace_add_module(render)
target_link_libraries(arplace_render PRIVATE PkgConfig::CAIRO)

# sim (dissertation 3.2): MuJoCo physics, Orocos KDL kinematics for the capability map, gathering.
find_package(mujoco CONFIG REQUIRED)
find_package(orocos_kdl CONFIG REQUIRED)
arplace_add_module(sim)
target_include_directories(arplace_sim PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(arplace_sim PRIVATE mujoco::mujoco ${orocos_kdl_LIBRARIES} nlohmann_json::nlohmann_json)

# learn (dissertation 3.3-3.4): SVMs by libsvm, which has no CMake config on Debian.
find_path(LIBSVM_INCLUDE_DIR svm.h PATH_SUFFIXES libsvm REQUIRED)
find_library(LIBSVM_LIBRARY svm REQUIRED)
add_library(arplace_libsvm INTERFACE)
target_include_directories(arplace_libsvm INTERFACE ${LIBSVM_INCLUDE_DIR})
target_link_libraries(arplace_libsvm INTERFACE ${LIBSVM_LIBRARY})
arplace_add_module(learn)
target_link_libraries(arplace_learn PRIVATE arplace_libsvm)
set_property(GLOBAL APPEND PROPERTY ARPLACE_COMPONENT_learn_TARGETS arplace_libsvm)

# eval (dissertation 4.5, 6.3.6, 5.6.3, 3.5): strategy comparisons executed in the simulator.
arplace_add_module(eval)
target_link_libraries(arplace_eval PRIVATE nlohmann_json::nlohmann_json)

# ---------------------------------------------------------------------------
# Not installed: test support (synthetic models, analytic worlds), the fixtures of the benchmarks
# and the demo, the program, the benchmarks, the tests.
add_subdirectory(tests/support)
add_subdirectory(fixtures)
if(ARPLACE_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(ARPLACE_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(ARPLACE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ARPLACE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(ARPLACE_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# ---------------------------------------------------------------------------
# Install and CMake package, one export set per component:
#   find_package(arplace COMPONENTS core) -> arplace::arplace (and arplace::base ... ::pipeline), Eigen only;
#   io, render, sim, learn, eval -> arplace::io, ... with what they need (and the components below them).
install(DIRECTORY include/arplace DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(ARPLACE_COMPONENTS core io render sim learn eval)
foreach(c IN LISTS ARPLACE_COMPONENTS)
  get_property(targets GLOBAL PROPERTY ARPLACE_COMPONENT_${c}_TARGETS)
  install(TARGETS ${targets} EXPORT arplace_${c}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(EXPORT arplace_${c} NAMESPACE arplace:: FILE arplace_${c}_targets.cmake
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/arplace)
endforeach()
configure_package_config_file(cmake/arplaceConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/arplaceConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/arplace)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/arplaceConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/arplaceConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/arplaceConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/arplace)
install(DIRECTORY models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/arplace/models)

cmake_minimum_required(VERSION 3.22)
project(arplace VERSION 0.1.0 DESCRIPTION "Action-Related Places for mobile manipulation" LANGUAGES CXX)

option(ARPLACE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ARPLACE_BUILD_BENCH "Build the Google Benchmark suite" ON)
option(ARPLACE_BUILD_APPS "Build the arplace program" ON)
option(ARPLACE_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(ARPLACE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(cmake/ArplaceWarnings.cmake)

find_package(Eigen3 3.3 REQUIRED CONFIG)
find_package(nlohmann_json 3.10 REQUIRED CONFIG)
find_package(yaml-cpp REQUIRED CONFIG)
find_package(SQLite3 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

# ---------------------------------------------------------------------------
# Core library: geometry, grids, models, ARPlace computation. Depends on Eigen only.
# Sources are globbed per module so that modules can be added without touching this file.
file(GLOB ARPLACE_CORE_SOURCES CONFIGURE_DEPENDS
  src/*.cpp src/geometry/*.cpp src/grid/*.cpp src/gsm/*.cpp src/place/*.cpp src/robot/*.cpp src/utility/*.cpp
  src/experience/*.cpp)
add_library(arplace ${ARPLACE_CORE_SOURCES})
add_library(arplace::arplace ALIAS arplace)
set_target_properties(arplace PROPERTIES EXPORT_NAME arplace)
target_compile_features(arplace PUBLIC cxx_std_20)
target_include_directories(arplace PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(arplace PUBLIC Eigen3::Eigen)
arplace_set_warnings(arplace)

# ---------------------------------------------------------------------------
# Adapters: files (YAML scenes, JSON models and grids) and pictures (Cairo PNG).
file(GLOB ARPLACE_IO_SOURCES CONFIGURE_DEPENDS src/io/*.cpp)
add_library(arplace_io ${ARPLACE_IO_SOURCES})
add_library(arplace::io ALIAS arplace_io)
set_target_properties(arplace_io PROPERTIES EXPORT_NAME io)
target_link_libraries(arplace_io PUBLIC arplace PRIVATE nlohmann_json::nlohmann_json yaml-cpp SQLite::SQLite3 ZLIB::ZLIB)
arplace_set_warnings(arplace_io)

file(GLOB ARPLACE_RENDER_SOURCES CONFIGURE_DEPENDS src/render/*.cpp)
add_library(arplace_render ${ARPLACE_RENDER_SOURCES})
add_library(arplace::render ALIAS arplace_render)
set_target_properties(arplace_render PROPERTIES EXPORT_NAME render)
target_link_libraries(arplace_render PUBLIC arplace PRIVATE PkgConfig::CAIRO arplace_io)
arplace_set_warnings(arplace_render)

# Learning (dissertation chapter 3.3-3.4): SVMs by libsvm, which has no CMake config on Debian.
find_path(LIBSVM_INCLUDE_DIR svm.h PATH_SUFFIXES libsvm REQUIRED)
find_library(LIBSVM_LIBRARY svm REQUIRED)
add_library(arplace_libsvm INTERFACE)
target_include_directories(arplace_libsvm INTERFACE ${LIBSVM_INCLUDE_DIR})
target_link_libraries(arplace_libsvm INTERFACE ${LIBSVM_LIBRARY})
file(GLOB ARPLACE_LEARN_SOURCES CONFIGURE_DEPENDS src/learn/*.cpp)
set(ARPLACE_LIBRARIES arplace arplace_io arplace_render)
if(ARPLACE_LEARN_SOURCES)
  add_library(arplace_learn ${ARPLACE_LEARN_SOURCES})
  add_library(arplace::learn ALIAS arplace_learn)
  set_target_properties(arplace_learn PROPERTIES EXPORT_NAME learn)
  target_link_libraries(arplace_learn PUBLIC arplace PRIVATE arplace_libsvm)
  arplace_set_warnings(arplace_learn)
  list(APPEND ARPLACE_LIBRARIES arplace_learn)
endif()

# Simulation (dissertation 3.2): MuJoCo physics, Orocos KDL kinematics for the capability map.
file(GLOB ARPLACE_SIM_SOURCES CONFIGURE_DEPENDS src/sim/*.cpp)
set(ARPLACE_HAS_SIM OFF)
if(ARPLACE_SIM_SOURCES)
  set(ARPLACE_HAS_SIM ON)
  find_package(mujoco CONFIG REQUIRED)
  find_package(orocos_kdl CONFIG REQUIRED)
  add_library(arplace_sim ${ARPLACE_SIM_SOURCES})
  add_library(arplace::sim ALIAS arplace_sim)
  set_target_properties(arplace_sim PROPERTIES EXPORT_NAME sim)
  target_include_directories(arplace_sim PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(arplace_sim PUBLIC arplace arplace_io Threads::Threads PRIVATE mujoco::mujoco ${orocos_kdl_LIBRARIES})
  arplace_set_warnings(arplace_sim)
  list(APPEND ARPLACE_LIBRARIES arplace_sim)
endif()

# Evaluation (dissertation 4.5, 6.3.6, 5.6.3): strategy comparisons executed in the simulator.
file(GLOB ARPLACE_EVAL_SOURCES CONFIGURE_DEPENDS src/eval/*.cpp)
if(ARPLACE_EVAL_SOURCES AND TARGET arplace_sim AND TARGET arplace_learn)
  add_library(arplace_eval ${ARPLACE_EVAL_SOURCES})
  add_library(arplace::eval ALIAS arplace_eval)
  set_target_properties(arplace_eval PROPERTIES EXPORT_NAME eval)
  # learn: the exploration-efficiency study (3.5) relearns models from prefixes of a dataset.
  target_link_libraries(arplace_eval PUBLIC arplace arplace_sim PRIVATE arplace_io arplace_render arplace_learn
                        nlohmann_json::nlohmann_json yaml-cpp)
  arplace_set_warnings(arplace_eval)
  list(APPEND ARPLACE_LIBRARIES arplace_eval)
endif()

foreach(t ${ARPLACE_LIBRARIES})
  if(ARPLACE_SANITIZE)
    target_compile_options(${t} PUBLIC -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
    target_link_options(${t} PUBLIC -fsanitize=address,undefined)
  endif()
endforeach()

if(ARPLACE_BUILD_APPS)
  add_subdirectory(apps)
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
# Install and CMake package: find_package(arplace) gives arplace::arplace, arplace::io, arplace::render.
install(DIRECTORY include/arplace DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS ${ARPLACE_LIBRARIES} arplace_libsvm EXPORT arplaceTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT arplaceTargets NAMESPACE arplace:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/arplace)
configure_package_config_file(cmake/arplaceConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/arplaceConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/arplace)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/arplaceConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/arplaceConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/arplaceConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/arplace)
install(DIRECTORY models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/arplace/models)

# The module layers of src/layers.txt as CMake libraries: one static library per module of src/,
# linking exactly the modules the table allows, so that the link order follows the layers.

# Reads the table into ARPLACE_MODULES (in table order), ARPLACE_MODULE_<m>_COMPONENT and
# ARPLACE_MODULE_<m>_USES.
function(arplace_read_layers table)
  file(STRINGS ${table} lines REGEX "^[a-z]")
  set(modules)
  foreach(line IN LISTS lines)
    string(REGEX REPLACE "[ \t]+" ";" fields "${line}")
    list(POP_FRONT fields module component)
    list(APPEND modules ${module})
    set(ARPLACE_MODULE_${module}_COMPONENT ${component} PARENT_SCOPE)
    set(ARPLACE_MODULE_${module}_USES "${fields}" PARENT_SCOPE)
  endforeach()
  set(ARPLACE_MODULES ${modules} PARENT_SCOPE)
endfunction()

# The modules whose code the fuzzers run (the parsers of tests/fuzz, what they validate with, and
# the whole query and command line of fuzz_query and fuzz_cli):
# with ARPLACE_FUZZ_COVERAGE they carry libFuzzer's coverage instrumentation.
set(ARPLACE_FUZZED_MODULES base geometry grid gsm robot experience place utility pipeline io sim eval)

# Flags of every target of the project (never global flags): warnings, and the instrumentation of
# the sanitizer tree (ARPLACE_SANITIZE: ASan + UBSan on everything; ARPLACE_FUZZ_COVERAGE:
# libFuzzer's coverage on the fuzzed modules, so that the fuzzers are guided by the parsers they
# call).
function(arplace_target_flags target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
  # Position-independent code for the Python module (CMakeLists.txt) without GCC's default of
  # treating every exported function as interposable: that keeps the inlining, hence the
  # floating-point results, of the code that is not position-independent (the bit-for-bit tests
  # compare results of different code paths).
  if(CMAKE_POSITION_INDEPENDENT_CODE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE -fno-semantic-interposition)
  endif()
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "STATIC_LIBRARY" OR type STREQUAL "SHARED_LIBRARY")
    set(scope PUBLIC)
  else()
    set(scope PRIVATE)
  endif()
  if(ARPLACE_SANITIZE)
    target_compile_options(${target} ${scope} -fsanitize=address,undefined -fno-omit-frame-pointer
                           -fno-sanitize-recover=undefined)
    target_link_options(${target} ${scope} -fsanitize=address,undefined)
  endif()
  string(REGEX REPLACE "^arplace_" "" module "${target}")
  if(ARPLACE_FUZZ_COVERAGE AND module IN_LIST ARPLACE_FUZZED_MODULES)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
  endif()
  if(ARPLACE_UNITY_BUILD)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${ARPLACE_UNITY_BUILD_BATCH})
    # A .cpp included into a unity file counts as a header for GCC, which then warns about every
    # class that uses an anonymous-namespace type (the tests' fixtures): not a problem of a .cpp.
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      target_compile_options(${target} PRIVATE -Wno-subobject-linkage)
    endif()
  endif()
endfunction()

# arplace_add_module(<module> [EXPORT_NAME <name>]): the library arplace_<module> from
# src/<module>/*.cpp with the public headers include/arplace/<module>/, alias arplace::<name>.
function(arplace_add_module module)
  cmake_parse_arguments(A "" "EXPORT_NAME" "" ${ARGN})
  if(NOT DEFINED ARPLACE_MODULE_${module}_COMPONENT)
    message(FATAL_ERROR "module '${module}' is not in src/layers.txt")
  endif()
  if(NOT A_EXPORT_NAME)
    set(A_EXPORT_NAME ${module})
  endif()
  file(GLOB sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${module}/*.cpp)
  add_library(arplace_${module} ${sources})
  add_library(arplace::${A_EXPORT_NAME} ALIAS arplace_${module})
  set_target_properties(arplace_${module} PROPERTIES EXPORT_NAME ${A_EXPORT_NAME})
  target_compile_features(arplace_${module} PUBLIC cxx_std_20)
  target_include_directories(arplace_${module} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  foreach(dep IN LISTS ARPLACE_MODULE_${module}_USES)
    target_link_libraries(arplace_${module} PUBLIC arplace_${dep})
  endforeach()
  arplace_target_flags(arplace_${module})
  set_property(GLOBAL APPEND PROPERTY ARPLACE_COMPONENT_${ARPLACE_MODULE_${module}_COMPONENT}_TARGETS arplace_${module})
endfunction()

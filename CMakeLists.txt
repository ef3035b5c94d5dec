cmake_minimum_required(VERSION 3.25)
project(skyshield VERSION 0.1.0 LANGUAGES C CXX)

# Skyshield: a shielded, online-learning drone position controller as a Fast DDS service.
# Layout: common/<lib> (DDS-free libraries), services/<name> (processes), idl/ (topic types),
# tests/ (mirrors common/ and services/), deploy/ (set-up, QoS profiles, scenarios).

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Warnings are errors in every build, so that the main job and the test command share one build tree (a
# different flag would change the cache and rebuild everything). -DSKYSHIELD_WERROR=OFF for experiments.
option(SKYSHIELD_WERROR "Treat compiler warnings as errors" ON)
add_compile_options(-Wall -Wextra -Wpedantic)
# ccache (Debian package, installed by deploy/setup.sh) makes rebuilds and fresh clones on the same machine fast.
find_program(SKYSHIELD_CCACHE ccache)
if(SKYSHIELD_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  # Paths relative to the source tree, so that two checkouts of the project share cache entries.
  set(launcher env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR} ${SKYSHIELD_CCACHE})
  set(CMAKE_C_COMPILER_LAUNCHER ${launcher})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${launcher})
endif()
if(SKYSHIELD_WERROR)
  add_compile_options(-Werror)
endif()

# Fuzzing (tests/fuzz, deploy/fuzz.sh): libFuzzer targets for the decoders of untrusted bytes. Clang only, in a build
# directory of its own: every library is compiled with AddressSanitizer and UndefinedBehaviorSanitizer (and libFuzzer's
# coverage; UBSan stops at its first report, as ASan does), the fuzz executables alone link libFuzzer's main.
option(SKYSHIELD_FUZZ "Build the libFuzzer targets of tests/fuzz with ASan and UBSan (clang)" OFF)
if(SKYSHIELD_FUZZ)
  add_compile_options(-fsanitize=address,undefined,fuzzer-no-link -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Sanitizers (deploy/test.sh --sanitize): everything compiled with AddressSanitizer and UndefinedBehaviorSanitizer,
# in a build directory of its own (build-sanitize/), to run the unit tests under them. UBSan stops at its first
# report, as ASan does, so that a report fails the test.
option(SKYSHIELD_SANITIZE "Build everything with ASan and UBSan (deploy/test.sh --sanitize)" OFF)
if(SKYSHIELD_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# --- Dependencies: every one a Debian 12 package installed by deploy/setup.sh -------------
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Protobuf REQUIRED)
find_package(spdlog REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_path(GLPK_INCLUDE_DIR glpk.h REQUIRED)
find_library(GLPK_LIBRARY glpk REQUIRED)
add_library(glpk::glpk UNKNOWN IMPORTED)
set_target_properties(glpk::glpk PROPERTIES IMPORTED_LOCATION "${GLPK_LIBRARY}"
                                            INTERFACE_INCLUDE_DIRECTORIES "${GLPK_INCLUDE_DIR}")

enable_testing()
include(GoogleTest)

# skyshield_add_library(<name> SOURCES ... [DEPS ...])
#   One library per common/<name>: target skyshield_<name>, alias skyshield::<name>,
#   headers included as "<name>/<file>.h" from common/.
function(skyshield_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(skyshield_${name} STATIC ${ARG_SOURCES})
  add_library(skyshield::${name} ALIAS skyshield_${name})
  target_include_directories(skyshield_${name} PUBLIC ${PROJECT_SOURCE_DIR}/common)
  target_link_libraries(skyshield_${name} PUBLIC ${ARG_DEPS})
endfunction()

# skyshield_add_test(<name> SOURCES ... DEPS ... [LABEL unit|integration])
#   A GoogleTest executable registered with ctest through gtest_discover_tests.
function(skyshield_add_test name)
  cmake_parse_arguments(ARG "" "LABEL;TIMEOUT" "SOURCES;DEPS" ${ARGN})
  if(NOT ARG_LABEL)
    set(ARG_LABEL unit)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main GTest::gmock)
  # Integration tests each start a whole stack of processes: on a 2-core machine they run one at a time, so
  # that none of them measures the others' load instead of its own behaviour.
  set(serial FALSE)
  if(ARG_LABEL STREQUAL "integration")
    set(serial TRUE)
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS ${ARG_LABEL} TIMEOUT ${ARG_TIMEOUT} RUN_SERIAL ${serial}
                       DISCOVERY_TIMEOUT 60 WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endfunction()

# skyshield_add_benchmark(<name> SOURCES ... DEPS ...)
#   A Google Benchmark executable; ctest runs it once briefly (label benchmark) so it cannot rot.
#   Figures for the README come from running it directly (see README "Performance").
function(skyshield_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark benchmark::benchmark_main)
  add_test(NAME ${name} COMMAND ${name} --benchmark_min_time=0.01)
  set_tests_properties(${name} PROPERTIES LABELS benchmark TIMEOUT 300)
endfunction()

# Every sub-folder with a CMakeLists.txt is a component; targets may refer to each other in any order.
# SKYSHIELD_EXCLUDE (a list such as "services/policy;tests/policy") leaves components out of a development build.
set(SKYSHIELD_EXCLUDE "" CACHE STRING "Components (parent/child) to leave out of the build")
function(skyshield_add_subdirectories parent)
  file(GLOB children RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/${parent} ${CMAKE_CURRENT_SOURCE_DIR}/${parent}/*)
  list(SORT children)
  foreach(child ${children})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${parent}/${child}/CMakeLists.txt AND NOT "${parent}/${child}" IN_LIST SKYSHIELD_EXCLUDE)
      add_subdirectory(${parent}/${child})
    endif()
  endforeach()
endfunction()

# tests/fuzz is added only with SKYSHIELD_FUZZ (at the end), never by the scan of tests/.
list(APPEND SKYSHIELD_EXCLUDE tests/fuzz)
skyshield_add_subdirectories(common)
skyshield_add_subdirectories(services)
skyshield_add_subdirectories(tests)
if(SKYSHIELD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

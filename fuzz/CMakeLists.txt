# libFuzzer targets, one per parser idcal reads user files with (fuzz/README.md).
#
# Needs clang and the whole project compiled with -fsanitize=fuzzer-no-link,address,undefined
# (so that the library code is instrumented for coverage, not only these files);
# scripts/fuzz.sh configures such a build in build-fuzz/.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR
    "IDCAL_BUILD_FUZZERS needs clang (libFuzzer), but CMAKE_CXX_COMPILER is "
    "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER}. Configure a separate build directory with "
    "CC=clang CXX=clang++, e.g. through scripts/fuzz.sh.")
endif()

include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_FLAGS "-fsanitize=fuzzer")
set(CMAKE_REQUIRED_LINK_OPTIONS "-fsanitize=fuzzer")
check_cxx_source_compiles([=[
#include <cstddef>
#include <cstdint>
extern "C" int LLVMFuzzerTestOneInput(const uint8_t*, size_t) { return 0; }
]=] IDCAL_HAVE_LIBFUZZER)
unset(CMAKE_REQUIRED_FLAGS)
unset(CMAKE_REQUIRED_LINK_OPTIONS)
if(NOT IDCAL_HAVE_LIBFUZZER)
  message(FATAL_ERROR
    "IDCAL_BUILD_FUZZERS: ${CMAKE_CXX_COMPILER} cannot link with -fsanitize=fuzzer "
    "(on Debian 12 libFuzzer is in the package libclang-rt-14-dev).")
endif()

if(NOT CMAKE_CXX_FLAGS MATCHES "fuzzer-no-link")
  message(WARNING
    "IDCAL_BUILD_FUZZERS: CMAKE_CXX_FLAGS has no -fsanitize=fuzzer-no-link, so the idcal "
    "libraries are not instrumented for coverage and the fuzzers only see their own code. "
    "Use -DCMAKE_CXX_FLAGS='-fsanitize=fuzzer-no-link,address,undefined' (scripts/fuzz.sh does).")
endif()

# Where fuzz_bundle finds the bundles it copies (scripts/fuzz.sh makes them there with this
# build's idcal: a bundle is checked bit for bit against the build that loads it), and the
# source tree (fuzz_dialect reads configs/data/landgraf2021.yaml from it).
set(IDCAL_FUZZ_BUNDLE_DIR "${PROJECT_BINARY_DIR}/fuzz-bundles" CACHE PATH
    "Directory with the bundles fuzz_bundle mutates (subdirectories paper/ and fast/)")

set(IDCAL_FUZZ_TARGETS)
function(idcal_add_fuzzer name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${ARGN} idcal_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    IDCAL_FUZZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    IDCAL_FUZZ_BUNDLE_DIR="${IDCAL_FUZZ_BUNDLE_DIR}")
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  set(IDCAL_FUZZ_TARGETS ${IDCAL_FUZZ_TARGETS} ${name} PARENT_SCOPE)
endfunction()

idcal_add_fuzzer(fuzz_pose_csv idcal::core)
idcal_add_fuzzer(fuzz_dialect idcal::experiment)
idcal_add_fuzzer(fuzz_config idcal::experiment)
idcal_add_fuzzer(fuzz_robot_yaml idcal::experiment)
idcal_add_fuzzer(fuzz_urdf idcal::urdf idcal::experiment urdfdom::urdfdom_model
                 console_bridge::console_bridge)
idcal_add_fuzzer(fuzz_bundle idcal::pipeline)
idcal_add_fuzzer(fuzz_json idcal::core)
idcal_add_fuzzer(fuzz_yaml idcal::yaml)

# `make fuzzers` (or cmake --build . --target fuzzers) builds them all.
add_custom_target(fuzzers DEPENDS ${IDCAL_FUZZ_TARGETS})

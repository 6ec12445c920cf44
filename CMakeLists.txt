cmake_minimum_required(VERSION 3.20)
project(idcal VERSION 0.1.0 LANGUAGES CXX)

option(IDCAL_BUILD_TESTS "Build the GoogleTest suites" ON)
option(IDCAL_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(IDCAL_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
# libFuzzer targets (fuzz/): clang only, with the whole project compiled with
# -fsanitize=fuzzer-no-link,address,undefined (scripts/fuzz.sh configures such a build).
option(IDCAL_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang)" OFF)
# The Python module (python/): pybind11, NumPy; the libraries are then compiled as position-
# independent code so that the extension can link them.
option(IDCAL_BUILD_PYTHON "Build the Python module idcal (pybind11)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(IDCAL_BUILD_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  # Debian's interpreter (the one python3-numpy and pybind11-dev belong to), unless told otherwise:
  # a python3 earlier on PATH (pyenv, a venv) may lack NumPy.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(NLopt REQUIRED)
find_package(yaml-cpp REQUIRED)
# urdfdom (Debian's liburdfdom-dev) brings console_bridge and urdfdom_headers along and defines
# urdfdom::urdfdom_model.
find_package(urdfdom CONFIG REQUIRED)
# Debian's xgboost-config.cmake includes a targets file the package does not ship, so the C API
# library and libsvm (which has no CMake package) are found directly.
find_library(IDCAL_XGBOOST_LIBRARY xgboost REQUIRED)
find_path(IDCAL_XGBOOST_INCLUDE_DIR xgboost/c_api.h REQUIRED)
find_library(IDCAL_SVM_LIBRARY svm REQUIRED)
find_path(IDCAL_SVM_INCLUDE_DIR libsvm/svm.h REQUIRED)

# Warnings and options shared by every idcal target (linked PRIVATE).
add_library(idcal_warnings INTERFACE)
target_compile_options(idcal_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(IDCAL_WARNINGS_AS_ERRORS)
  target_compile_options(idcal_warnings INTERFACE -Werror)
endif()

add_subdirectory(src)

# Install and export: find_package(idcal) gives idcal::core, idcal::kinematics, ...,
# idcal::pipeline (what a program on the robot links), ..., idcal::experiment (static libraries
# with their dependencies) and the idcal executable.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(IDCAL_EXPORTED_LIBRARIES core kinematics urdf calibration diffusion regression pipeline
                             tuning evaluation yaml report experiment cli)
set(IDCAL_INSTALL_TARGETS idcal idcal_warnings)
foreach(lib ${IDCAL_EXPORTED_LIBRARIES})
  set_target_properties(idcal_${lib} PROPERTIES EXPORT_NAME ${lib})
  list(APPEND IDCAL_INSTALL_TARGETS idcal_${lib})
endforeach()
set_target_properties(idcal_warnings PROPERTIES EXPORT_NAME warnings)
install(TARGETS ${IDCAL_INSTALL_TARGETS} EXPORT idcalTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/idcal DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT idcalTargets NAMESPACE idcal:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/idcal)
configure_package_config_file(cmake/idcalConfig.cmake.in
  ${PROJECT_BINARY_DIR}/idcalConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/idcal)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/idcalConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/idcalConfig.cmake ${PROJECT_BINARY_DIR}/idcalConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/idcal)

if(IDCAL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(IDCAL_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(IDCAL_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
if(IDCAL_BUILD_PYTHON)
  add_subdirectory(python)
endif()

find_package(GTest REQUIRED)

# idcal_test(dir/name [LIBS ...]): builds tests/dir/name.cc into one gtest binary linked to the
# given idcal libraries (idcal::core when none) and registers it with CTest.
function(idcal_test path)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  get_filename_component(name ${path} NAME)
  add_executable(${name} ${path}.cc)
  if(NOT ARG_LIBS)
    set(ARG_LIBS idcal::core)
  endif()
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} idcal_test_util GTest::gtest_main idcal_warnings)
  target_compile_definitions(${name} PRIVATE IDCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             IDCAL_BINARY="$<TARGET_FILE:idcal>")
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES TIMEOUT 240)
endfunction()

add_library(idcal_test_util INTERFACE)
target_include_directories(idcal_test_util INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

idcal_test(core/error_test)
idcal_test(core/json_writer_test)
idcal_test(core/run_directory_test)
idcal_test(core/random_test)
idcal_test(core/error_stats_test)
idcal_test(data/csv_reader_test)
idcal_test(data/dataset_test)
idcal_test(data/split_test)

idcal_test(kinematics/kinematic_model_conformance_test LIBS idcal::kinematics)
idcal_test(kinematics/robot_geometry_test LIBS idcal::kinematics)
idcal_test(kinematics/synthetic_robot_test LIBS idcal::kinematics)
idcal_test(calibration/identifiability_test LIBS idcal::calibration)
idcal_test(calibration/calibrator_test LIBS idcal::calibration)
idcal_test(cli/cli_test LIBS idcal::cli)
add_dependencies(cli_test idcal)

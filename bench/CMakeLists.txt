find_package(benchmark REQUIRED)
add_executable(calibration_benchmark calibration_benchmark.cc)
target_link_libraries(calibration_benchmark PRIVATE idcal::calibration benchmark::benchmark idcal_warnings)
target_compile_definitions(calibration_benchmark PRIVATE IDCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Experiment programs: each writes its tables into a new results directory.
add_executable(protocol_study protocol_study.cc)
target_link_libraries(protocol_study PRIVATE idcal::evaluation idcal::cli idcal_warnings)
set_target_properties(protocol_study PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# idcal::core -- errors, seeded random numbers, JSON in and out, the field declarations every
# options struct uses, run directories, the pose data set.
add_library(idcal_core
  core/error.cc
  core/config_node.cc
  core/fields.cc
  core/field_tree_reader.cc
  core/json_reader.cc
  core/hash.cc
  core/json_writer.cc
  core/run_directory.cc
  core/input_limits.cc
  core/random.cc
  core/error_stats.cc
  core/params.cc
  core/parallel.cc
  core/statistics.cc
  data/dataset.cc
  data/csv_reader.cc
  data/split.cc
  data/cv_folds.cc
  data/numeric_table.cc
  data/dialect.cc
  data/dialect_reader.cc
)
add_library(idcal::core ALIAS idcal_core)
target_include_directories(idcal_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
find_package(Threads REQUIRED)
target_link_libraries(idcal_core PUBLIC Eigen3::Eigen Threads::Threads PRIVATE idcal_warnings)

# idcal::kinematics -- kinematic error models (one file each), robot presets, synthetic robots.
add_library(idcal_kinematics
  kinematics/robot_geometry.cc
  kinematics/kinematic_model.cc
  kinematics/chain_model.cc
  kinematics/dh_model.cc
  kinematics/mdh_model.cc
  kinematics/poe_model.cc
  kinematics/cpc_model.cc
  kinematics/mcpc_model.cc
  kinematics/model_factory.cc
  kinematics/error_terms.cc
  kinematics/error_term_support.cc
  kinematics/compliance_term.cc
  kinematics/gravity_shape_term.cc
  kinematics/harmonics_term.cc
  kinematics/joint_map_term.cc
  kinematics/synthetic_robot.cc
  kinematics/joint_chain.cc
  kinematics/kinematics_export.cc
  kinematics/chain_to_dh.cc
)
add_library(idcal::kinematics ALIAS idcal_kinematics)
target_link_libraries(idcal_kinematics PUBLIC idcal::core Ceres::ceres PRIVATE idcal_warnings)

# idcal::urdf -- URDF robot descriptions as DH geometries (urdf_robot.cc is the only urdfdom user).
add_library(idcal_urdf
  urdf/urdf_robot.cc
  urdf/xml_outline.cc
)
add_library(idcal::urdf ALIAS idcal_urdf)
target_link_libraries(idcal_urdf PUBLIC idcal::kinematics PRIVATE urdfdom::urdfdom_model idcal_warnings)

# idcal::calibration -- identifiability analysis, the Ceres calibrator, registration, term
# selection and the geometric fit (the calibration workflow of a pipeline and of `calibrate`).
add_library(idcal_calibration
  calibration/measurements.cc
  calibration/registration.cc
  calibration/pose_selection.cc
  calibration/campaign_selection.cc
  calibration/identifiability.cc
  calibration/calibrator.cc
  calibration/calibration_yaml.cc
  calibration/geometry_options.cc
  calibration/joint_map.cc
  calibration/support.cc
  calibration/drift.cc
  calibration/term_selection.cc
  calibration/pose_checks.cc
  calibration/geometric_fit.cc
)
add_library(idcal::calibration ALIAS idcal_calibration)
target_link_libraries(idcal_calibration PUBLIC idcal::kinematics PRIVATE idcal_warnings)

# idcal::diffusion -- information-diffusion data enhancement (membership functions, skew rules).
add_library(idcal_diffusion
  diffusion/membership_function.cc
  diffusion/skew_rule.cc
  diffusion/diffusion_enhancer.cc
)
add_library(idcal::diffusion ALIAS idcal_diffusion)
target_link_libraries(idcal_diffusion PUBLIC idcal::core PRIVATE idcal_warnings)

# idcal::regression -- the residual learners behind one interface, pipelines and metrics.
# xgboost_regressor.cc and svr_regressor.cc are the only files that see XGBoost and libsvm;
# mlp_regressor.cc and gpr_regressor.cc use NLopt.
add_library(idcal_regression
  regression/regressor.cc
  regression/per_axis_regressor.cc
  regression/standardized_regressor.cc
  regression/metrics.cc
  regression/decision_tree.cc
  regression/gbdt_regressor.cc
  regression/random_forest_regressor.cc
  regression/xgboost_regressor.cc
  regression/bayesian_ridge_regressor.cc
  regression/sgd_regressor.cc
  regression/svr_regressor.cc
  regression/mlp_regressor.cc
  regression/gpr_regressor.cc
  regression/kernel_ridge_regressor.cc
  regression/ensemble_regressor.cc
  regression/regressor_factory.cc
)
add_library(idcal::regression ALIAS idcal_regression)
target_include_directories(idcal_regression PRIVATE ${IDCAL_XGBOOST_INCLUDE_DIR}
                                                    ${IDCAL_SVM_INCLUDE_DIR})
target_link_libraries(idcal_regression
  PUBLIC idcal::core
  PRIVATE NLopt::nlopt ${IDCAL_XGBOOST_LIBRARY} ${IDCAL_SVM_LIBRARY} idcal_warnings)

# idcal::tuning -- search spaces, grid search and NLopt tuning (the only NLopt user besides the
# MLP and GPR learners).
add_library(idcal_tuning
  tuning/search_space.cc
  tuning/grid_search.cc
  tuning/nlopt_tuner.cc
)
add_library(idcal::tuning ALIAS idcal_tuning)
target_link_libraries(idcal_tuning PUBLIC idcal::core PRIVATE NLopt::nlopt idcal_warnings)

# idcal::pipeline -- one compensation pipeline (geometry, features, ID-DE, learner), fitted,
# evaluated and saved as a model bundle: what a program on the robot links (no YAML, no tuner).
add_library(idcal_pipeline
  pipeline/pipeline_config.cc
  pipeline/feature_transform.cc
  pipeline/learner_stage.cc
  pipeline/fitted_pipeline.cc
  pipeline/compensation_model.cc
  pipeline/compensate.cc
)
add_library(idcal::pipeline ALIAS idcal_pipeline)
target_link_libraries(idcal_pipeline
  PUBLIC idcal::calibration idcal::diffusion idcal::regression
  PRIVATE idcal_warnings)

# idcal::evaluation -- split protocols and tuning of pipelines on each training part.
add_library(idcal_evaluation
  evaluation/protocol.cc
  evaluation/transfer.cc
  evaluation/bundle_evaluation.cc
)
add_library(idcal::evaluation ALIAS idcal_evaluation)
target_link_libraries(idcal_evaluation
  PUBLIC idcal::pipeline idcal::tuning
  PRIVATE idcal_warnings)

# idcal::yaml -- YAML files into ConfigNode trees (the only yaml-cpp user).
add_library(idcal_yaml
  yaml/yaml_reader.cc
)
add_library(idcal::yaml ALIAS idcal_yaml)
target_link_libraries(idcal_yaml PUBLIC idcal::core PRIVATE yaml-cpp idcal_warnings)

# idcal::report -- one table model (Markdown, CSV, LaTeX) and gnuplot figures.
add_library(idcal_report
  report/table.cc
  report/figure.cc
)
add_library(idcal::report ALIAS idcal_report)
target_link_libraries(idcal_report PUBLIC idcal::core PRIVATE idcal_warnings)

# idcal::experiment -- YAML experiment configs and the `idcal run` runner.
add_library(idcal_experiment
  experiment/experiment_config.cc
  experiment/config_loader.cc
  experiment/config_docs.cc
  experiment/runner.cc
  experiment/study.cc
  experiment/study_splits.cc
  experiment/study_learning_curve.cc
  experiment/study_transfer.cc
  experiment/study_ablation.cc
  experiment/metrics_writer.cc
  experiment/report_writer.cc
  experiment/figure_writer.cc
  experiment/provenance.cc
  experiment/data_loading.cc
  experiment/robot_loader.cc
  experiment/model_bundle.cc
  report/html_sources.cc
  report/html_format.cc
  report/html_svg.cc
  report/html_summary.cc
  report/html_pose_sections.cc
  report/html_calibration_sections.cc
  report/html_run_sections.cc
  report/html_report.cc
)
add_library(idcal::experiment ALIAS idcal_experiment)
target_link_libraries(idcal_experiment
  PUBLIC idcal::evaluation idcal::report
  PRIVATE idcal::yaml idcal::urdf idcal_warnings)
target_compile_definitions(idcal_experiment PRIVATE IDCAL_VERSION="${PROJECT_VERSION}")

# The command-line front end: a library (so tests can drive it) and the `idcal` executable.
add_library(idcal_cli
  cli/flags.cc
  cli/calibrate_command.cc
  cli/main_dispatch.cc
  cli/run_command.cc
  cli/model_commands.cc
  cli/evaluate_command.cc
  cli/robot_command.cc
  cli/import_command.cc
  cli/select_poses_command.cc
  cli/next_poses_command.cc
  cli/report_command.cc
)
add_library(idcal::cli ALIAS idcal_cli)
target_link_libraries(idcal_cli PUBLIC idcal::calibration idcal::experiment PRIVATE idcal_warnings)
target_compile_definitions(idcal_cli PRIVATE IDCAL_VERSION="${PROJECT_VERSION}")

add_executable(idcal cli/main.cc)
target_link_libraries(idcal PRIVATE idcal::cli idcal_warnings)
set_target_properties(idcal PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

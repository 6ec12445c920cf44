// Geometric calibration: Levenberg-Marquardt (Ceres) on the residuals of the measured poses
// (measurements.h: every tool point, and the orientation when it is used, weighted)
//   minimise  sum_i rho(|r_i|^2) / 2  (+ the prior's ridge, PriorOptions)
// with the parameters the data cannot determine held fixed (ceres::SubsetManifold). The
// Jacobian is the models' analytic one. Standard deviations of the identified parameters:
//   Cov = sigma^2 (J_f^T J_f)^-1,  sigma^2 = 2 cost / (rows - free)
// over the free columns J_f of the (weighted, not robustified) Jacobian at the solution, computed
// from the column-scaled Gram matrix, so it works at any number of poses.
#ifndef IDCAL_CALIBRATION_CALIBRATOR_H_
#define IDCAL_CALIBRATION_CALIBRATOR_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "idcal/calibration/identifiability.h"
#include "idcal/calibration/measurements.h"
#include "idcal/core/fields.h"
#include "idcal/kinematics/kinematic_model.h"

namespace idcal {

enum class LossKind { kNone, kHuber, kCauchy, kSoftL1 };
enum class LinearSolverKind {
  kDenseQr,              // Ceres DENSE_QR (Eigen): the most robust
  kDenseNormalCholesky,  // Ceres DENSE_NORMAL_CHOLESKY (Eigen): J^T J, fast for many poses
  kSparseCholesky        // Ceres SPARSE_NORMAL_CHOLESKY on SuiteSparse CHOLMOD
};
enum class TrustRegionKind { kLevenbergMarquardt, kDogleg };
const EnumNames<TrustRegionKind>& TrustRegionKindNames();

const char* LossKindToString(LossKind kind);
bool StringToLossKind(const std::string& value, LossKind* kind);
const char* LinearSolverKindToString(LinearSolverKind kind);
// The (kind, name) table behind the two conversions.
const EnumNames<LinearSolverKind>& LinearSolverKindNames();
bool StringToLinearSolverKind(const std::string& value, LinearSolverKind* kind);

struct LossOptions {
  LossKind kind = LossKind::kNone;
  // Residual norm [mm] where the robust loss departs from the quadratic (Ceres' `a`).
  double scale = 1.0;
};
// Parses "none", "huber:0.5", "cauchy:1", "soft_l1:0.2" (a kind alone takes scale 1).
// Throws InputError naming the valid kinds.
LossOptions ParseLossSpec(const std::string& spec);
std::string LossSpecToString(const LossOptions& loss);

// A ridge toward the start (nominal) values in normalised units: with z_j = |J_j| (theta_j -
// theta0_j), |J_j| the norm of parameter j's column of the identification Jacobian at the start
// (the identifiability analysis' scaling), the cost gains  weight/2 sum_j z_j^2  over the free
// link and error-term parameters (not the base correction or the tool block, whose nominal
// values are guesses). weight compares with the squared singular values of the unit-column
// Jacobian (1 = as strong as the best-observed direction; 1e-4 = the rank tolerance's level).
struct PriorOptions {
  double weight = 0.0;  // 0 = no prior

  void DeclareFields(FieldVisitor* v);
};

struct CalibratorOptions {
  LinearSolverKind linear_solver = LinearSolverKind::kDenseQr;
  TrustRegionKind trust_region = TrustRegionKind::kLevenbergMarquardt;
  LossOptions loss;
  // Levenberg-Marquardt stopping rules (Ceres' meanings).
  int max_iterations = 200;
  double function_tolerance = 1e-14;
  double gradient_tolerance = 1e-14;
  double parameter_tolerance = 1e-12;
  // Stop (converged) after this many consecutive steps rejected with |cost change| <= 1e-12 cost,
  // i.e. below the round-off of evaluating the cost: shrinking the trust region further cannot
  // find a measurable decrease. Rejected steps leave the parameters alone, so the result is that
  // of running on unless a later step is accepted at round-off level. 0 = Ceres' tolerances only.
  int roundoff_rejections = 2;
  int num_threads = 1;
  // Standard deviations of the identified parameters at the solution.
  bool compute_covariance = true;
  IdentifiabilityOptions identifiability;
  PriorOptions prior;
  // Which parts of a measurement are fitted and how they are weighted.
  MeasurementOptions measurement;

  // The config keys calibration.loss, solver, max_iterations, the tolerances, solver_threads,
  // covariance, the identifiability and the measurement keys (every option above is one).
  void DeclareFields(FieldVisitor* v);
  bool IsValid(std::string* error) const;
};

struct CalibrationSummary {
  // Whether the parameters can be used (Ceres: converged or ran out of iterations with a
  // finite cost); `converged` is the stricter Ceres CONVERGENCE.
  bool usable = false;
  bool converged = false;
  std::string message;  // Ceres' termination message
  int iterations = 0;
  double initial_cost = 0;  // Ceres cost = 1/2 sum of squared (robustified) residuals [mm^2]
  double final_cost = 0;
  double seconds = 0;       // solve time (identifiability and covariance excluded)
  double total_seconds = 0; // everything Calibrate did
  IdentifiabilityReport identifiability;  // at the start point, on the calibration poses
  Eigen::VectorXd start;       // start point (usually the nominal parameters)
  Eigen::VectorXd parameters;  // identified parameters
  // Standard deviation of each parameter in its own unit; 0 for fixed ones, NaN when the
  // covariance could not be computed. Scaled by the residual variance
  //   sigma^2 = 2 final_cost / (rows - free).
  Eigen::VectorXd stddev;
  bool covariance_ok = false;
  std::string covariance_message;
  std::vector<bool> is_fixed;  // per parameter
};

// The versions of Ceres and Eigen idcal was built with ("2.1.0", "3.4.0").
std::string CeresVersion();
std::string EigenVersion();

// Calibrates `model` on the observations of `data` (whose layout must be the model's) from
// `start` (the nominal parameters when empty). Throws std::invalid_argument on shape errors or
// invalid options; numerical trouble is reported in the summary. options.measurement is not
// used here: it is what built `data` (MakeMeasurementSet).
CalibrationSummary Calibrate(const KinematicModel& model, const MeasurementSet& data,
                             const CalibratorOptions& options,
                             const Eigen::VectorXd& start = Eigen::VectorXd());
// Position-only form: q m x n [rad], measured m x 3 [mm] (tool point 1).
CalibrationSummary Calibrate(const KinematicModel& model, const Eigen::MatrixXd& q,
                             const Eigen::MatrixXd& measured, const CalibratorOptions& options,
                             const Eigen::VectorXd& start = Eigen::VectorXd());

// Parameter standard deviations sigma sqrt(diag((J_f^T J_f)^-1)) of the free parameters at
// `params` (0 for fixed ones); false with a message when J_f^T J_f is singular or dof <= 0.
bool ParameterStddev(const KinematicModel& model, const Eigen::VectorXd& params,
                     const MeasurementSet& data, const std::vector<bool>& is_fixed, double cost,
                     Eigen::VectorXd* stddev, std::string* message);

}  // namespace idcal

#endif  // IDCAL_CALIBRATION_CALIBRATOR_H_

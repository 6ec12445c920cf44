#include "idcal/calibration/calibrator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include <ceres/ceres.h>
#include <ceres/version.h>
#include <Eigen/Eigenvalues>

#include "idcal/core/error.h"
#include "idcal/core/fields.h"

namespace idcal {

const char* LossKindToString(LossKind kind) {
  switch (kind) {
    case LossKind::kNone:
      return "none";
    case LossKind::kHuber:
      return "huber";
    case LossKind::kCauchy:
      return "cauchy";
    case LossKind::kSoftL1:
      return "soft_l1";
  }
  return "?";
}

bool StringToLossKind(const std::string& value, LossKind* kind) {
  for (LossKind k : {LossKind::kNone, LossKind::kHuber, LossKind::kCauchy, LossKind::kSoftL1}) {
    if (value == LossKindToString(k)) {
      *kind = k;
      return true;
    }
  }
  return false;
}

const EnumNames<LinearSolverKind>& LinearSolverKindNames() {
  static const EnumNames<LinearSolverKind> names = {
      {LinearSolverKind::kDenseQr, "dense_qr"},
      {LinearSolverKind::kDenseNormalCholesky, "dense_normal_cholesky"},
      {LinearSolverKind::kSparseCholesky, "sparse_cholesky"}};
  return names;
}

const EnumNames<TrustRegionKind>& TrustRegionKindNames() {
  static const EnumNames<TrustRegionKind> names = {
      {TrustRegionKind::kLevenbergMarquardt, "levenberg_marquardt"},
      {TrustRegionKind::kDogleg, "dogleg"}};
  return names;
}

const char* LinearSolverKindToString(LinearSolverKind kind) {
  return EnumToName(LinearSolverKindNames(), kind).c_str();
}

bool StringToLinearSolverKind(const std::string& value, LinearSolverKind* kind) {
  return NameToEnum(LinearSolverKindNames(), value, kind);
}

LossOptions ParseLossSpec(const std::string& spec) {
  LossOptions loss;
  const size_t colon = spec.find(':');
  const std::string kind = spec.substr(0, colon);
  if (!StringToLossKind(kind, &loss.kind)) {
    throw InputError("loss: unknown kind '" + kind + "' (valid: none, huber, cauchy, soft_l1)");
  }
  if (colon != std::string::npos) {
    const std::string value = spec.substr(colon + 1);
    char* end = nullptr;
    loss.scale = std::strtod(value.c_str(), &end);
    if (value.empty() || *end != '\0' || !std::isfinite(loss.scale) || loss.scale <= 0) {
      throw InputError("loss: scale '" + value + "' is not a positive number");
    }
    if (loss.kind == LossKind::kNone) {
      throw InputError("loss: 'none' takes no scale");
    }
  }
  return loss;
}

std::string LossSpecToString(const LossOptions& loss) {
  if (loss.kind == LossKind::kNone) return "none";
  return std::string(LossKindToString(loss.kind)) + ":" + ParamValueToString(ParamValue(loss.scale));
}

void CalibratorOptions::DeclareFields(FieldVisitor* v) {
  VisitAsText(v, Field("loss", "robust loss of each pose's residual norm; S = residual scale [mm]"),
              &loss, LossSpecToString, ParseLossSpec, "none, huber:S, cauchy:S, soft_l1:S");
  VisitEnum(v, Field("solver", "linear solver: dense_qr (Eigen, the most robust), "
                               "dense_normal_cholesky (Eigen on J^T J: fast for thousands of "
                               "poses), sparse_cholesky (SuiteSparse)"),
            LinearSolverKindNames(), &linear_solver);
  VisitEnum(v, Field("trust_region", "trust-region strategy: levenberg_marquardt, or dogleg "
                                     "(Powell; fewer Jacobian evaluations on long, flat valleys)"),
            TrustRegionKindNames(), &trust_region);
  v->Visit(Field("max_iterations", "Levenberg-Marquardt iteration limit").Range(1, 100000),
           &max_iterations);
  v->Visit(Field("function_tolerance", "Ceres: stop when the relative cost change is below")
               .Min(0).Below(1),
           &function_tolerance);
  v->Visit(Field("gradient_tolerance", "Ceres: stop when the scaled gradient is below")
               .Min(0).Below(1),
           &gradient_tolerance);
  v->Visit(Field("parameter_tolerance", "Ceres: stop when the relative step is below")
               .Min(0).Below(1),
           &parameter_tolerance);
  v->Visit(Field("roundoff_rejections",
                 "stop after this many consecutive steps rejected with |cost change| <= 1e-12 "
                 "cost (the round-off of the cost; the parameters stay at the last accepted "
                 "step); 0 = only the tolerances")
               .Range(0, 1000),
           &roundoff_rejections);
  v->Visit(Field("solver_threads", "threads Ceres uses for one calibration").Range(1, 256),
           &num_threads);
  v->Visit(Field("covariance", "standard deviations of the identified parameters "
                               "(sigma^2 (J^T J)^-1 of the free ones) where they are reported"),
           &compute_covariance);
  identifiability.DeclareFields(v);
  v->Section(Field("prior", "ridge toward the nominal link and error-term parameters in "
                            "normalised units (unit-norm Jacobian columns)"),
             FieldsOf(&prior));
  measurement.DeclareFields(v);
}

void PriorOptions::DeclareFields(FieldVisitor* v) {
  v->Visit(Field("weight", "ridge weight lambda (0 = none); compares with the squared singular "
                           "values of the unit-column Jacobian")
               .Min(0),
           &weight);
}

bool CalibratorOptions::IsValid(std::string* error) const {
  const std::string message = ValidateObject(*this);
  if (error != nullptr) *error = message.empty() ? "" : "CalibratorOptions: " + message;
  return message.empty();
}

namespace {

std::unique_ptr<ceres::LossFunction> MakeLoss(const LossOptions& loss) {
  switch (loss.kind) {
    case LossKind::kNone:
      return nullptr;
    case LossKind::kHuber:
      return std::make_unique<ceres::HuberLoss>(loss.scale);
    case LossKind::kCauchy:
      return std::make_unique<ceres::CauchyLoss>(loss.scale);
    case LossKind::kSoftL1:
      return std::make_unique<ceres::SoftLOneLoss>(loss.scale);
  }
  return nullptr;
}

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Ends the solve once `limit` consecutive steps were rejected with a cost change at the
// round-off of the cost (CalibratorOptions::roundoff_rejections).
class RoundoffStop final : public ceres::IterationCallback {
 public:
  explicit RoundoffStop(int limit) : limit_(limit) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    if (s.iteration == 0) return ceres::SOLVER_CONTINUE;
    const bool roundoff = !s.step_is_successful && std::abs(s.cost_change) <= 1e-12 * s.cost;
    run_ = roundoff ? run_ + 1 : 0;
    if (run_ < limit_) return ceres::SOLVER_CONTINUE;
    stopped_ = true;
    return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
  }
  bool stopped() const { return stopped_; }

 private:
  int limit_;
  int run_ = 0;
  bool stopped_ = false;
};

}  // namespace

namespace {

// The residual of one pose over the free parameters only.
class FreeParameterResidual final : public ceres::CostFunction {
 public:
  FreeParameterResidual(std::shared_ptr<const KinematicModel> model, PoseObservation observation,
                        std::shared_ptr<const Eigen::VectorXd> frozen,
                        std::shared_ptr<const std::vector<int>> free)
      : model_(std::move(model)),
        observation_(std::move(observation)),
        frozen_(std::move(frozen)),
        free_(std::move(free)) {
    set_num_residuals(model_->Layout().NumResiduals());
    mutable_parameter_block_sizes()->push_back(static_cast<int>(free_->size()));
  }

  bool Evaluate(double const* const* blocks, double* residuals, double** jacobians) const override {
    thread_local std::vector<double> full, jacobian;
    full.assign(frozen_->data(), frozen_->data() + frozen_->size());
    const std::vector<int>& free = *free_;
    for (size_t c = 0; c < free.size(); ++c) full[free[c]] = blocks[0][c];
    const bool want = jacobians != nullptr && jacobians[0] != nullptr;
    const int n = model_->NumParameters();
    if (want) jacobian.resize(static_cast<size_t>(num_residuals()) * n);
    model_->Evaluate(full.data(), observation_, residuals, want ? jacobian.data() : nullptr);
    if (want) {
      const int f = static_cast<int>(free.size());
      for (int r = 0; r < num_residuals(); ++r) {
        for (int c = 0; c < f; ++c) jacobians[0][r * f + c] = jacobian[r * n + free[c]];
      }
    }
    return true;
  }

 private:
  std::shared_ptr<const KinematicModel> model_;
  PoseObservation observation_;
  std::shared_ptr<const Eigen::VectorXd> frozen_;
  std::shared_ptr<const std::vector<int>> free_;
};

// The prior's residuals  sqrt(weight) |J_j| (theta_j - theta0_j)  over the free block.
class PriorResidual final : public ceres::CostFunction {
 public:
  PriorResidual(std::vector<int> columns, std::vector<double> scales, std::vector<double> centre,
                int num_free)
      : columns_(std::move(columns)), scales_(std::move(scales)), centre_(std::move(centre)) {
    set_num_residuals(static_cast<int>(columns_.size()));
    mutable_parameter_block_sizes()->push_back(num_free);
  }

  bool Evaluate(double const* const* blocks, double* residuals, double** jacobians) const override {
    const int rows = num_residuals(), f = parameter_block_sizes()[0];
    for (int r = 0; r < rows; ++r) residuals[r] = scales_[r] * (blocks[0][columns_[r]] - centre_[r]);
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      std::fill(jacobians[0], jacobians[0] + rows * f, 0.0);
      for (int r = 0; r < rows; ++r) jacobians[0][r * f + columns_[r]] = scales_[r];
    }
    return true;
  }

 private:
  std::vector<int> columns_;  // positions in the free block
  std::vector<double> scales_, centre_;
};

// Whether parameter k is one the prior pulls: not the base correction, not the tool block.
bool PriorApplies(const KinematicModel& model, int k) {
  const std::string& name = model.Parameters()[k].name;
  if (name.rfind("base_", 0) == 0) return false;
  const int tool = model.ToolPointIndex(0);
  if (k >= tool && k < tool + 3 * model.Layout().points) return false;
  const int rotation = model.ToolRotationIndex();
  return !(rotation >= 0 && k >= rotation && k < rotation + 3);
}

}  // namespace

bool ParameterStddev(const KinematicModel& model, const Eigen::VectorXd& params,
                     const MeasurementSet& data, const std::vector<bool>& is_fixed, double cost,
                     Eigen::VectorXd* stddev, std::string* message) {
  const int n = model.NumParameters();
  *stddev = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::quiet_NaN());
  std::vector<int> free;
  for (int k = 0; k < n; ++k) {
    if (!is_fixed[k]) free.push_back(k);
  }
  const int rows = data.layout.NumResiduals() * data.NumPoses();
  const int dof = rows - static_cast<int>(free.size());
  if (dof <= 0) {
    *message = "no degrees of freedom left for a residual variance";
    return false;
  }
  // Gram matrix of the free columns, accumulated pose by pose.
  const Eigen::MatrixXd gram_all = IdentificationGram(model, params, data);
  const int f = static_cast<int>(free.size());
  const Eigen::MatrixXd gram = gram_all(free, free);
  // Scale to unit diagonal (columns of unit norm) before inverting.
  Eigen::VectorXd scale(f);
  for (int c = 0; c < f; ++c) {
    if (!(gram(c, c) > 0)) {
      *message = "parameter '" + model.Parameters()[free[c]].name + "' has no effect on the residuals";
      return false;
    }
    scale(c) = 1.0 / std::sqrt(gram(c, c));
  }
  const Eigen::MatrixXd scaled = scale.asDiagonal() * gram * scale.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(scaled);
  const Eigen::VectorXd lambda = eigen.eigenvalues();
  if (eigen.info() != Eigen::Success || !(lambda(0) > 1e-14 * lambda(f - 1))) {
    *message = "the free parameters' normal matrix is singular (condition " +
               std::to_string(lambda(f - 1) / std::max(lambda(0), 0.0)) + ")";
    return false;
  }
  const Eigen::MatrixXd inverse =
      eigen.eigenvectors() * lambda.cwiseInverse().asDiagonal() * eigen.eigenvectors().transpose();
  const double sigma2 = 2.0 * cost / dof;
  for (int k = 0; k < n; ++k) {
    if (is_fixed[k]) (*stddev)(k) = 0.0;
  }
  for (int c = 0; c < f; ++c) {
    (*stddev)(free[c]) = std::sqrt(std::max(0.0, inverse(c, c) * sigma2)) * scale(c);
  }
  message->clear();
  return true;
}

CalibrationSummary Calibrate(const KinematicModel& model, const Eigen::MatrixXd& q,
                             const Eigen::MatrixXd& measured, const CalibratorOptions& options,
                             const Eigen::VectorXd& start) {
  if (q.cols() != model.NumJoints() || measured.cols() != 3 || q.rows() != measured.rows() ||
      q.rows() == 0) {
    throw std::invalid_argument("Calibrate: need m x " + std::to_string(model.NumJoints()) +
                                " joints and m x 3 measurements with m > 0");
  }
  return Calibrate(model, MeasurementSet::Positions(q, measured), options, start);
}

CalibrationSummary Calibrate(const KinematicModel& model, const MeasurementSet& data,
                             const CalibratorOptions& options, const Eigen::VectorXd& start) {
  const auto t0 = std::chrono::steady_clock::now();
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  const int n = model.NumParameters();
  data.Check();
  if (data.q.cols() != model.NumJoints() || data.layout != model.Layout()) {
    throw std::invalid_argument("Calibrate: model '" + model.Name() + "' takes " +
                                std::to_string(model.NumJoints()) + " joints and " +
                                std::to_string(model.Layout().points) + " tool points" +
                                (model.Layout().orientation ? " with orientation" : "") +
                                "; the measurements differ");
  }
  if (start.size() != 0 && start.size() != n) {
    throw std::invalid_argument("Calibrate: start has the wrong size");
  }

  CalibrationSummary summary;
  summary.start = start.size() == 0 ? model.NominalParameters() : start;
  summary.identifiability =
      AnalyzeIdentifiability(model, summary.start, data, options.identifiability);
  summary.is_fixed.assign(n, false);
  for (int k : summary.identifiability.fixed) summary.is_fixed[k] = true;
  summary.parameters = summary.start;

  std::unique_ptr<ceres::LossFunction> loss = MakeLoss(options.loss);
  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  // The solver sees only the free parameters (a block of their values); the fixed ones stay at
  // the start inside each residual. Cheaper than a SubsetManifold, which multiplies every
  // residual's full Jacobian by the manifold's.
  const std::vector<int>& free = summary.identifiability.free;
  Eigen::VectorXd free_values(static_cast<Eigen::Index>(free.size()));
  for (size_t c = 0; c < free.size(); ++c) free_values(c) = summary.start(free[c]);
  auto frozen = std::make_shared<const Eigen::VectorXd>(summary.start);
  auto free_shared = std::make_shared<const std::vector<int>>(free);
  const std::shared_ptr<const KinematicModel> shared = model.Clone();
  double* params = free_values.data();
  if (!free.empty()) {
    for (int i = 0; i < data.NumPoses(); ++i) {
      problem.AddResidualBlock(new FreeParameterResidual(shared, data.Observation(i), frozen, free_shared),
                               loss.get(), params);
    }
  }

  if (options.prior.weight > 0 && !free.empty()) {
    const Eigen::VectorXd& gram = summary.identifiability.gram_diagonal;  // at the start
    std::vector<int> columns;
    std::vector<double> scales, centre;
    for (size_t c = 0; c < free.size(); ++c) {
      if (!PriorApplies(model, free[c])) continue;
      columns.push_back(static_cast<int>(c));
      scales.push_back(std::sqrt(options.prior.weight * std::max(0.0, gram(free[c]))));
      centre.push_back(summary.start(free[c]));
    }
    if (!columns.empty()) {
      problem.AddResidualBlock(new PriorResidual(columns, scales, centre, static_cast<int>(free.size())),
                               nullptr, params);
    }
  }

  ceres::Solver::Options solver_options;
  solver_options.minimizer_type = ceres::TRUST_REGION;
  solver_options.trust_region_strategy_type =
      options.trust_region == TrustRegionKind::kDogleg ? ceres::DOGLEG : ceres::LEVENBERG_MARQUARDT;
  if (options.linear_solver == LinearSolverKind::kDenseQr) {
    solver_options.linear_solver_type = ceres::DENSE_QR;
  } else if (options.linear_solver == LinearSolverKind::kDenseNormalCholesky) {
    solver_options.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  } else {
    solver_options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    solver_options.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  }
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.function_tolerance = options.function_tolerance;
  solver_options.gradient_tolerance = options.gradient_tolerance;
  solver_options.parameter_tolerance = options.parameter_tolerance;
  solver_options.num_threads = options.num_threads;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;
  RoundoffStop roundoff_stop(options.roundoff_rejections);
  if (options.roundoff_rejections > 0) solver_options.callbacks.push_back(&roundoff_stop);
  if (!solver_options.IsValid(&error)) throw std::invalid_argument("Ceres: " + error);

  ceres::Solver::Summary ceres_summary;
  if (!free.empty()) ceres::Solve(solver_options, &problem, &ceres_summary);
  for (size_t c = 0; c < free.size(); ++c) summary.parameters(free[c]) = free_values(c);
  summary.usable = (free.empty() || ceres_summary.IsSolutionUsable()) && summary.parameters.allFinite();
  summary.converged = ceres_summary.termination_type == ceres::CONVERGENCE || roundoff_stop.stopped();
  summary.message = free.empty()            ? "no free parameter"
                    : roundoff_stop.stopped() ? "Round-off convergence: " +
                                                   std::to_string(options.roundoff_rejections) +
                                                   " consecutive steps rejected with |cost change| "
                                                   "<= 1e-12 cost"
                                             : ceres_summary.message;
  summary.iterations = std::max(0, static_cast<int>(ceres_summary.iterations.size()) - 1);
  summary.initial_cost = ceres_summary.initial_cost;
  summary.final_cost = ceres_summary.final_cost;
  summary.seconds = ceres_summary.total_time_in_seconds;

  if (options.compute_covariance && summary.usable) {
    summary.covariance_ok = ParameterStddev(model, summary.parameters, data, summary.is_fixed,
                                            summary.final_cost, &summary.stddev,
                                            &summary.covariance_message);
  } else {
    summary.stddev = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::quiet_NaN());
    summary.covariance_message = options.compute_covariance ? "solution not usable" : "not requested";
  }
  summary.total_seconds = SecondsSince(t0);
  return summary;
}

std::string CeresVersion() { return CERES_VERSION_STRING; }

std::string EigenVersion() {
  return std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
         std::to_string(EIGEN_MINOR_VERSION);
}

}  // namespace idcal

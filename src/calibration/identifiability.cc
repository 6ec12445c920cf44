#include "idcal/calibration/identifiability.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "idcal/core/error.h"
#include "idcal/core/fields.h"

namespace idcal {

void IdentifiabilityOptions::DeclareFields(FieldVisitor* v) {
  v->Visit(Field("zero_column_tolerance", "a Jacobian column below this times the largest column "
                                          "norm counts as zero")
               .Above(0).Below(1),
           &zero_column_tolerance);
  v->Visit(Field("rank_tolerance", "identifiability: singular values below this times the "
                                   "largest count as zero")
               .Above(0).Below(1),
           &rank_tolerance);
  v->Visit(Field("fix", "parameters to hold fixed besides the unidentifiable ones (by name)"),
           &force_fixed);
}

bool IdentifiabilityOptions::IsValid(std::string* error) const {
  const std::string message = ValidateObject(*this);
  if (error != nullptr) *error = message.empty() ? "" : "IdentifiabilityOptions: " + message;
  return message.empty();
}

Eigen::MatrixXd StackedPositionJacobian(const KinematicModel& model,
                                        const Eigen::VectorXd& params, const Eigen::MatrixXd& q) {
  Eigen::MatrixXd jacobian(3 * q.rows(), model.NumParameters());
  for (Eigen::Index i = 0; i < q.rows(); ++i) {
    jacobian.middleRows(3 * i, 3) = model.PositionJacobian(params, q.row(i).transpose());
  }
  return jacobian;
}

namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Calls visit(i, J_i) with the residual Jacobian of every pose.
template <typename Visit>
void ForEachPoseJacobian(const KinematicModel& model, const Eigen::VectorXd& params,
                         const MeasurementSet& data, Visit visit) {
  data.Check();
  if (params.size() != model.NumParameters() || data.q.cols() != model.NumJoints() ||
      data.layout != model.Layout()) {
    throw std::invalid_argument("identification Jacobian: the parameters or measurements do not "
                                "fit model '" + model.Name() + "'");
  }
  const int rows = model.Layout().NumResiduals();
  RowMajor jacobian(rows, model.NumParameters());
  Eigen::VectorXd residual(rows);
  for (int i = 0; i < data.NumPoses(); ++i) {
    model.Evaluate(params.data(), data.Observation(i), residual.data(), jacobian.data());
    visit(i, jacobian);
  }
}

// Smallest eigenvalue of the symmetric matrix.
double SmallestEigenvalue(const Eigen::MatrixXd& m) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m, Eigen::EigenvaluesOnly).eigenvalues()(0);
}

// Singular values (descending) from the eigenvalues of a Gram matrix.
Eigen::VectorXd SingularValuesOfGram(const Eigen::MatrixXd& gram) {
  const Eigen::VectorXd lambda =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(gram, Eigen::EigenvaluesOnly).eigenvalues();
  Eigen::VectorXd s(lambda.size());
  for (Eigen::Index k = 0; k < lambda.size(); ++k) {
    s(k) = std::sqrt(std::max(0.0, lambda(lambda.size() - 1 - k)));
  }
  return s;
}

// The greedy rule's test  lambda_min(G[kept + c]) > floor2  without an eigendecomposition per
// candidate: the kept block already passed, so G[kept] - floor2 I is positive definite and the
// bordered matrix minus floor2 I is positive definite exactly when its Schur complement
//   g_cc - floor2 - b^T (G[kept] - floor2 I)^-1 b,   b = G[kept, c],
// is positive (Haynsworth inertia additivity). L, the Cholesky factor of G[kept] - floor2 I, grows
// by one row per kept column: O(k^2) per candidate instead of O(k^3). Where the complement is
// within round-off of zero the eigenvalue decides, as it always did, and L is refactorised; if
// that fails (the kept block only just passed) every later candidate takes the eigenvalue path.
void GreedyIndependentColumns(const Eigen::MatrixXd& gram, double floor2,
                              const std::vector<int>& priority, const std::vector<bool>& forced,
                              const Eigen::VectorXd& scale, std::vector<bool>* is_free) {
  const int n = static_cast<int>(gram.rows());
  std::vector<int> kept;
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(n, n);
  bool eigen_only = false;
  Eigen::VectorXd w(n);
  for (int index : priority) {
    if (forced[index] || scale(index) == 0) continue;
    const int k = static_cast<int>(kept.size());
    bool keep = false, decided = false;
    double complement = 0;
    if (!eigen_only) {
      double norm2 = 0;
      for (int r = 0; r < k; ++r) {
        double v = gram(kept[r], index);
        for (int c = 0; c < r; ++c) v -= L(r, c) * w(c);
        w(r) = v / L(r, r);
        norm2 += w(r) * w(r);
      }
      complement = gram(index, index) - floor2 - norm2;
      // Round-off of the complement grows with |w|^2 (a nearly singular kept block).
      if (std::abs(complement) > 1e-9 * (1.0 + norm2)) {
        keep = complement > 0;
        decided = true;
      }
    }
    if (!decided) {
      std::vector<int> trial = kept;
      trial.push_back(index);
      keep = SmallestEigenvalue(gram(trial, trial)) > floor2;
    }
    if (!keep) continue;
    kept.push_back(index);
    (*is_free)[index] = true;
    if (eigen_only) continue;
    if (decided) {
      for (int c = 0; c < k; ++c) L(k, c) = w(c);
      L(k, k) = std::sqrt(complement);
    } else {
      const Eigen::MatrixXd shifted =
          gram(kept, kept) - floor2 * Eigen::MatrixXd::Identity(k + 1, k + 1);
      const Eigen::LLT<Eigen::MatrixXd> llt(shifted);
      if (llt.info() != Eigen::Success) {
        eigen_only = true;
      } else {
        L.topLeftCorner(k + 1, k + 1) = llt.matrixL();
      }
    }
  }
}

}  // namespace

Eigen::MatrixXd StackedJacobian(const KinematicModel& model, const Eigen::VectorXd& params,
                                const MeasurementSet& data) {
  const int rows = model.Layout().NumResiduals();
  Eigen::MatrixXd out(rows * data.NumPoses(), model.NumParameters());
  ForEachPoseJacobian(model, params, data,
                      [&](int i, const RowMajor& j) { out.middleRows(rows * i, rows) = j; });
  return out;
}

Eigen::MatrixXd IdentificationGram(const KinematicModel& model, const Eigen::VectorXd& params,
                                   const MeasurementSet& data) {
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(model.NumParameters(), model.NumParameters());
  ForEachPoseJacobian(model, params, data, [&](int, const RowMajor& j) {
    gram.selfadjointView<Eigen::Lower>().rankUpdate(j.transpose());
  });
  return gram.selfadjointView<Eigen::Lower>();
}

IdentifiabilityReport AnalyzeIdentifiability(const KinematicModel& model,
                                             const Eigen::VectorXd& params,
                                             const Eigen::MatrixXd& q,
                                             const IdentifiabilityOptions& options) {
  if (q.rows() == 0) throw std::invalid_argument("AnalyzeIdentifiability: no poses");
  MeasurementSet data;
  data.layout = model.Layout();
  data.q = q;
  data.points.assign(data.layout.points, Eigen::MatrixXd::Zero(q.rows(), 3));
  if (data.layout.orientation) {
    data.rotations.assign(q.rows(), Eigen::Matrix3d::Identity());
    data.rotation_weights = Eigen::VectorXd::Zero(q.rows());
  }
  return AnalyzeIdentifiability(model, params, data, options);
}

IdentifiabilityReport AnalyzeIdentifiability(const KinematicModel& model,
                                             const Eigen::VectorXd& params,
                                             const MeasurementSet& data,
                                             const IdentifiabilityOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  if (data.NumPoses() == 0) throw std::invalid_argument("AnalyzeIdentifiability: no poses");
  const int n = model.NumParameters();
  std::vector<bool> forced(n, false);
  for (const std::string& name : options.force_fixed) {
    const int index = model.FindParameter(name);
    if (index < 0) {
      throw InputError("calibration.fix: cannot fix '" + name + "': model '" + model.Name() +
                       "' has no such parameter");
    }
    forced[index] = true;
  }

  // Columns scaled to unit norm; a column whose norm is below zero_column_tolerance times the
  // largest is round-off (e.g. the derivative along a normalised direction, zero in exact
  // arithmetic) and is set to zero rather than blown up to unit length.
  const Eigen::MatrixXd raw = IdentificationGram(model, params, data);
  const Eigen::VectorXd norms = raw.diagonal().cwiseMax(0.0).cwiseSqrt();
  const double largest = norms.maxCoeff();
  Eigen::VectorXd scale(n);
  for (int c = 0; c < n; ++c) {
    scale(c) = norms(c) > options.zero_column_tolerance * largest ? 1.0 / norms(c) : 0.0;
  }
  const Eigen::MatrixXd gram = scale.asDiagonal() * raw * scale.asDiagonal();

  IdentifiabilityReport report;
  report.num_parameters = n;
  report.num_poses = data.NumPoses();
  report.gram_diagonal = raw.diagonal();
  report.singular_values = SingularValuesOfGram(gram);
  const double s1 = report.singular_values.size() > 0 ? report.singular_values(0) : 0.0;
  for (Eigen::Index k = 0; k < report.singular_values.size(); ++k) {
    if (report.singular_values(k) > options.rank_tolerance * s1) ++report.rank;
  }

  // Greedy selection in priority order: a candidate is kept when the smallest singular value of
  // the kept columns plus the candidate stays above rank_tolerance * s_1 (s_1 of all columns).
  // Squared singular values are the eigenvalues of the Gram matrix, exact enough for relative
  // tolerances well above sqrt(machine epsilon).
  const double floor = options.rank_tolerance * s1;
  std::vector<bool> is_free(n, false);
  GreedyIndependentColumns(gram, floor * floor, model.IdentificationPriority(), forced, scale,
                           &is_free);
  for (int k = 0; k < n; ++k) (is_free[k] ? report.free : report.fixed).push_back(k);

  const int f = static_cast<int>(report.free.size());
  if (f > 0) {
    const Eigen::VectorXd s = SingularValuesOfGram(gram(report.free, report.free));
    const double s_max = s(0), s_min = s(s.size() - 1);
    double log_sum = 0;
    for (Eigen::Index k = 0; k < s.size(); ++k) log_sum += std::log(s(k));
    report.condition_number = s_min > 0 ? s_max / s_min : INFINITY;
    report.o1 = std::exp(log_sum / static_cast<double>(s.size())) / std::sqrt(data.NumPoses());
    report.o2 = s_max > 0 ? s_min / s_max : 0.0;
    report.o3 = s_min;
    report.o4 = s_max > 0 ? s_min * s_min / s_max : 0.0;
  }
  return report;
}

JsonValue ToJson(const KinematicModel& model, const IdentifiabilityReport& report) {
  JsonValue fixed = JsonValue::Array();
  for (int k : report.fixed) fixed.Push(model.Parameters()[k].name);
  std::vector<double> singular(report.singular_values.data(),
                               report.singular_values.data() + report.singular_values.size());
  JsonValue out = JsonValue::Object();
  out.Set("parameters", report.num_parameters);
  out.Set("rank", report.rank);
  out.Set("free", static_cast<int>(report.free.size()));
  out.Set("condition_number", report.condition_number);
  out.Set("o1", report.o1);
  out.Set("o2", report.o2);
  out.Set("o3", report.o3);
  out.Set("o4", report.o4);
  out.Set("fixed", fixed);
  out.Set("singular_values", JsonValue::NumberArray(singular));
  return out;
}

}  // namespace idcal

#include "idcal/calibration/campaign_selection.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Cholesky>

#include "idcal/core/error.h"
#include "idcal/core/stopwatch.h"
#include "pose_rows.h"

namespace idcal {
namespace {

constexpr int kMaxWorkspace = 1000;

// At most kMaxWorkspace rows of w, evenly spaced.
Eigen::MatrixXd Thin(const Eigen::MatrixXd& w) {
  if (w.rows() <= kMaxWorkspace) return w;
  Eigen::MatrixXd out(kMaxWorkspace, w.cols());
  for (int i = 0; i < kMaxWorkspace; ++i) {
    out.row(i) = w.row(static_cast<Eigen::Index>(static_cast<double>(i) * w.rows() / kMaxWorkspace));
  }
  return out;
}

// The residual part: a Gaussian process over the scaled joints of the workspace (columns
// [0, R)) and the candidates ([R, R + C)), its posterior kept as K - F^T F with one row of F per
// measured pose, plus the workspace-candidate covariances and both variances.
class ResidualProcess {
 public:
  ResidualProcess(const Eigen::MatrixXd& points, int num_workspace, double s2, double l,
                  double noise2)
      : z_(points), r_(num_workspace), s2_(s2), l2_(l * l), noise2_(noise2) {
    const Eigen::Index n = z_.rows();
    var_ = Eigen::VectorXd::Constant(n, s2_);
    cov_rc_.resize(r_, n - r_);
    for (Eigen::Index c = r_; c < n; ++c) cov_rc_.col(c - r_) = Kernel(z_.row(c)).head(r_);
  }

  // The measured poses (scaled joints, rows) enter the posterior.
  void Condition(const Eigen::MatrixXd& measured) {
    if (measured.rows() == 0 || s2_ <= 0) return;
    Eigen::MatrixXd K(measured.rows(), measured.rows());
    Eigen::MatrixXd Kx(measured.rows(), z_.rows());
    for (Eigen::Index i = 0; i < measured.rows(); ++i) {
      Kx.row(i) = Kernel(measured.row(i)).transpose();
      for (Eigen::Index j = 0; j < measured.rows(); ++j) {
        K(i, j) = s2_ * std::exp(-0.5 * (measured.row(i) - measured.row(j)).squaredNorm() / l2_);
      }
      K(i, i) += noise2_;
    }
    const Eigen::LLT<Eigen::MatrixXd> llt(K);
    F_ = llt.matrixL().solve(Kx);
    var_ -= F_.colwise().squaredNorm().transpose();
    cov_rc_ -= F_.leftCols(r_).transpose() * F_.rightCols(z_.rows() - r_);
  }

  // Mean reduction of the workspace variance by measuring candidate c, for every c.
  Eigen::VectorXd Gains() const {
    const Eigen::Index c = z_.rows() - r_;
    if (s2_ <= 0) return Eigen::VectorXd::Zero(c);
    Eigen::VectorXd out(c);
    for (Eigen::Index j = 0; j < c; ++j) {
      out(j) = cov_rc_.col(j).squaredNorm() / (var_(r_ + j) + noise2_) / static_cast<double>(r_);
    }
    return out;
  }

  // Candidate c measured: the rank-one update of the posterior.
  void Add(Eigen::Index c) {
    if (s2_ <= 0) return;
    const Eigen::Index col = r_ + c;
    Eigen::VectorXd f = Kernel(z_.row(col));
    if (F_.rows() > 0) f -= F_.transpose() * F_.col(col);
    f /= std::sqrt(var_(col) + noise2_);
    var_ -= f.cwiseAbs2();
    cov_rc_ -= f.head(r_) * f.tail(z_.rows() - r_).transpose();
    F_.conservativeResize(F_.rows() + 1, z_.rows());
    F_.row(F_.rows() - 1) = f.transpose();
  }

  double WorkspaceVariance() const { return s2_ <= 0 ? 0.0 : var_.head(r_).mean(); }

 private:
  Eigen::VectorXd Kernel(const Eigen::RowVectorXd& x) const {
    return s2_ * (-0.5 * (z_.rowwise() - x).rowwise().squaredNorm().array() / l2_).exp();
  }

  Eigen::MatrixXd z_;
  Eigen::Index r_;
  double s2_, l2_, noise2_;
  Eigen::VectorXd var_;     // posterior variance of every point
  Eigen::MatrixXd cov_rc_;  // posterior covariance workspace x candidates
  Eigen::MatrixXd F_;       // posterior = K - F^T F
};

}  // namespace

double ResidualStdBeyondNoise(const GeometricFit& fit, const PoseDataset& poses, double noise_mm) {
  const double rms2 = fit.Residuals(poses).squaredNorm() / (3.0 * poses.NumPoses());
  return std::sqrt(std::max(0.0, rms2 - noise_mm * noise_mm));
}

PipelineSelectionResult SelectPosesForPipeline(const KinematicModel& model,
                                               const Eigen::VectorXd& params,
                                               const Eigen::MatrixXd& q,
                                               const Eigen::MatrixXd& measured,
                                               const Eigen::MatrixXd& workspace,
                                               const PipelineSelectionOptions& options) {
  const Stopwatch stopwatch;
  internal::CheckJointMatrix(model, q, "next poses", "candidates");
  internal::CheckJointMatrix(model, measured, "next poses", "measured poses");
  internal::CheckJointMatrix(model, workspace, "next poses", "workspace poses");
  if (options.count < 1 || options.count > q.rows()) {
    throw InputError("next poses: cannot choose " + std::to_string(options.count) + " of " +
                     std::to_string(q.rows()) + " candidates");
  }
  if (workspace.rows() == 0) throw InputError("next poses: the workspace has no poses");
  if (!(options.noise_mm > 0) || !(options.residual_std_mm >= 0) || !(options.length_scale > 0) ||
      !(options.prior_weight > 0)) {
    throw InputError("next poses: noise, length scale and prior weight must be > 0, the "
                     "residual std-dev >= 0");
  }
  const Eigen::MatrixXd w = Thin(workspace);
  const Eigen::Index C = q.rows(), R = w.rows();
  const double noise2 = options.noise_mm * options.noise_mm;

  // Geometry: Sigma over the pool-scaled free parameters.
  std::vector<int> free;
  Eigen::VectorXd scale;
  internal::PoolScaling(model, params, q, options.identifiability, &free, &scale);
  const Eigen::Index f = static_cast<Eigen::Index>(free.size());
  const Eigen::MatrixXd Ac = internal::ScaledRows(model, params, q, free, scale);
  const Eigen::MatrixXd Ar = internal::ScaledRows(model, params, w, free, scale);
  const Eigen::MatrixXd S_ref = Ar.transpose() * Ar / static_cast<double>(3 * R);
  // A prior of prior_weight times the information an average candidate gives each parameter
  // (the columns have unit norm over the candidates).
  Eigen::MatrixXd H = Eigen::MatrixXd::Identity(f, f) * options.prior_weight /
                      (static_cast<double>(C) * noise2);
  if (measured.rows() > 0) {
    const Eigen::MatrixXd Am = internal::ScaledRows(model, params, measured, free, scale);
    H += Am.transpose() * Am / noise2;
  }
  Eigen::MatrixXd sigma = H.ldlt().solve(Eigen::MatrixXd::Identity(f, f));

  // Residual: the process over the scaled joints of workspace and candidates.
  Eigen::MatrixXd all(R + C, q.cols());
  all << w, q;
  Eigen::VectorXd range = all.colwise().maxCoeff() - all.colwise().minCoeff();
  for (Eigen::Index j = 0; j < range.size(); ++j) range(j) = range(j) > 0 ? range(j) : 1.0;
  const auto scaled = [&](const Eigen::MatrixXd& x) -> Eigen::MatrixXd {
    return x.array().rowwise() / range.transpose().array();
  };
  ResidualProcess process(scaled(all), static_cast<int>(R),
                          options.residual_std_mm * options.residual_std_mm,
                          options.length_scale, noise2);
  process.Condition(scaled(measured));

  const auto workspace_variance = [&] { return (sigma * S_ref).trace() + process.WorkspaceVariance(); };
  PipelineSelectionResult result;
  result.workspace_poses = static_cast<int>(R);
  result.initial_std_mm = std::sqrt(std::max(0.0, workspace_variance()));
  std::vector<char> taken(static_cast<size_t>(C), 0);
  for (int k = 0; k < options.count; ++k) {
    const Eigen::MatrixXd G = Ac * sigma;                   // 3C x f
    const Eigen::MatrixXd D = Ac * (sigma * S_ref * sigma);  // 3C x f
    const Eigen::VectorXd residual_gain = process.Gains();
    Eigen::Index best = -1;
    double best_gain = -1.0;
    for (Eigen::Index c = 0; c < C; ++c) {
      if (taken[static_cast<size_t>(c)]) continue;
      const Eigen::Matrix3d B = G.middleRows(3 * c, 3) * Ac.middleRows(3 * c, 3).transpose() +
                                noise2 * Eigen::Matrix3d::Identity();
      const Eigen::Matrix3d P = D.middleRows(3 * c, 3) * Ac.middleRows(3 * c, 3).transpose();
      const double gain = B.ldlt().solve(P).trace() + residual_gain(c);
      if (gain > best_gain) {
        best_gain = gain;
        best = c;
      }
    }
    taken[static_cast<size_t>(best)] = 1;
    result.chosen.push_back(static_cast<int>(best));
    const Eigen::MatrixXd a = Ac.middleRows(3 * best, 3);
    const Eigen::Matrix3d B = a * sigma * a.transpose() + noise2 * Eigen::Matrix3d::Identity();
    const Eigen::MatrixXd sa = sigma * a.transpose();  // f x 3
    sigma -= sa * B.ldlt().solve(sa.transpose());
    process.Add(best);
    result.predicted_std_mm.push_back(std::sqrt(std::max(0.0, workspace_variance())));
  }
  result.geometry_std_mm = std::sqrt(std::max(0.0, (sigma * S_ref).trace()));
  result.residual_std_mm = std::sqrt(std::max(0.0, process.WorkspaceVariance()));
  result.seconds = stopwatch.Elapsed().wall_seconds;
  return result;
}

}  // namespace idcal

#include "idcal/calibration/pose_selection.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "idcal/core/error.h"
#include "idcal/core/random.h"
#include "pose_rows.h"

namespace idcal {

const EnumNames<PoseCriterion>& PoseCriterionNames() {
  static const EnumNames<PoseCriterion> names = {
      {PoseCriterion::kD, "d"},   {PoseCriterion::kE, "e"},   {PoseCriterion::kO1, "o1"},
      {PoseCriterion::kO2, "o2"}, {PoseCriterion::kO3, "o3"}, {PoseCriterion::kO4, "o4"},
      {PoseCriterion::kMaximin, "maximin"}};
  return names;
}

void PoseSelectionOptions::DeclareFields(FieldVisitor* v) {
  VisitEnum(v, Field("criterion", "what the chosen poses maximise (d: log det, e: smallest "
                                  "eigenvalue, o1-o4: observability indices, maximin: spread in "
                                  "joint space)"),
            PoseCriterionNames(), &criterion);
  v->Visit(Field("count", "poses to choose (besides the kept ones)").Min(1), &count);
  v->Visit(Field("exchange", "after the greedy forward selection, an exchange pass"), &exchange);
  v->Visit(Field("max_passes", "exchange passes at most").Range(1, 1000), &max_passes);
  v->Visit(Field("shortlist", "candidates scored exactly per step (e, o2-o4)").Range(1, 100000),
           &shortlist);
}

const EnumNames<PoseSampling>& PoseSamplingNames() {
  static const EnumNames<PoseSampling> names = {{PoseSampling::kUniform, "uniform"},
                                                {PoseSampling::kLatinHypercube, "lhs"}};
  return names;
}

void PoseGenerationOptions::DeclareFields(FieldVisitor* v) {
  v->Visit(Field("count", "candidates to generate inside the robot's joint limits (0 = none)")
               .Range(0, 1000000),
           &count);
  VisitEnum(v, Field("sampling", "how candidates are generated: uniform or a Latin hypercube"),
            PoseSamplingNames(), &sampling);
  v->Visit(Field("seed", "seed of the generated candidates"), &seed);
}

Eigen::MatrixXd GeneratePoses(const RobotGeometry& robot, const PoseGenerationOptions& options) {
  const int n = robot.NumJoints(), count = options.count;
  Rng rng(options.seed);
  Eigen::MatrixXd q(count, n);
  for (int j = 0; j < n; ++j) {
    const double lo = robot.LowerLimit(j), hi = robot.UpperLimit(j);
    if (options.sampling == PoseSampling::kUniform) {
      for (int i = 0; i < count; ++i) q(i, j) = rng.Uniform(lo, hi);
    } else {
      const std::vector<int> strata = rng.Permutation(count);
      for (int i = 0; i < count; ++i) {
        q(i, j) = lo + (hi - lo) * (strata[i] + rng.Uniform(0.0, 1.0)) / count;
      }
    }
  }
  return q;
}

namespace internal {

void CheckJointMatrix(const KinematicModel& model, const Eigen::MatrixXd& q, const char* caller,
                      const char* what) {
  if (q.rows() > 0 && q.cols() != model.NumJoints()) {
    throw InputError(std::string(caller) + ": the " + what + " have " + std::to_string(q.cols()) +
                     " joints, model '" + model.Name() + "' has " + std::to_string(model.NumJoints()));
  }
  if (!q.allFinite()) throw InputError(std::string(caller) + ": the " + what + " are not finite");
}

Eigen::MatrixXd ScaledRows(const KinematicModel& model, const Eigen::VectorXd& params,
                           const Eigen::MatrixXd& q, const std::vector<int>& free,
                           const Eigen::VectorXd& scale) {
  const int f = static_cast<int>(free.size());
  Eigen::MatrixXd A(3 * q.rows(), f);
  for (Eigen::Index i = 0; i < q.rows(); ++i) {
    const Eigen::MatrixXd J = model.PositionJacobian(params, q.row(i).transpose());
    for (int c = 0; c < f; ++c) A.block(3 * i, c, 3, 1) = J.col(free[c]) * scale(c);
  }
  return A;
}

void PoolScaling(const KinematicModel& model, const Eigen::VectorXd& params, const Eigen::MatrixXd& q,
                 const IdentifiabilityOptions& options, std::vector<int>* free, Eigen::VectorXd* scale) {
  const IdentifiabilityReport report = AnalyzeIdentifiability(model, params, q, options);
  *free = report.free;
  scale->resize(static_cast<Eigen::Index>(free->size()));
  for (size_t c = 0; c < free->size(); ++c) {
    const double norm = std::sqrt(report.gram_diagonal((*free)[c]));
    (*scale)(static_cast<Eigen::Index>(c)) = norm > 0 ? 1.0 / norm : 0.0;
  }
}

}  // namespace internal

namespace {

using internal::PoolScaling;
using internal::ScaledRows;

constexpr double kNegInf = -std::numeric_limits<double>::infinity();

// The criterion of an information matrix of `m` poses (d: log det(M + eps I)).
double InformationCriterion(PoseCriterion criterion, const Eigen::MatrixXd& M, int m, double eps) {
  if (M.rows() == 0) return 0.0;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(M, Eigen::EigenvaluesOnly);
  const Eigen::VectorXd lambda = es.eigenvalues().cwiseMax(0.0);  // ascending
  const double low = lambda(0), high = lambda(lambda.size() - 1);
  switch (criterion) {
    case PoseCriterion::kD:
      return (lambda.array() + eps).log().sum();
    case PoseCriterion::kE:
      return low;
    case PoseCriterion::kO1:
      return m == 0 ? 0.0 : std::exp(0.5 * (lambda.array() + eps).log().mean()) / std::sqrt(m);
    case PoseCriterion::kO2:
      return high > 0 ? std::sqrt(low / high) : 0.0;
    case PoseCriterion::kO3:
      return std::sqrt(low);
    case PoseCriterion::kO4:
      return high > 0 ? low / std::sqrt(high) : 0.0;
    case PoseCriterion::kMaximin:
      break;
  }
  return 0.0;
}

// The smallest distance between two rows of x (0 for fewer than two rows).
double MinDistance(const Eigen::MatrixXd& x) {
  double best = std::numeric_limits<double>::infinity();
  for (Eigen::Index a = 0; a < x.rows(); ++a) {
    for (Eigen::Index b = a + 1; b < x.rows(); ++b) best = std::min(best, (x.row(a) - x.row(b)).norm());
  }
  return std::isfinite(best) ? best : 0.0;
}

// The selection state: the pool, the information of the current set and who is in it.
class Selector {
 public:
  Selector(const Eigen::MatrixXd& A, const Eigen::MatrixXd& joints, const Eigen::MatrixXd& keep_A,
           const Eigen::MatrixXd& keep_joints, const PoseSelectionOptions& options)
      : A_(A), joints_(joints), keep_joints_(keep_joints), options_(options) {
    const int f = static_cast<int>(A.cols());
    const int m = static_cast<int>(A.rows() / 3);
    M_ = Eigen::MatrixXd::Zero(f, f);
    if (keep_A.rows() > 0) M_ = keep_A.transpose() * keep_A;
    kept_information_ = M_;
    kept_ = static_cast<int>(keep_A.rows() / 3);
    eps_ = 1e-9 * std::max(A.squaredNorm() / std::max(1, m), 1e-300) / std::max(1, f);
    in_.assign(m, false);
    // Nearest distance of each candidate to the kept poses (maximin).
    nearest_.assign(m, std::numeric_limits<double>::infinity());
    for (int k = 0; k < keep_joints.rows(); ++k) UpdateNearest(keep_joints.row(k));
  }

  Eigen::Block<const Eigen::MatrixXd> Rows(int i) const { return A_.middleRows(3 * i, 3); }
  int Kept() const { return kept_; }
  const std::vector<int>& chosen() const { return chosen_; }
  int exchanges() const { return exchanges_; }

  void Add(int i) {
    in_[i] = true;
    chosen_.push_back(i);
    M_ += Rows(i).transpose() * Rows(i);
    UpdateNearest(joints_.row(i));
  }

  // The best candidate not in the set, by the rule of the header.
  int Best() const {
    const int m = static_cast<int>(in_.size());
    if (options_.criterion == PoseCriterion::kMaximin) {
      int best = -1;
      double best_distance = -1.0;
      const bool empty = kept_ == 0 && chosen_.empty();
      const Eigen::RowVectorXd centre = joints_.colwise().mean();
      for (int i = 0; i < m; ++i) {
        if (in_[i]) continue;
        const double d = empty ? (joints_.row(i) - centre).norm() : nearest_[i];
        if (d > best_distance) {
          best_distance = d;
          best = i;
        }
      }
      return best;
    }
    const Eigen::VectorXd gains = DGains();
    const bool exact = options_.criterion != PoseCriterion::kD &&
                       options_.criterion != PoseCriterion::kO1 && FullRank();
    if (!exact) return ArgMax(gains);
    // Shortlist: best by D-gain and by weight on the weakest directions.
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(M_);
    const int weak = std::min<int>(3, static_cast<int>(M_.rows()));
    const Eigen::MatrixXd V = es.eigenvectors().leftCols(weak);
    const Eigen::MatrixXd P = A_ * V;  // 3m x weak
    Eigen::VectorXd weight(m);
    for (int i = 0; i < m; ++i) weight(i) = in_[i] ? kNegInf : P.middleRows(3 * i, 3).squaredNorm();
    std::vector<int> shortlist = TopK(gains, options_.shortlist);
    for (int i : TopK(weight, options_.shortlist)) {
      if (std::find(shortlist.begin(), shortlist.end(), i) == shortlist.end()) shortlist.push_back(i);
    }
    std::sort(shortlist.begin(), shortlist.end());
    int best = -1;
    double best_value = kNegInf;
    const int size = kept_ + static_cast<int>(chosen_.size()) + 1;
    for (int i : shortlist) {
      const Eigen::MatrixXd trial = M_ + Rows(i).transpose() * Rows(i);
      const double v = InformationCriterion(options_.criterion, trial, size, eps_);
      if (v > best_value) {
        best_value = v;
        best = i;
      }
    }
    return best;
  }

  // The criterion of the current set.
  double Value() const {
    const int size = kept_ + static_cast<int>(chosen_.size());
    if (options_.criterion != PoseCriterion::kMaximin) {
      return InformationCriterion(options_.criterion, M_, size, eps_);
    }
    Eigen::MatrixXd all(size, joints_.cols());
    all << keep_joints_, joints_(chosen_, Eigen::all);
    return MinDistance(all);
  }

  // One exchange pass; true when a swap was kept.
  bool ExchangePass() {
    bool swapped = false;
    for (size_t p = 0; p < chosen_.size(); ++p) {
      const double before = Value();
      const int old = chosen_[p];
      Remove(p);
      const int candidate = Best();
      Insert(p, candidate);
      const double after = Value();
      if (candidate != old && after > before + 1e-9 * std::abs(before)) {
        ++exchanges_;
        swapped = true;
      } else if (candidate != old) {
        Remove(p);
        Insert(p, old);
      }
    }
    return swapped;
  }

  // Criterion of kept + chosen[0..k] for every k.
  std::vector<double> PrefixValues() const {
    Selector prefix = *this;
    prefix.M_ = kept_information_;
    prefix.chosen_.clear();
    std::fill(prefix.in_.begin(), prefix.in_.end(), false);
    prefix.RecomputeNearest();
    std::vector<double> out;
    for (int i : chosen_) {
      prefix.Add(i);
      out.push_back(prefix.Value());
    }
    return out;
  }

 private:

  bool FullRank() const {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(M_, Eigen::EigenvaluesOnly);
    const double high = es.eigenvalues().maxCoeff();
    return high > 0 && es.eigenvalues().minCoeff() > 1e-10 * high;
  }

  // log det(I + A_i (M + eps I)^-1 A_i^T) for every candidate (-inf for those in the set).
  Eigen::VectorXd DGains() const {
    const int m = static_cast<int>(in_.size());
    Eigen::MatrixXd R = M_;
    R.diagonal().array() += eps_;
    const Eigen::MatrixXd inverse = R.llt().solve(Eigen::MatrixXd::Identity(R.rows(), R.cols()));
    const Eigen::MatrixXd B = A_ * inverse;  // 3m x f
    Eigen::VectorXd gains(m);
    for (int i = 0; i < m; ++i) {
      if (in_[i]) {
        gains(i) = kNegInf;
        continue;
      }
      Eigen::Matrix3d G = Eigen::Matrix3d::Identity() + Rows(i) * B.middleRows(3 * i, 3).transpose();
      gains(i) = std::log(std::max(G.determinant(), 1e-300));
    }
    return gains;
  }

  static int ArgMax(const Eigen::VectorXd& v) {
    int best = -1;
    for (Eigen::Index i = 0; i < v.size(); ++i) {
      if (v(i) == kNegInf) continue;
      if (best < 0 || v(i) > v(best)) best = static_cast<int>(i);
    }
    return best;
  }

  static std::vector<int> TopK(const Eigen::VectorXd& v, int k) {
    std::vector<int> index;
    for (Eigen::Index i = 0; i < v.size(); ++i) {
      if (v(i) != kNegInf) index.push_back(static_cast<int>(i));
    }
    const size_t count = std::min<size_t>(index.size(), static_cast<size_t>(std::max(1, k)));
    std::partial_sort(index.begin(), index.begin() + static_cast<std::ptrdiff_t>(count), index.end(),
                      [&](int a, int b) { return v(a) > v(b) || (v(a) == v(b) && a < b); });
    index.resize(count);
    return index;
  }

  void UpdateNearest(const Eigen::RowVectorXd& pose) {
    for (size_t i = 0; i < nearest_.size(); ++i) {
      nearest_[i] = std::min(nearest_[i], (joints_.row(static_cast<Eigen::Index>(i)) - pose).norm());
    }
  }

  void RecomputeNearest() {
    std::fill(nearest_.begin(), nearest_.end(), std::numeric_limits<double>::infinity());
    for (int k = 0; k < keep_joints_.rows(); ++k) UpdateNearest(keep_joints_.row(k));
    for (int i : chosen_) UpdateNearest(joints_.row(i));
  }

  void Remove(size_t p) {
    const int i = chosen_[p];
    in_[i] = false;
    M_ -= Rows(i).transpose() * Rows(i);
    chosen_.erase(chosen_.begin() + static_cast<std::ptrdiff_t>(p));
    if (options_.criterion == PoseCriterion::kMaximin) RecomputeNearest();
  }

  void Insert(size_t p, int i) {
    in_[i] = true;
    M_ += Rows(i).transpose() * Rows(i);
    chosen_.insert(chosen_.begin() + static_cast<std::ptrdiff_t>(p), i);
    if (options_.criterion == PoseCriterion::kMaximin) UpdateNearest(joints_.row(i));
  }

  const Eigen::MatrixXd& A_;
  const Eigen::MatrixXd& joints_;
  Eigen::MatrixXd keep_joints_;
  PoseSelectionOptions options_;
  Eigen::MatrixXd M_, kept_information_;
  double eps_ = 0;
  int kept_ = 0;
  int exchanges_ = 0;
  std::vector<bool> in_;
  std::vector<int> chosen_;
  std::vector<double> nearest_;
};

Eigen::VectorXd JointScale(const Eigen::MatrixXd& q) {
  Eigen::VectorXd range = q.colwise().maxCoeff() - q.colwise().minCoeff();
  for (Eigen::Index j = 0; j < range.size(); ++j) range(j) = range(j) > 0 ? range(j) : 1.0;
  return range;
}

}  // namespace

PoseSelectionResult SelectPoses(const KinematicModel& model, const Eigen::VectorXd& params,
                                const Eigen::MatrixXd& q, const Eigen::MatrixXd& keep,
                                const PoseSelectionOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  internal::CheckJointMatrix(model, q, "select poses", "candidates");
  internal::CheckJointMatrix(model, keep, "select poses", "kept poses");
  if (options.count < 1 || options.count > q.rows()) {
    throw InputError("select poses: cannot choose " + std::to_string(options.count) + " of " +
                     std::to_string(q.rows()) + " candidates");
  }
  PoseSelectionResult result;
  Eigen::VectorXd scale;
  PoolScaling(model, params, q, options.identifiability, &result.free, &scale);
  const Eigen::MatrixXd A = ScaledRows(model, params, q, result.free, scale);
  const Eigen::MatrixXd keep_A =
      keep.rows() > 0 ? ScaledRows(model, params, keep, result.free, scale) : Eigen::MatrixXd();
  const Eigen::VectorXd joint_scale = JointScale(q);
  result.scale = scale;
  result.joint_scale = joint_scale;
  const Eigen::MatrixXd joints = q.array().rowwise() / joint_scale.transpose().array();
  const Eigen::MatrixXd keep_joints =
      keep.rows() > 0 ? Eigen::MatrixXd(keep.array().rowwise() / joint_scale.transpose().array())
                      : Eigen::MatrixXd(0, q.cols());
  Selector selector(A, joints, keep_A, keep_joints, options);
  for (int k = 0; k < options.count; ++k) selector.Add(selector.Best());
  if (options.exchange) {
    for (int pass = 0; pass < options.max_passes && selector.ExchangePass(); ++pass) {
    }
  }
  result.chosen = selector.chosen();
  result.criterion = selector.PrefixValues();
  result.exchanges = selector.exchanges();
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

double PoseSetCriterion(const KinematicModel& model, const Eigen::VectorXd& params,
                        const Eigen::MatrixXd& q, PoseCriterion criterion,
                        const std::vector<int>& free, const Eigen::VectorXd& scale,
                        const Eigen::VectorXd& joint_scale) {
  if (criterion == PoseCriterion::kMaximin) {
    return MinDistance(q.array().rowwise() / joint_scale.transpose().array());
  }
  const Eigen::MatrixXd A = ScaledRows(model, params, q, free, scale);
  const Eigen::MatrixXd M = A.transpose() * A;
  return InformationCriterion(criterion, M, static_cast<int>(q.rows()), 0.0);
}

Eigen::VectorXd PredictedParameterStddev(const KinematicModel& model, const Eigen::VectorXd& params,
                                         const Eigen::MatrixXd& q, double sigma_mm,
                                         IdentifiabilityReport* report) {
  *report = AnalyzeIdentifiability(model, params, q);
  const Eigen::MatrixXd gram = IdentificationGram(
      model, params, MeasurementSet::Positions(q, Eigen::MatrixXd::Zero(q.rows(), 3)));
  const std::vector<int>& free = report->free;
  const int f = static_cast<int>(free.size());
  Eigen::MatrixXd G(f, f);
  Eigen::VectorXd s(f);
  for (int a = 0; a < f; ++a) s(a) = std::sqrt(std::max(gram(free[a], free[a]), 1e-300));
  for (int a = 0; a < f; ++a)
    for (int b = 0; b < f; ++b) G(a, b) = gram(free[a], free[b]) / (s(a) * s(b));
  const Eigen::MatrixXd inverse = G.ldlt().solve(Eigen::MatrixXd::Identity(f, f));
  Eigen::VectorXd out = Eigen::VectorXd::Zero(model.NumParameters());
  for (int a = 0; a < f; ++a) out(free[a]) = sigma_mm * std::sqrt(std::max(0.0, inverse(a, a))) / s(a);
  return out;
}

}  // namespace idcal

// Which poses to measure: observability-optimal selection of K poses from a candidate set.
//
// Every candidate i contributes its identification Jacobian J_i (the position of tool point 1 by
// the model's parameters, at `params`, usually the nominal ones), restricted to the parameters
// the whole candidate pool can identify and column-scaled to unit norm over the pool, as the
// identifiability analysis scales it (identifiability.h). The information of a set S is
//   M(S) = sum_{i in S} A_i^T A_i,   A_i = J_i[:, free] diag(1 / |column|),
// with eigenvalues l_1 >= .. >= l_L (singular values s = sqrt(l) of the stacked A) and criteria
//   d        log det M              e   l_L
//   o1       (s_1 .. s_L)^(1/L) / sqrt(|S|)   o2  s_L / s_1   o3  s_L   o4  s_L^2 / s_1
//   maximin  the smallest distance between two poses of S in joint space (each joint divided by
//            its range over the candidates)
// all maximised. Rule (deterministic; ties go to the lower candidate index):
//   1. start from the kept poses (already measured);
//   2. greedy forward: add the candidate with the best gain. While M is rank-deficient (and
//      always for d and o1, whose argmax for a fixed count is the same) the gain is the D-gain
//      log det(I + A_i (M + eps I)^-1 A_i^T)  (eps = 1e-9 trace of the pool information / L),
//      computed for every candidate at once; afterwards e and o2..o4 evaluate the exact
//      criterion on a shortlist (the best `shortlist` candidates by D-gain and by the weight of
//      A_i on the three weakest eigenvectors of M); maximin adds the candidate farthest from the
//      set (the first one: farthest from the candidates' centroid);
//   3. exchange (Fedorov, DETMAX-like): for each chosen (not kept) pose in turn, remove it and add
//      the best candidate by the same rule; keep the swap when the criterion of the whole set
//      improves by more than 1e-9 relative; repeat while a pass swaps (at most max_passes).
#ifndef IDCAL_CALIBRATION_POSE_SELECTION_H_
#define IDCAL_CALIBRATION_POSE_SELECTION_H_

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "idcal/calibration/identifiability.h"
#include "idcal/core/fields.h"
#include "idcal/kinematics/kinematic_model.h"
#include "idcal/kinematics/robot_geometry.h"

namespace idcal {

enum class PoseCriterion { kD, kE, kO1, kO2, kO3, kO4, kMaximin };
// "d", "e", "o1", "o2", "o3", "o4", "maximin".
const EnumNames<PoseCriterion>& PoseCriterionNames();

struct PoseSelectionOptions {
  PoseCriterion criterion = PoseCriterion::kD;
  int count = 30;          // candidates to choose (besides the kept poses)
  bool exchange = true;
  int max_passes = 10;
  int shortlist = 32;
  IdentifiabilityOptions identifiability;  // which parameters count (on the candidate pool)

  // criterion, count, exchange, max_passes, shortlist (the identifiability options are the
  // calibration's).
  void DeclareFields(FieldVisitor* v);
};

// Candidate poses generated inside a robot's joint limits: uniform, or a Latin hypercube (each
// joint's range cut into N strata, one sample per stratum, strata shuffled independently per
// joint); deterministic for a seed.
enum class PoseSampling { kUniform, kLatinHypercube };
// "uniform", "lhs".
const EnumNames<PoseSampling>& PoseSamplingNames();

struct PoseGenerationOptions {
  int count = 0;  // candidates to generate (0 = none)
  PoseSampling sampling = PoseSampling::kLatinHypercube;
  uint64_t seed = 0;

  void DeclareFields(FieldVisitor* v);
};

// options.count joint vectors (rows) within [lower, upper] of each joint of `robot`.
Eigen::MatrixXd GeneratePoses(const RobotGeometry& robot, const PoseGenerationOptions& options);

struct PoseSelectionResult {
  std::vector<int> chosen;         // candidate indices, in the order added (exchanges in place)
  std::vector<double> criterion;   // criterion of kept + chosen[0..k], k = 0..count-1
  std::vector<int> free;           // the parameters scored (indices of the model's)
  Eigen::VectorXd scale;           // their column scale (1 / norm over the candidates)
  Eigen::VectorXd joint_scale;     // each joint's range over the candidates (maximin)
  int exchanges = 0;
  double seconds = 0;
};

// Chooses options.count of the candidates `q` (rows, NumJoints() columns [rad]) given the kept
// poses `keep` (rows; may be empty). Throws InputError when count is not in [1, candidates] or a
// matrix has the wrong number of joints.
PoseSelectionResult SelectPoses(const KinematicModel& model, const Eigen::VectorXd& params,
                                const Eigen::MatrixXd& q, const Eigen::MatrixXd& keep,
                                const PoseSelectionOptions& options);

// The criterion of the poses `q` (scored on the parameters `free`, columns scaled by `scale`,
// both as SelectPoses uses them; maximin in the joint units `joint_scale`).
double PoseSetCriterion(const KinematicModel& model, const Eigen::VectorXd& params,
                        const Eigen::MatrixXd& q, PoseCriterion criterion,
                        const std::vector<int>& free, const Eigen::VectorXd& scale,
                        const Eigen::VectorXd& joint_scale);

// Standard deviations of the parameters identified from the poses `q` with isotropic noise
// sigma [mm] per coordinate: sigma sqrt(diag((J_f^T J_f)^-1)) over the parameters the poses can
// identify (0 for the fixed ones); `report` receives their identifiability analysis.
Eigen::VectorXd PredictedParameterStddev(const KinematicModel& model, const Eigen::VectorXd& params,
                                         const Eigen::MatrixXd& q, double sigma_mm,
                                         IdentifiabilityReport* report);

}  // namespace idcal

#endif  // IDCAL_CALIBRATION_POSE_SELECTION_H_

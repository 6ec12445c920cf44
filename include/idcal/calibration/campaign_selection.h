// Which poses to measure next for the whole pipeline: a Bayesian (integrated-variance) rule.
//
// The quantity minimised is the predicted variance of the position error at a reference set of
// poses that stands for where the robot will work (the workspace), averaged over its poses and
// coordinates [mm^2], as the sum of two independent parts:
//   geometry  the parameters of the model (error terms included), identified from the measured
//             poses with isotropic noise sigma per coordinate and a weak prior; the position
//             variance at a pose r is tr(A_r Sigma A_r^T) / 3 with A_r the (pool-scaled) free
//             Jacobian rows and Sigma = (A^T A / sigma^2 + eps I)^-1 over the measured rows;
//   residual  what the geometry leaves (gears, compliance left over): a Gaussian process in the
//             joint angles (each joint divided by its range over the workspace and candidates),
//             squared-exponential kernel s^2 exp(-|x - y|^2 / (2 l^2)), noise sigma^2; s is the
//             residual's standard deviation (0: geometry only), l the length scale.
// Greedy forward: each step adds the candidate whose measurement reduces that mean the most
// (both parts have closed-form one-pose updates: Woodbury for Sigma, a rank-one posterior update
// for the process), ties to the lower index. Measured poses enter before the first step, so what
// has been measured (and, through s and the parameters, what it showed) changes what comes next.
#ifndef IDCAL_CALIBRATION_CAMPAIGN_SELECTION_H_
#define IDCAL_CALIBRATION_CAMPAIGN_SELECTION_H_

#include <vector>

#include <Eigen/Core>

#include "idcal/calibration/geometric_fit.h"
#include "idcal/calibration/identifiability.h"
#include "idcal/kinematics/kinematic_model.h"

namespace idcal {

struct PipelineSelectionOptions {
  int count = 10;                // candidates to choose
  double noise_mm = 0.05;        // instrument noise per coordinate [mm]
  double residual_std_mm = 0.0;  // s: the residual's prior std-dev per coordinate [mm]
  double length_scale = 0.3;     // l, in joint ranges
  double prior_weight = 1e-6;    // eps relative to the candidates' mean information per parameter
  IdentifiabilityOptions identifiability;  // which parameters count (on the candidates)
};

struct PipelineSelectionResult {
  std::vector<int> chosen;                 // candidate indices, in the order added
  int workspace_poses = 0;                 // the reference poses used (at most 1000)
  double initial_std_mm = 0.0;             // predicted std-dev at the workspace before any
  std::vector<double> predicted_std_mm;    // ... and after each added pose
  double geometry_std_mm = 0.0;            // the geometric part of the final value
  double residual_std_mm = 0.0;            // the residual part of the final value
  double seconds = 0.0;
};

// The residual std-dev per coordinate the pipeline rule assumes after `fit` on `poses`: the RMS
// of its residuals per coordinate beyond the instrument noise (0 when within it).
double ResidualStdBeyondNoise(const GeometricFit& fit, const PoseDataset& poses, double noise_mm);

// Chooses options.count of the candidates `q` (rows [rad]) given the `measured` poses (rows; may
// be empty) for the reference poses `workspace` (rows; at most 1000 are used, evenly spaced),
// the model's Jacobian taken at `params`. Throws InputError on a count outside [1, candidates],
// wrong joint counts, non-finite angles or an empty workspace.
PipelineSelectionResult SelectPosesForPipeline(const KinematicModel& model,
                                               const Eigen::VectorXd& params,
                                               const Eigen::MatrixXd& q,
                                               const Eigen::MatrixXd& measured,
                                               const Eigen::MatrixXd& workspace,
                                               const PipelineSelectionOptions& options);

}  // namespace idcal

#endif  // IDCAL_CALIBRATION_CAMPAIGN_SELECTION_H_

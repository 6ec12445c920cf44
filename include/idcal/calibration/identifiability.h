// Which parameters a set of poses can determine, and how well.
//
// The identification Jacobian J (one row per residual: 3 per tool point and 3 for the orientation,
// weighted as the calibration weights them; measurements.h) of all model parameters is taken at a
// start point (normally the nominal parameters). Everything below is computed from its Gram matrix
// J^T J, accumulated pose by pose (singular values of J = square roots of its eigenvalues), so the
// analysis costs O(m N^2) time and O(N^2) memory at any number of poses m. Its columns are scaled to unit Euclidean norm, which makes
// every test below independent of units (mm against rad) and of the parameter's magnitude;
// columns that are zero up to round-off (zero_column_tolerance) stay zero.
//
// Rule for the free set (documented, deterministic): the parameters are visited in the model's
// IdentificationPriority() order; a parameter is kept free when the scaled columns kept so far
// plus its own still have a smallest singular value above rank_tolerance * s_1 (s_1 = largest
// singular value of all scaled columns), and is fixed otherwise (a zero column always is). So
// every kept set is well conditioned by construction, and on the data sets seen so far the number
// kept equals the numerical rank. rank_tolerance = 1e-4 treats a direction observed 10^4 times
// more weakly than the best one as unobservable: the MCPC preset's alpha = 1.5708 (not pi/2)
// makes beta_i and o_i differ by 4e-6 relative, which the data cannot resolve.
//
// Observability indices, on the scaled Jacobian of the free parameters, singular values
// s_1 >= ... >= s_L, m poses:
//   O1 = (s_1 s_2 ... s_L)^(1/L) / sqrt(m)   (Borm and Menq)
//   O2 = s_L / s_1                            (inverse condition number)
//   O3 = s_L                                  (minimum singular value)
//   O4 = s_L^2 / s_1                          (noise amplification index, Nahvi and Hollerbach)
#ifndef IDCAL_CALIBRATION_IDENTIFIABILITY_H_
#define IDCAL_CALIBRATION_IDENTIFIABILITY_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "idcal/core/fields.h"
#include "idcal/calibration/measurements.h"
#include "idcal/core/json_writer.h"
#include "idcal/kinematics/kinematic_model.h"

namespace idcal {

struct IdentifiabilityOptions {
  // A column whose norm is below this times the largest column norm is treated as zero (its
  // parameter has no effect on the positions, up to round-off).
  double zero_column_tolerance = 1e-10;
  // Singular values <= rank_tolerance * s_1 of the scaled Jacobian count as zero.
  double rank_tolerance = 1e-4;
  // Parameters to hold fixed whatever the data say (by name).
  std::vector<std::string> force_fixed;

  // The config keys calibration.zero_column_tolerance, rank_tolerance, fix.
  void DeclareFields(FieldVisitor* v);
  bool IsValid(std::string* error) const;
};

struct IdentifiabilityReport {
  int num_parameters = 0;
  int num_poses = 0;
  // Diagonal of J^T J (each parameter's squared column norm, unscaled): the scale of the
  // analysis, of the calibration prior and of pose selection.
  Eigen::VectorXd gram_diagonal;
  // Numerical rank of the scaled Jacobian of all parameters (SVD).
  int rank = 0;
  // Singular values of the scaled Jacobian of all parameters, descending.
  Eigen::VectorXd singular_values;
  std::vector<int> free;   // ascending parameter indices
  std::vector<int> fixed;  // ascending parameter indices
  // On the scaled Jacobian of the free parameters.
  double condition_number = 0;
  double o1 = 0, o2 = 0, o3 = 0, o4 = 0;
};

// J_p_params of every pose stacked: row 3i+k is coordinate k of pose i (tool point 1).
Eigen::MatrixXd StackedPositionJacobian(const KinematicModel& model,
                                        const Eigen::VectorXd& params, const Eigen::MatrixXd& q);
// The residual Jacobian of every pose stacked (NumResiduals() rows per pose).
Eigen::MatrixXd StackedJacobian(const KinematicModel& model, const Eigen::VectorXd& params,
                                const MeasurementSet& data);
// J^T J of StackedJacobian without forming J.
Eigen::MatrixXd IdentificationGram(const KinematicModel& model, const Eigen::VectorXd& params,
                                   const MeasurementSet& data);

// Throws std::invalid_argument on a shape mismatch or invalid options, InputError on an unknown
// force_fixed name.
IdentifiabilityReport AnalyzeIdentifiability(const KinematicModel& model,
                                             const Eigen::VectorXd& params,
                                             const MeasurementSet& data,
                                             const IdentifiabilityOptions& options = {});
// Position-only observations of tool point 1 at the joints q.
IdentifiabilityReport AnalyzeIdentifiability(const KinematicModel& model,
                                             const Eigen::VectorXd& params,
                                             const Eigen::MatrixXd& q,
                                             const IdentifiabilityOptions& options = {});

// {"parameters", "rank", "free", "condition_number", "o1".."o4", "fixed": [names],
//  "singular_values": [...]}.
JsonValue ToJson(const KinematicModel& model, const IdentifiabilityReport& report);

}  // namespace idcal

#endif  // IDCAL_CALIBRATION_IDENTIFIABILITY_H_

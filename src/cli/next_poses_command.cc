// `idcal next-poses`: which poses to measure next, given the poses measured so far
// (calibration/campaign_selection.h).
#include <algorithm>
#include <cmath>
#include <sstream>

#include "idcal/calibration/campaign_selection.h"
#include "idcal/calibration/geometric_fit.h"
#include "idcal/calibration/pose_selection.h"
#include "idcal/cli/commands.h"
#include "idcal/cli/flags.h"
#include "idcal/core/error.h"
#include "idcal/experiment/config_loader.h"
#include "idcal/experiment/data_loading.h"
#include "output_files.h"

namespace idcal {
namespace cli {

int RunNextPoses(const std::vector<std::string>& args, std::ostream& out) {
  FlagSet flags("next-poses",
                "Which --count K poses to measure next, given the poses measured so far\n"
                "(--poses FILE, with their measurements): the model is calibrated on them, and\n"
                "the K candidates (--candidates FILE, or --generate N samples inside the joint\n"
                "limits) are chosen greedily to reduce the predicted position variance at the\n"
                "workspace poses (--workspace FILE; default: the candidates and the measured\n"
                "poses) the most: the calibrated geometry's parameter uncertainty plus a\n"
                "residual process in the joint angles whose std-dev is what the calibration\n"
                "leaves beyond the noise. Prints the predicted std-dev before and after, and the\n"
                "stopping rule: stop once it is within the instrument noise. Writes the chosen\n"
                "poses in order (order,id,q1..qn,predicted_std_mm).");
  flags.Add({"poses", "FILE", "the measured poses (pose CSV, or any layout with --dialect)", "", true})
      .Add({"dialect", "FILE", "data dialect of --poses", ""})
      .Add({"frame", "base|instrument", "frame of the measured points", "base"})
      .Add({"model", "NAME", "kinematic error model", "mcpc"})
      .Add({"robot", "NAME|FILE", "nominal robot", "ur10"})
      .Add({"candidates", "FILE", "CSV with q1..qn [rad] (and optionally id) to choose from", ""})
      .Add({"generate", "N", "N candidates generated inside the joint limits (Latin hypercube)", ""})
      .Add({"seed", "S", "seed of --generate", "0"})
      .Add({"workspace", "FILE", "CSV with q1..qn [rad]: where the robot will work", ""})
      .Add({"count", "K", "poses to choose", "", true})
      .Add({"noise", "MM", "instrument noise per coordinate [mm]", "0.05"})
      .Add({"residual-std", "MM", "the residual's std-dev [mm] (default: from the calibration)", ""})
      .Add({"length-scale", "L", "the residual's length scale in joint ranges", "0.3"})
      .Add({"set", "KEY=VALUE", "set a calibration key (calibration.terms=[...], ...)", ""})
      .Add({"out", "FILE", "output CSV of the chosen poses", "", true})
      .Add({"force", "", "replace FILE", ""});
  std::vector<ConfigOverride> sets;
  if (!ParseCommandLine(args, &flags, &sets, out)) return kExitOk;
  if (flags.Has("candidates") == flags.Has("generate")) {
    throw InputError("next-poses: give exactly one of --candidates FILE and --generate N");
  }
  std::vector<ConfigOverride> keys;
  if (flags.Has("model")) keys.emplace_back("calibration.model", flags.Get("model"), "--model");
  if (flags.Has("robot")) keys.emplace_back("calibration.robot", flags.Get("robot"), "--robot");
  if (flags.Has("frame")) keys.emplace_back("data.frame", flags.Get("frame"), "--frame");
  for (const ConfigOverride& o : sets) {
    if (o.path.rfind("calibration.", 0) != 0) {
      throw InputError("next-poses: --set " + o.path + ": only calibration.* keys can be set");
    }
    keys.push_back(o);
  }
  const ExperimentConfig config = ParseExperimentConfig("", "idcal next-poses", keys);
  const PipelineConfig pipeline = config.Pipeline(0, -1);
  if (pipeline.calibration.IsNominal()) throw InputError("--model: 'none' has no parameters");
  const RobotGeometry robot = pipeline.calibration.Robot();
  PipelineSelectionOptions options;
  options.count = flags.GetInt("count");
  options.noise_mm = flags.Has("noise") ? flags.GetDouble("noise") : 0.05;
  options.length_scale = flags.Has("length-scale") ? flags.GetDouble("length-scale") : 0.3;

  const PoseDataset measured = LoadPoseTable(flags.Get("poses"), flags.Get("dialect"));
  PoseGenerationOptions generate;
  if (flags.Has("generate")) {
    generate.count = flags.GetInt("generate");
    if (generate.count < 1) throw InputError("--generate: at least 1 candidate");
    generate.seed = flags.Has("seed") ? flags.GetUnsigned("seed") : 0;
  }
  const NumericColumns candidates = CandidatePoses(flags.Get("candidates"), generate, robot);
  Eigen::MatrixXd workspace;
  if (flags.Has("workspace")) {
    workspace = ReadJointRows(flags.Get("workspace"), robot).values;
  } else {
    workspace.resize(candidates.values.rows() + measured.NumPoses(), robot.NumJoints());
    workspace << candidates.values, measured.q;
  }
  CheckOutputFile(flags.Get("out"), flags.GetSwitch("force"));

  // The calibration on the measured poses: its parameters, and what it leaves.
  const GeometricFit fit = GeometricFit::Fit(pipeline.Geometry(), measured);
  const double rms2 = fit.Residuals(measured).squaredNorm() / (3.0 * measured.NumPoses());
  options.residual_std_mm = flags.Has("residual-std")
                                ? flags.GetDouble("residual-std")
                                : ResidualStdBeyondNoise(fit, measured, options.noise_mm);
  const PipelineSelectionResult result = SelectPosesForPipeline(
      *fit.model(), fit.parameters(), candidates.values, measured.q, workspace, options);

  std::ostringstream csv;
  csv << "order,id";
  for (int j = 1; j <= robot.NumJoints(); ++j) csv << ",q" << j;
  csv << ",predicted_std_mm\n";
  for (size_t k = 0; k < result.chosen.size(); ++k) {
    const int row = result.chosen[k];
    csv << k + 1 << "," << candidates.ids[row];
    for (int j = 0; j < robot.NumJoints(); ++j) csv << "," << FormatNumber(candidates.values(row, j));
    csv << "," << FormatNumber(result.predicted_std_mm[k]) << "\n";
  }
  WriteOutputFile(flags.Get("out"), csv.str());

  const double after = result.predicted_std_mm.back();
  out << "measured " << measured.NumPoses() << " poses: " << fit.model()->Name()
      << " calibration rms " << FormatNumber(std::sqrt(rms2)) << " mm per coordinate; residual "
      << "std-dev " << FormatNumber(options.residual_std_mm) << " mm beyond "
      << FormatNumber(options.noise_mm) << " mm noise\n"
      << "predicted std-dev at " << result.workspace_poses << " workspace poses: " << FormatNumber(result.initial_std_mm) << " mm now, "
      << FormatNumber(after) << " mm after these " << result.chosen.size() << " (geometry "
      << FormatNumber(result.geometry_std_mm) << ", residual " << FormatNumber(result.residual_std_mm)
      << ") in " << FormatNumber(result.seconds) << " s\n";
  if (result.initial_std_mm <= options.noise_mm) {
    out << "stop: the predicted error is already within the instrument noise\n";
  } else if (after <= options.noise_mm) {
    out << "stop after these: they bring the predicted error within the instrument noise\n";
  } else if (result.initial_std_mm - after < 0.05 * result.initial_std_mm) {
    out << "stop: these would reduce the predicted error by less than 5 % (diminishing returns)\n";
  } else {
    out << "continue: measure these, then ask again\n";
  }
  out << "wrote " << flags.Get("out") << "\n";
  return kExitOk;
}

}  // namespace cli
}  // namespace idcal

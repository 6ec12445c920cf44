// `idcal select-poses`: which poses to measure (calibration/pose_selection.h).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <sstream>

#include "idcal/calibration/pose_selection.h"
#include "idcal/cli/commands.h"
#include "idcal/cli/flags.h"
#include "idcal/core/error.h"
#include "idcal/core/random.h"
#include "idcal/data/numeric_table.h"
#include "idcal/experiment/config_loader.h"
#include "output_files.h"

namespace idcal {
namespace cli {
namespace {


// N joint vectors inside the robot's limits: uniform, or a Latin hypercube (each joint's range
// cut into N strata, one sample per stratum, strata shuffled independently per joint).
Eigen::MatrixXd Generate(const RobotGeometry& robot, int count, const std::string& sampling,
                         uint64_t seed) {
  const int n = robot.NumJoints();
  Rng rng(seed);
  Eigen::MatrixXd q(count, n);
  for (int j = 0; j < n; ++j) {
    const double lo = robot.lower[j], hi = robot.upper[j];
    if (sampling == "uniform") {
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

// Rows of q outside every box of the exclusion file (columns q1_min, q1_max, .., qn_max).
std::vector<int> OutsideBoxes(const Eigen::MatrixXd& q, const std::string& path) {
  std::vector<std::string> columns;
  for (Eigen::Index j = 1; j <= q.cols(); ++j) {
    columns.push_back("q" + std::to_string(j) + "_min");
    columns.push_back("q" + std::to_string(j) + "_max");
  }
  const NumericColumns boxes = ReadNumericColumns(path, columns);
  std::vector<int> keep;
  for (Eigen::Index i = 0; i < q.rows(); ++i) {
    bool inside_any = false;
    for (Eigen::Index b = 0; b < boxes.values.rows() && !inside_any; ++b) {
      bool inside = true;
      for (Eigen::Index j = 0; j < q.cols() && inside; ++j) {
        inside = q(i, j) >= boxes.values(b, 2 * j) && q(i, j) <= boxes.values(b, 2 * j + 1);
      }
      inside_any = inside;
    }
    if (!inside_any) keep.push_back(static_cast<int>(i));
  }
  return keep;
}

}  // namespace

int RunSelectPoses(const std::vector<std::string>& args, std::ostream& out) {
  FlagSet flags("select-poses",
                "Chooses which poses to measure: --count K of the candidates (a CSV of joint\n"
                "vectors, or --generate N samples inside the robot's joint limits) maximising a\n"
                "criterion of the model's scaled identification Jacobian at its nominal\n"
                "parameters (d: log det, e: smallest eigenvalue, o1-o4: observability indices,\n"
                "maximin: spread in joint space); greedy, then an exchange pass; deterministic for\n"
                "a seed. Writes the chosen poses in order with the criterion after each, and\n"
                "prints rank, condition number and the predicted parameter std-devs.");
  flags.Add({"candidates", "FILE", "CSV with q1..qn [rad] (and optionally id)", ""})
      .Add({"generate", "N", "generate N candidates inside the robot's joint limits", ""})
      .Add({"sampling", "uniform|lhs", "how --generate samples", "lhs"})
      .Add({"exclude", "FILE", "CSV of joint-space boxes (q1_min, q1_max, ..) no candidate may lie in", ""})
      .Add({"count", "K", "poses to choose", "", true})
      .Add({"model", "NAME", "kinematic error model (its terms with --set calibration.terms=...)", "mcpc"})
      .Add({"robot", "NAME|FILE", "robot preset or file", "ur10"})
      .Add({"criterion", "d|e|o1|o2|o3|o4|maximin", "what the chosen poses maximise", "d"})
      .Add({"keep", "FILE", "CSV with q1..qn of poses already measured (sequential design)", ""})
      .Add({"no-exchange", "", "greedy forward selection only", ""})
      .Add({"seed", "S", "seed of --generate", "0"})
      .Add({"noise", "MM", "measurement noise per coordinate for the predicted std-devs", "0.05"})
      .Add({"set", "KEY=VALUE", "set a config key of the model, e.g. calibration.terms=[...]", ""})
      .Add({"out", "FILE", "output CSV of the chosen poses", "", true})
      .Add({"force", "", "replace FILE", ""});
  std::vector<std::string> input = args;
  const ConfigArguments positional = TakeConfigArguments(&input);
  if (!positional.config_path.empty()) {
    throw InputError("idcal select-poses: unexpected argument '" + positional.config_path + "'");
  }
  flags.Parse(input);
  if (flags.HelpRequested()) {
    out << flags.Help();
    return kExitOk;
  }
  const auto t0 = std::chrono::steady_clock::now();
  if (flags.Has("candidates") == flags.Has("generate")) {
    throw InputError("select-poses: give exactly one of --candidates FILE and --generate N");
  }
  PoseCriterion criterion = PoseCriterion::kD;
  if (!NameToEnum(PoseCriterionNames(), flags.Get("criterion"), &criterion)) {
    throw InputError("--criterion: '" + flags.Get("criterion") + "' (valid: " +
                     JoinNames(NamesOf(PoseCriterionNames())) + ")");
  }
  const auto at_least_one = [&](const char* name) {
    const int v = flags.GetInt(name);
    if (v < 1) throw InputError(std::string("--") + name + ": must be at least 1, got " + std::to_string(v));
    return v;
  };
  const double noise = flags.GetDouble("noise");
  if (!(noise > 0)) throw InputError("--noise: must be a positive number of mm");
  const std::string sampling = flags.Get("sampling");
  if (sampling != "uniform" && sampling != "lhs") {
    throw InputError("--sampling: '" + sampling + "' (valid: uniform, lhs)");
  }

  std::vector<ConfigOverride> overrides = {
      {"calibration.model", ToFlowYamlText(ConfigNode::String(flags.Get("model"))), "--model"},
      {"calibration.robot", ToFlowYamlText(ConfigNode::String(flags.Get("robot"))), "--robot"}};
  for (const ConfigOverride& o : positional.overrides) overrides.push_back(o);
  const ExperimentConfig config = ParseExperimentConfig("", "idcal select-poses", overrides);
  const GeometryOptions geometry = config.Pipeline(0, -1).calibration;
  if (geometry.IsNominal()) throw InputError("--model: 'none' has no parameters to identify");
  const RobotGeometry robot = geometry.Robot();
  const std::unique_ptr<KinematicModel> model = geometry.CreateModel(robot, MeasurementLayout());
  const int n = model->NumJoints();

  NumericColumns candidates;
  if (flags.Has("candidates")) {
    candidates = ReadNumericColumns(flags.Get("candidates"), JointColumns(n));
  } else {
    const int count = at_least_one("generate");
    if (count > 1000000) throw InputError("--generate: at most 1000000 candidates");
    candidates.values = Generate(robot, count, sampling, flags.GetUnsigned("seed"));
    for (long long i = 1; i <= count; ++i) candidates.ids.push_back(i);
  }
  if (flags.Has("exclude")) {
    const std::vector<int> rows = OutsideBoxes(candidates.values, flags.Get("exclude"));
    NumericColumns kept;
    kept.values = candidates.values(rows, Eigen::all);
    for (int r : rows) kept.ids.push_back(candidates.ids[r]);
    candidates = kept;
  }
  Eigen::MatrixXd keep;
  if (flags.Has("keep")) keep = ReadNumericColumns(flags.Get("keep"), JointColumns(n)).values;
  PoseSelectionOptions options;
  options.criterion = criterion;
  options.count = at_least_one("count");
  options.exchange = !flags.GetSwitch("no-exchange");
  if (options.count > candidates.values.rows()) {
    throw InputError("--count: " + std::to_string(options.count) + " poses asked, only " +
                     std::to_string(candidates.values.rows()) + " candidates" +
                     (flags.Has("exclude") ? " outside the excluded boxes" : ""));
  }
  CheckOutputFile(flags.Get("out"), flags.GetSwitch("force"));
  const PoseSelectionResult result =
      SelectPoses(*model, model->NominalParameters(), candidates.values, keep, options);

  std::ostringstream csv;
  csv << "order,id";
  for (int j = 1; j <= n; ++j) csv << ",q" << j;
  csv << ",criterion\n";
  for (size_t k = 0; k < result.chosen.size(); ++k) {
    const int row = result.chosen[k];
    csv << k + 1 << "," << candidates.ids[row];
    for (int j = 0; j < n; ++j) csv << "," << FormatNumber(candidates.values(row, j));
    csv << "," << FormatNumber(result.criterion[k]) << "\n";
  }
  WriteOutputFile(flags.Get("out"), csv.str());

  Eigen::MatrixXd measured(keep.rows() + static_cast<Eigen::Index>(result.chosen.size()), n);
  measured << keep, candidates.values(result.chosen, Eigen::all);
  IdentifiabilityReport report;
  const Eigen::VectorXd stddev =
      PredictedParameterStddev(*model, model->NominalParameters(), measured, noise, &report);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out << "chose " << result.chosen.size() << " of " << candidates.values.rows() << " candidates"
      << (keep.rows() > 0 ? " after " + std::to_string(keep.rows()) + " kept poses" : "") << " by "
      << flags.Get("criterion") << " (" << result.exchanges << " exchanges) in " << FormatNumber(seconds)
      << " s; criterion " << FormatNumber(result.criterion.back()) << "\n"
      << "model " << model->Name() << ": rank " << report.rank << " of " << model->NumParameters()
      << ", condition number " << FormatNumber(report.condition_number) << "; predicted std-devs at "
      << FormatNumber(noise) << " mm noise:\n";
  const std::vector<ParameterInfo>& info = model->Parameters();
  for (int k : report.free) {
    out << "  " << info[k].name << " " << FormatNumber(stddev(k)) << " " << ParameterUnitToString(info[k].unit)
        << "\n";
  }
  out << "wrote " << flags.Get("out") << "\n";
  return kExitOk;
}

}  // namespace cli
}  // namespace idcal

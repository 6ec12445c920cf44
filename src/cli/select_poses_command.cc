// `idcal select-poses`: which poses to measure (calibration/pose_selection.h).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <sstream>

#include "idcal/calibration/pose_selection.h"
#include "idcal/cli/commands.h"
#include "idcal/cli/flags.h"
#include "idcal/core/error.h"
#include "idcal/data/numeric_table.h"
#include "idcal/experiment/config_loader.h"
#include "idcal/pipeline/pipeline_config.h"
#include "output_files.h"

namespace idcal {
namespace cli {
namespace {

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

// The command's own keys (flags and --set KEY=VALUE address them).
struct SelectPosesOptions {
  std::string candidates;  // CSV of candidate joint vectors
  std::string exclude;     // CSV of joint-space boxes
  std::string keep;        // CSV of poses already measured
  PoseGenerationOptions generate;
  PoseSelectionOptions selection;
  double noise = 0.05;  // [mm] per coordinate, for the predicted std-devs

  void DeclareFields(FieldVisitor* v) {
    v->Visit(Field("candidates", "CSV with q1..qn [rad] (and optionally id) to choose from")
                 .Path(),
             &candidates);
    v->Section(Field("generate", "candidates generated inside the robot's joint limits"),
               FieldsOf(&generate));
    v->Visit(Field("exclude", "CSV of joint-space boxes (q1_min, q1_max, ..) no candidate may "
                              "lie in")
                 .Path(),
             &exclude);
    v->Visit(Field("keep", "CSV with q1..qn of poses already measured (sequential design)").Path(),
             &keep);
    v->Section(Field("selection", "the selection rule"), FieldsOf(&selection));
    v->Visit(Field("noise", "measurement noise per coordinate [mm] for the predicted std-devs")
                 .Above(0),
             &noise);
  }
};

// Every key the flags set: the command's own and an experiment's calibration section (the
// model whose Jacobian is scored).
void DeclareSelectPosesKeys(FieldVisitor* v, SelectPosesOptions* own, GeometryOptions* geometry) {
  own->DeclareFields(v);
  v->Section(PipelineConfig::CalibrationSection(),
             [geometry](FieldVisitor* s) { geometry->DeclareFields(s, true); });
}

const DeclaredFlags& SelectPosesFlags() {
  static const DeclaredFlags flags = [] {
    SelectPosesOptions own;
    GeometryOptions geometry;
    return DeclaredFlags(
        {
            KeyFlag("candidates", "candidates", "FILE"),
            KeyFlag("generate", "generate.count", "N"),
            KeyFlag("sampling", "generate.sampling"),
            KeyFlag("exclude", "exclude", "FILE"),
            KeyFlag("count", "selection.count", "K").Required(),
            KeyFlag("model", "calibration.model", "NAME"),
            KeyFlag("robot", "calibration.robot", "NAME|FILE"),
            KeyFlag("criterion", "selection.criterion"),
            KeyFlag("keep", "keep", "FILE"),
            KeyFlag("no-exchange", "selection.exchange").Switch("false"),
            KeyFlag("seed", "generate.seed", "S"),
            KeyFlag("noise", "noise", "MM"),
        },
        [&own, &geometry](FieldVisitor* v) { DeclareSelectPosesKeys(v, &own, &geometry); });
  }();
  return flags;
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
                "prints rank, condition number and the predicted parameter std-devs. Each flag\n"
                "sets the key it names; --set KEY=VALUE sets any other (selection.shortlist,\n"
                "calibration.terms, ...).");
  SelectPosesFlags().AddTo(&flags);
  flags.Add({"set", "KEY=VALUE", "set a key of the command (selection.*, generate.*) or of the "
                                 "model (calibration.*), e.g. calibration.terms=[...]", ""})
      .Add({"out", "FILE", "output CSV of the chosen poses", "", true})
      .Add({"force", "", "replace FILE", ""});
  std::vector<ConfigOverride> sets;
  if (!ParseCommandLine(args, &flags, &sets, out)) return kExitOk;
  const auto t0 = std::chrono::steady_clock::now();
  // The flags and --set: calibration.* keys configure the model as in an experiment (robot files
  // read, names checked); the others are the command's own.
  std::vector<ConfigOverride> model_keys, own_keys;
  for (const ConfigOverride& o : SelectPosesFlags().Overrides(flags, sets)) {
    (o.path.rfind("calibration.", 0) == 0 ? model_keys : own_keys).push_back(o);
  }
  SelectPosesOptions options;
  ReadOverrides(own_keys, FieldsOf(&options), "idcal select-poses");
  if (options.candidates.empty() == (options.generate.count == 0)) {
    throw InputError("select-poses: give exactly one of --candidates FILE and --generate N");
  }
  const ExperimentConfig config = ParseExperimentConfig("", "idcal select-poses", model_keys);
  const GeometryOptions geometry = config.Pipeline(0, -1).calibration;
  if (geometry.IsNominal()) throw InputError("--model: 'none' has no parameters to identify");
  const RobotGeometry robot = geometry.Robot();
  const std::unique_ptr<KinematicModel> model = geometry.CreateModel(robot, MeasurementLayout());
  const int n = model->NumJoints();

  NumericColumns candidates = CandidatePoses(options.candidates, options.generate, robot);
  if (!options.exclude.empty()) {
    const std::vector<int> rows = OutsideBoxes(candidates.values, options.exclude);
    NumericColumns kept;
    kept.values = candidates.values(rows, Eigen::all);
    for (int r : rows) kept.ids.push_back(candidates.ids[r]);
    candidates = kept;
  }
  Eigen::MatrixXd keep;
  if (!options.keep.empty()) keep = ReadJointRows(options.keep, robot).values;
  const PoseSelectionOptions& selection = options.selection;
  if (selection.count > candidates.values.rows()) {
    throw InputError("--count: " + std::to_string(selection.count) + " poses asked, only " +
                     std::to_string(candidates.values.rows()) + " candidates" +
                     (options.exclude.empty() ? "" : " outside the excluded boxes"));
  }
  CheckOutputFile(flags.Get("out"), flags.GetSwitch("force"));
  const PoseSelectionResult result =
      SelectPoses(*model, model->NominalParameters(), candidates.values, keep, selection);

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
      PredictedParameterStddev(*model, model->NominalParameters(), measured, options.noise,
                               &report);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out << "chose " << result.chosen.size() << " of " << candidates.values.rows() << " candidates"
      << (keep.rows() > 0 ? " after " + std::to_string(keep.rows()) + " kept poses" : "") << " by "
      << EnumToName(PoseCriterionNames(), selection.criterion) << " (" << result.exchanges << " exchanges) in " << FormatNumber(seconds)
      << " s; criterion " << FormatNumber(result.criterion.back()) << "\n"
      << "model " << model->Name() << ": rank " << report.rank << " of " << model->NumParameters()
      << ", condition number " << FormatNumber(report.condition_number) << "; predicted std-devs at "
      << FormatNumber(options.noise) << " mm noise:\n";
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

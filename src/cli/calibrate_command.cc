// `idcal calibrate`: its flags are config keys (each flag is an override of the key it names, with
// the key's description and default), so the command and a YAML experiment read the same
// declarations.
#include <iostream>
#include <memory>

#include "idcal/calibration/calibration_yaml.h"
#include "idcal/calibration/geometric_fit.h"
#include "idcal/cli/commands.h"
#include "idcal/core/error.h"
#include "idcal/core/run_directory.h"
#include "idcal/data/csv_reader.h"
#include "idcal/experiment/config_loader.h"
#include "idcal/experiment/data_loading.h"
#include "idcal/pipeline/fitted_pipeline.h"

namespace idcal {
namespace cli {
namespace {

// A flag that sets a config key.
struct KeyFlag {
  const char* flag;
  const char* key;
  const char* placeholder;
  bool required;
  bool list;  // comma-separated on the command line, a YAML list for the key
};

const std::vector<KeyFlag>& CalibrateKeyFlags() {
  static const std::vector<KeyFlag> flags = {
      {"train", "data.train", "FILE", true, false},
      {"test", "data.test", "FILE", false, false},
      {"dialect", "data.dialect", "FILE", false, false},
      {"frame", "data.frame", "base|instrument", false, false},
      {"model", "calibration.model", "NAME", true, false},
      {"robot", "calibration.robot", "NAME|FILE", false, false},
      {"base-link", "calibration.base_link", "LINK", false, false},
      {"tip-link", "calibration.tip_link", "LINK", false, false},
      {"tool-point", "calibration.tool_point", "X,Y,Z", false, true},
      {"orientation", "calibration.orientation", "true|false", false, false},
      {"weighting", "calibration.weighting", "none|std", false, false},
      {"loss", "calibration.loss", "KIND[:SCALE]", false, false},
      {"solver", "calibration.solver", "NAME", false, false},
      {"max-iterations", "calibration.max_iterations", "N", false, false},
      {"fix", "calibration.fix", "NAMES", false, true},
      {"reject-outliers", "calibration.reject_outliers", "K", false, false},
      {"pose-check", "calibration.pose_check", "error|warning", false, false},
  };
  return flags;
}

// YAML for a comma-separated flag value: [a, b] (names quoted, numbers as written).
std::string ListValue(const std::vector<std::string>& items, bool numbers) {
  std::string text = "[";
  for (size_t i = 0; i < items.size(); ++i) {
    text += (i > 0 ? ", " : "") + (numbers ? items[i] : ToFlowYamlText(ConfigNode::String(items[i])));
  }
  return text + "]";
}

const DescribedField& KeyField(const KeyFlag& flag) {
  static const std::vector<DescribedField> fields = [] {
    ExperimentConfig defaults;
    return DescribeFields(FieldsOf(&defaults));
  }();
  for (const DescribedField& field : fields) {
    if (field.path == flag.key) return field;
  }
  throw std::logic_error(std::string("calibrate: no config key ") + flag.key);
}

// The flag's help and default, from the key's declaration.
FlagSpec FlagFor(const KeyFlag& flag) {
  {
    const DescribedField& field = KeyField(flag);
    std::string help = field.spec.description + " (key " + flag.key + ")";
    const std::string allowed = AllowedText(field.spec);
    if (!allowed.empty()) help += ": " + allowed;
    std::string default_text = flag.required || field.default_text == "null" ? "" : field.default_text;
    if (flag.list && default_text == "[]") default_text = "";
    return {flag.flag, flag.placeholder, help, default_text, flag.required};
  }
}

// The flag's value as YAML: names and paths as strings whatever they look like, numbers as
// written, lists from comma-separated items.
std::string FlagValue(const KeyFlag& flag, const FlagSet& flags) {
  const FieldKind kind = KeyField(flag).spec.kind;
  if (flag.list) return ListValue(flags.GetList(flag.flag), kind == FieldKind::kNumberList);
  const bool text = kind == FieldKind::kString || kind == FieldKind::kPath ||
                    kind == FieldKind::kChoice;
  return text ? ToFlowYamlText(ConfigNode::String(flags.Get(flag.flag))) : flags.Get(flag.flag);
}

}  // namespace

int RunCalibrate(const std::vector<std::string>& input, std::ostream& out) {
  FlagSet flags("calibrate",
                "Geometric calibration of one kinematic error model (Levenberg-Marquardt, Ceres)\n"
                "on the measured points (and orientations with --orientation true). With\n"
                "--frame instrument the tracker <- base transform and the tool are registered\n"
                "first. Unidentifiable parameters are found from the Jacobian at the nominal\n"
                "parameters and held fixed. Writes calibration.yaml, residuals.csv and\n"
                "metrics.json (errors in the base frame) into a new directory. Each flag sets the\n"
                "config key it names; --set KEY=VALUE sets any other key.");
  for (const KeyFlag& flag : CalibrateKeyFlags()) flags.Add(FlagFor(flag));
  flags.Add({"set", "KEY=VALUE", "set a config key, e.g. calibration.rank_tolerance=1e-5 "
                                 "(repeatable)", ""})
      .Add({"out", "DIR", "new output directory (written atomically)", "", true})
      .Add({"force", "", "replace DIR if it exists and is not empty", ""});
  std::vector<std::string> args = input;
  const ConfigArguments positional = TakeConfigArguments(&args);
  if (!positional.config_path.empty()) {
    throw InputError("idcal calibrate: unexpected argument '" + positional.config_path +
                     "' (see --help)");
  }
  flags.Parse(args);
  if (flags.HelpRequested()) {
    out << flags.Help();
    return kExitOk;
  }
  std::vector<ConfigOverride> overrides;
  for (const KeyFlag& flag : CalibrateKeyFlags()) {
    if (!flags.Has(flag.flag)) continue;
    overrides.push_back({flag.key, FlagValue(flag, flags), std::string("--") + flag.flag});
  }
  for (const ConfigOverride& o : positional.overrides) overrides.push_back(o);
  const ExperimentConfig config = ParseExperimentConfig("", "idcal calibrate", overrides);
  const PipelineConfig pipeline = config.Pipeline(0, -1);
  if (pipeline.calibration.IsNominal()) {
    throw InputError("--model: 'none' is not a model to calibrate");
  }
  const CalibratorOptions& options = pipeline.calibration.calibrator;
  const ExperimentTables tables = LoadExperimentTables(config);
  const PoseDataset& train = tables.train;
  // Registration (instrument frame), the nominal-error check and the calibration, as in `run`.
  const GeometricFit stage = GeometricFit::Fit(pipeline.Geometry(), train);
  const KinematicModel& model = *stage.model();
  const CalibrationSummary& summary = *stage.calibration();
  const PoseDataset train_base = stage.InBase(train);
  std::unique_ptr<PoseDataset> test;
  if (tables.test) test = std::make_unique<PoseDataset>(stage.InBase(*tables.test));
  const JsonValue metrics = stage.ToJson(train, tables.test ? &*tables.test : nullptr);
  // Never a non-finite result: nothing is written.
  const Eigen::MatrixXd fitted = model.Positions(summary.parameters, train_base.q);
  if (!summary.parameters.allFinite() || !fitted.allFinite()) {
    throw std::runtime_error("the calibration produced non-finite parameters or positions; "
                             "nothing written to " + flags.Get("out"));
  }
  RunDirectory run = RunDirectory::Create(flags.Get("out"), flags.GetSwitch("force"));
  run.WriteFile("calibration.yaml", CalibrationYaml(model, summary, options, stage.registration()));
  run.WriteFile("residuals.csv", ResidualsCsv(model, summary.parameters, train_base, test.get()));
  run.WriteFile("metrics.json", metrics.Dump() + "\n");
  run.Commit();
  for (const std::string& w : stage.warnings()) std::cerr << "warning: " << w << "\n";
  if (!stage.outliers().empty()) {
    std::cerr << "warning: " << stage.outliers().size() << " outlier pose(s) beyond "
              << pipeline.calibration.outlier_threshold << " robust std-devs: "
              << OutliersText(stage.outliers()) << "\n";
  }
  if (const Registration* r = stage.registration(); r != nullptr && r->frame) {
    out << "registered instrument <- base on " << r->num_poses << " poses: nominal error "
        << r->mean_mm << " mm mean, " << r->max_mm << " mm max; tool point "
        << r->tool_points[0].transpose() << " mm\n";
  }
  const auto line = [&](const char* label, const JsonValue* stats) {
    if (stats == nullptr || stats->IsNull()) return;
    out << "  " << label << ": n=" << stats->Find("n")->AsInteger()
        << " mean=" << stats->Find("mean_mm")->AsNumber()
        << " mm max=" << stats->Find("max_mm")->AsNumber() << " mm\n";
  };
  out << "model " << model.Name() << " on " << train.NumPoses() << " poses: "
      << (summary.usable ? "usable" : "NOT usable") << ", " << summary.iterations
      << " iterations, " << summary.seconds * 1e3 << " ms; rank " << summary.identifiability.rank
      << " of " << model.NumParameters() << ", " << summary.identifiability.fixed.size()
      << " fixed\n";
  line("nominal train", metrics.Find("nominal_train"));
  line("calibrated train", metrics.Find("train"));
  line("nominal test", metrics.Find("nominal_test"));
  line("calibrated test", metrics.Find("test"));
  out << "wrote " << run.final_path() << "\n";
  return summary.usable ? kExitOk : kExitInternal;
}

}  // namespace cli
}  // namespace idcal

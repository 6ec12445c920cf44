#include <memory>

#include "idcal/cli/calibration_report.h"
#include "idcal/cli/commands.h"
#include "idcal/core/error.h"
#include "idcal/core/error_stats.h"
#include "idcal/core/run_directory.h"
#include "idcal/data/csv_reader.h"
#include "idcal/kinematics/model_factory.h"

namespace idcal {
namespace cli {

void AddCalibrationFlags(FlagSet* flags) {
  flags->Add({"robot", "NAME", "nominal robot preset: ur10 | ur10e", "ur10"})
      .Add({"loss", "KIND[:SCALE]", "robust loss on each pose's residual norm [mm]: none | huber | "
                                    "cauchy | soft_l1, e.g. huber:0.5", "none"})
      .Add({"solver", "NAME", "linear solver: dense_qr | sparse_cholesky (SuiteSparse, for large "
                              "pose sets)", "dense_qr"})
      .Add({"max-iterations", "N", "Levenberg-Marquardt iteration limit", "200"})
      .Add({"fix", "NAMES", "comma-separated parameters to hold fixed besides the unidentifiable "
                            "ones", ""})
      .Add({"out", "DIR", "new output directory (written atomically)", "", true})
      .Add({"force", "", "replace DIR if it exists and is not empty", ""});
}

CalibratorOptions CalibratorOptionsFromFlags(const FlagSet& flags) {
  CalibratorOptions options;
  options.loss = ParseLossSpec(flags.Get("loss"));
  if (!StringToLinearSolverKind(flags.Get("solver"), &options.linear_solver)) {
    throw InputError("--solver: unknown linear solver '" + flags.Get("solver") +
                     "' (valid: dense_qr, sparse_cholesky)");
  }
  options.max_iterations = flags.GetInt("max-iterations");
  if (options.max_iterations < 1) throw InputError("--max-iterations must be >= 1");
  options.identifiability.force_fixed = flags.GetList("fix");
  return options;
}

namespace {

void CheckJoints(const PoseDataset& data, const KinematicModel& model) {
  if (data.NumJoints() != model.NumJoints()) {
    throw InputError(data.source, 1, "q" + std::to_string(data.NumJoints()),
                     "file has " + std::to_string(data.NumJoints()) + " joints, robot '" +
                         model.RobotName() + "' has " + std::to_string(model.NumJoints()));
  }
}

}  // namespace

int RunCalibrate(const std::vector<std::string>& args, std::ostream& out) {
  FlagSet flags("calibrate",
                "Geometric calibration of one kinematic error model (Levenberg-Marquardt, Ceres)\n"
                "on position-only measurements. Unidentifiable parameters are found from the\n"
                "Jacobian at the nominal parameters and held fixed. Writes calibration.yaml,\n"
                "residuals.csv and metrics.json into a new directory.");
  flags.Add({"train", "FILE", "pose CSV to calibrate on", "", true})
      .Add({"test", "FILE", "pose CSV to evaluate on (not used for fitting)", ""})
      .Add({"model", "NAME", "kinematic error model: dh | mdh | poe | cpc | mcpc", "", true});
  AddCalibrationFlags(&flags);
  flags.Parse(args);
  if (flags.HelpRequested()) {
    out << flags.Help();
    return kExitOk;
  }
  const CalibratorOptions options = CalibratorOptionsFromFlags(flags);
  const std::unique_ptr<KinematicModel> model =
      CreateKinematicModel(flags.Get("model"), RobotPreset(flags.Get("robot")));
  const PoseDataset train = ReadPoseCsv(flags.Get("train"));
  CheckJoints(train, *model);
  std::unique_ptr<PoseDataset> test;
  if (flags.Has("test")) {
    test = std::make_unique<PoseDataset>(ReadPoseCsv(flags.Get("test")));
    CheckJoints(*test, *model);
  }
  RunDirectory run = RunDirectory::Create(flags.Get("out"), flags.GetSwitch("force"));

  const CalibrationSummary summary = Calibrate(*model, train.q, train.measured, options);
  const JsonValue metrics = CalibrationMetrics(*model, summary, options, train, test.get());
  run.WriteFile("calibration.yaml", CalibrationYaml(*model, summary, options));
  run.WriteFile("residuals.csv", ResidualsCsv(*model, summary.parameters, train, test.get()));
  run.WriteFile("metrics.json", metrics.Dump() + "\n");
  run.Commit();

  const auto line = [&](const char* label, const JsonValue* stats) {
    if (stats == nullptr || stats->IsNull()) return;
    out << "  " << label << ": n=" << stats->Find("n")->AsInteger()
        << " mean=" << stats->Find("mean_mm")->AsNumber()
        << " mm max=" << stats->Find("max_mm")->AsNumber() << " mm\n";
  };
  out << "model " << model->Name() << " on " << train.NumPoses() << " poses: "
      << (summary.usable ? "usable" : "NOT usable") << ", " << summary.iterations
      << " iterations, " << summary.seconds * 1e3 << " ms; rank " << summary.identifiability.rank
      << " of " << model->NumParameters() << ", " << summary.identifiability.fixed.size()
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

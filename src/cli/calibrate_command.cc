// `idcal calibrate`: its flags are config keys (each flag is an override of the key it names, with
// the key's description and default), so the command and a YAML experiment read the same
// declarations.
#include <cstdio>
#include <iostream>
#include <utility>
#include <vector>
#include <memory>

#include "idcal/report/html_report.h"
#include "idcal/calibration/calibration_yaml.h"
#include "idcal/calibration/drift.h"
#include "idcal/calibration/geometric_fit.h"
#include "idcal/cli/commands.h"
#include "idcal/cli/flags.h"
#include "idcal/core/error.h"
#include "idcal/core/run_directory.h"
#include "idcal/data/csv_reader.h"
#include "idcal/experiment/config_loader.h"
#include "idcal/experiment/data_loading.h"
#include "idcal/experiment/spectrum_figure.h"
#include "idcal/kinematics/model_factory.h"
#include "idcal/pipeline/fitted_pipeline.h"

namespace idcal {
namespace cli {
namespace {

// The flags of `calibrate`: config keys of an experiment.
const DeclaredFlags& CalibrateFlags() {
  static const DeclaredFlags flags = [] {
    ExperimentConfig defaults;
    return DeclaredFlags(
        {
            KeyFlag("train", "data.train", "FILE").Required(),
            KeyFlag("test", "data.test", "FILE"),
            KeyFlag("dialect", "data.dialect", "FILE"),
            KeyFlag("frame", "data.frame", "base|instrument"),
            KeyFlag("model", "calibration.model", "NAME")
                .Required()
                .Help("the kinematic error model to calibrate (one): " + JoinNames(KinematicModelNames())),
            KeyFlag("robot", "calibration.robot", "NAME|FILE"),
            KeyFlag("base-link", "calibration.base_link", "LINK"),
            KeyFlag("tip-link", "calibration.tip_link", "LINK"),
            KeyFlag("tool-point", "calibration.tool_point", "X,Y,Z").List(),
            KeyFlag("orientation", "calibration.orientation", "true|false"),
            KeyFlag("weighting", "calibration.weighting", "none|std"),
            KeyFlag("loss", "calibration.loss", "KIND[:SCALE]"),
            KeyFlag("solver", "calibration.solver", "NAME"),
            KeyFlag("max-iterations", "calibration.max_iterations", "N"),
            KeyFlag("fix", "calibration.fix", "NAMES").List(),
            KeyFlag("reject-outliers", "calibration.reject_outliers", "K"),
            KeyFlag("pose-check", "calibration.pose_check", "error|warning"),
        },
        FieldsOf(&defaults));
  }();
  return flags;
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
  CalibrateFlags().AddTo(&flags);
  flags.Add({"set", "KEY=VALUE", "set a config key, e.g. calibration.rank_tolerance=1e-5 "
                                 "(repeatable)", ""})
      .Add({"out", "DIR", "new output directory (written atomically)", "", true})
      .Add({"force", "", "replace DIR if it exists and is not empty", ""});
  std::vector<ConfigOverride> sets;
  if (!ParseCommandLine(input, &flags, &sets, out)) return kExitOk;
  const std::vector<ConfigOverride> overrides = CalibrateFlags().Overrides(flags, sets);
  const ExperimentConfig config = ParseExperimentConfig("", "idcal calibrate", overrides);
  const PipelineConfig pipeline = config.Pipeline(0, -1);
  if (config.models.size() > 1) {
    throw InputError("--model: calibrate fits one model; compare several with idcal run (a config "
                     "with calibration.model: [dh, mdh, ...])");
  }
  if (pipeline.calibration.IsNominal()) {
    throw InputError("--model: 'none' is not a model to calibrate");
  }
  const CalibratorOptions& options = pipeline.calibration.calibrator;
  const ExperimentTables tables = LoadExperimentTables(config);
  for (const std::string& w : tables.warnings) std::cerr << "warning: " << w << "\n";
  const PoseDataset& train = tables.train;
  // Registration (instrument frame), the nominal-error check and the calibration, as in `run`.
  const GeometricFit stage = GeometricFit::Fit(pipeline.Geometry(), train);
  const KinematicModel& model = *stage.model();
  const CalibrationSummary& summary = *stage.calibration();
  const PoseDataset train_base = stage.InBase(train);
  std::unique_ptr<PoseDataset> test;
  if (tables.test) test = std::make_unique<PoseDataset>(stage.InBase(*tables.test));
  const ResidualSpectrum final_spectrum = stage.Spectrum(train);
  const JsonValue metrics =
      stage.ToJson(train, tables.test ? &*tables.test : nullptr, final_spectrum);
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
  // The residual spectrum per joint: of the geometry (before a joint map) and of the result.
  std::vector<std::pair<std::string, ResidualSpectrum>> spectra;
  if (const JointMapResult* map = stage.map()) {
    spectra.emplace_back("geometry", map->spectrum);
    run.WriteFile("map_selection.csv", map->LogCsv());
  }
  spectra.emplace_back(stage.map() != nullptr ? "with map" : "", final_spectrum);
  std::string spectrum_csv = ResidualSpectrum::CsvHeader("residual");
  for (const auto& [label, spectrum] : spectra) {
    spectrum_csv += spectrum.CsvRows(label.empty() ? std::string("geometry") : label);
  }
  run.WriteFile("spectrum.csv", spectrum_csv);
  bool figure = false;
  if (config.outputs.figures && GnuplotAvailable()) {
    RenderFigures({SpectrumFigure(spectra, "Residual spectrum per joint (training poses)")}, &run);
    figure = true;
  }
  if (config.outputs.report) WriteStagedReport(&run);  // last: it reads every file above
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
  const auto line = [&](const char* label, const ConfigNode* stats) {
    if (stats == nullptr || stats->IsNull()) return;
    out << "  " << label << ": n=" << stats->Find("n")->AsInteger()
        << " mean=" << stats->Find("mean_mm")->AsNumber()
        << " mm max=" << stats->Find("max_mm")->AsNumber() << " mm\n";
  };
  out << "model " << model.Name() << " on " << train.NumPoses() << " poses: "
      << (summary.usable ? "usable" : "NOT usable") << ", " << summary.iterations
      << " iterations" << (summary.converged ? "" : " (NOT converged)") << ", "
      << summary.seconds * 1e3 << " ms; " << summary.identifiability.free.size() << " of "
      << model.NumParameters() << " parameters free (" << summary.identifiability.fixed.size()
      << " fixed; Jacobian rank " << summary.identifiability.rank << ")\n";
  line("nominal train", metrics.Find("nominal_train"));
  line("calibrated train", metrics.Find("train"));
  line("nominal test", metrics.Find("nominal_test"));
  line("calibrated test", metrics.Find("test"));
  if (const JointMapResult* map = stage.map()) {
    char buffer[256];
    std::snprintf(buffer, sizeof(buffer),
                  "joint map: %s (weight %g, %s fit); inner-CV RMS %.4g -> %.4g mm; %.3g s\n",
                  map->Empty() ? "none chosen" : map->OrdersText().c_str(), map->weight,
                  EnumToName(JointMapFitNames(), map->fit).c_str(), map->cv_rms_start_mm,
                  map->cv_rms_mm, map->seconds);
    out << buffer;
  }
  if (const JointMapResult* map = stage.map()) {
    out << "strongest orders of the geometric residuals: " << map->spectrum.Text() << "\n";
    out << "strongest orders after the map: " << final_spectrum.Text() << "\n";
  } else {
    out << "strongest orders of the residuals: " << final_spectrum.Text() << "\n";
  }
  if (const std::string drift = DriftText(MeasureDrift(stage.InBase(train), stage.Residuals(train)));
      !drift.empty()) {
    out << drift << "\n";
  }
  if (const ConfigNode* support = metrics.Find("support"); support != nullptr) {
    const ConfigNode* outside = support->Find("test_outside_share");
    const ConfigNode* far = support->Find("test_far_share");
    if (outside != nullptr && far != nullptr) {
      char buffer[256];
      std::snprintf(buffer, sizeof(buffer),
                    "support: %.0f %% of the test poses outside the training joint ranges, %.0f %% "
                    "far from every training pose\n",
                    100.0 * outside->AsNumber(), 100.0 * far->AsNumber());
      out << buffer;
    }
  }
  if (!figure && config.outputs.figures) out << "no spectrum figure: gnuplot not found\n";
  out << "wrote " << run.final_path() << "\n";
  return summary.usable ? kExitOk : kExitInternal;
}

}  // namespace cli
}  // namespace idcal

#include <cstdio>
#include <memory>
#include <sstream>

#include "idcal/cli/calibration_report.h"
#include "idcal/cli/commands.h"
#include "idcal/core/error.h"
#include "idcal/core/error_stats.h"
#include "idcal/core/run_directory.h"
#include "idcal/data/csv_reader.h"
#include "idcal/data/split.h"
#include "idcal/kinematics/model_factory.h"

namespace idcal {
namespace cli {
namespace {

struct ModelComparison {
  std::string model;
  int num_parameters = 0;
  CalibrationSummary full;  // calibrated on every pose
  ErrorStats nominal_all, in_sample;
  std::vector<ErrorStats> held_out, nominal_held_out;
  std::vector<int> iterations;
  std::vector<bool> usable;
};

std::vector<double> Field(const std::vector<ErrorStats>& stats, double ErrorStats::*field) {
  std::vector<double> out;
  for (const ErrorStats& s : stats) out.push_back(s.*field);
  return out;
}

JsonValue HeldOutJson(const std::vector<ErrorStats>& stats) {
  JsonValue out = JsonValue::Object();
  out.Set("mean_mm", ToJson(Summarize(Field(stats, &ErrorStats::mean_mm))));
  out.Set("max_mm", ToJson(Summarize(Field(stats, &ErrorStats::max_mm))));
  out.Set("rms_mm", ToJson(Summarize(Field(stats, &ErrorStats::rms_mm))));
  return out;
}

std::string Fmt(const char* format, double a, double b = 0) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, a, b);
  return buffer;
}

}  // namespace

int RunCompare(const std::vector<std::string>& args, std::ostream& out) {
  FlagSet flags("compare",
                "Calibrates every listed kinematic error model on one pose file: nominal and\n"
                "in-sample errors, identifiability (rank, condition number), and the held-out error\n"
                "over seeded random train/test splits (each model sees the same splits).\n"
                "Writes metrics.json, splits.csv, table.md and table.csv into a new directory\n"
                "and prints the table.");
  flags.Add({"data", "FILE", "pose CSV", "", true})
      .Add({"models", "LIST", "comma-separated models", "dh,mdh,poe,cpc,mcpc"})
      .Add({"splits", "R", "number of random train/test splits (0 = none)", "20"})
      .Add({"train-size", "N", "training poses per split", "42"})
      .Add({"seed", "S", "seed of the splits", "0"});
  AddCalibrationFlags(&flags);
  flags.Parse(args);
  if (flags.HelpRequested()) {
    out << flags.Help();
    return kExitOk;
  }
  CalibratorOptions options = CalibratorOptionsFromFlags(flags);
  const RobotGeometry robot = RobotPreset(flags.Get("robot"));
  const std::vector<std::string> names = flags.GetList("models");
  std::vector<std::unique_ptr<KinematicModel>> models;
  for (const std::string& name : names) models.push_back(CreateKinematicModel(name, robot));
  if (models.empty()) throw InputError("--models: no model given");
  const PoseDataset data = ReadPoseCsv(flags.Get("data"));
  if (data.NumJoints() != robot.NumJoints()) {
    throw InputError(data.source, 1, "q", "file has " + std::to_string(data.NumJoints()) +
                                              " joints, robot has " +
                                              std::to_string(robot.NumJoints()));
  }
  const int repeats = flags.GetInt("splits");
  const int train_size = flags.GetInt("train-size");
  if (repeats < 0) throw InputError("--splits must be >= 0");
  if (repeats > 0 && (train_size <= 0 || train_size >= data.NumPoses())) {
    throw InputError("--train-size must be in [1, " + std::to_string(data.NumPoses() - 1) + "]");
  }
  const unsigned long long seed = flags.GetUnsigned("seed");
  RunDirectory run = RunDirectory::Create(flags.Get("out"), flags.GetSwitch("force"));
  const std::vector<TrainTestSplit> splits =
      repeats > 0 ? RandomSplits(data.NumPoses(), train_size, repeats, seed)
                  : std::vector<TrainTestSplit>();

  std::vector<ModelComparison> results;
  std::ostringstream splits_csv;
  splits_csv << "model,split,train_n,test_n,test_mean_mm,test_max_mm,test_rms_mm,"
                "nominal_test_mean_mm,iterations,usable,test_ids\n";
  for (const auto& model : models) {
    ModelComparison r;
    r.model = model->Name();
    r.num_parameters = model->NumParameters();
    r.full = Calibrate(*model, data.q, data.measured, options);
    r.nominal_all =
        PositionErrorStats(model->Positions(model->NominalParameters(), data.q), data.measured);
    r.in_sample = PositionErrorStats(model->Positions(r.full.parameters, data.q), data.measured);
    CalibratorOptions split_options = options;
    split_options.compute_covariance = false;
    for (size_t s = 0; s < splits.size(); ++s) {
      const PoseDataset train = data.Subset(splits[s].train);
      const PoseDataset test = data.Subset(splits[s].test);
      const CalibrationSummary fit = Calibrate(*model, train.q, train.measured, split_options);
      r.held_out.push_back(PositionErrorStats(model->Positions(fit.parameters, test.q), test.measured));
      r.nominal_held_out.push_back(PositionErrorStats(
          model->Positions(model->NominalParameters(), test.q), test.measured));
      r.iterations.push_back(fit.iterations);
      r.usable.push_back(fit.usable);
      std::string test_ids;
      for (long long id : test.ids) test_ids += (test_ids.empty() ? "" : " ") + std::to_string(id);
      char row[256];
      std::snprintf(row, sizeof(row), "%s,%zu,%d,%d,%.9g,%.9g,%.9g,%.9g,%d,%s,", r.model.c_str(),
                    s, train.NumPoses(), test.NumPoses(), r.held_out.back().mean_mm,
                    r.held_out.back().max_mm, r.held_out.back().rms_mm,
                    r.nominal_held_out.back().mean_mm, fit.iterations,
                    fit.usable ? "true" : "false");
      splits_csv << row << test_ids << "\n";
    }
    results.push_back(std::move(r));
  }

  // Table: one row per model.
  std::ostringstream md, csv;
  md << "| model | params | rank | cond | nominal mean/max [mm] | in-sample mean/max [mm] | "
        "held-out mean [mm] (" << splits.size() << " splits of " << train_size << "/"
     << data.NumPoses() - train_size << ") | held-out max [mm] | solve [ms] |\n";
  md << "|---|---|---|---|---|---|---|---|---|\n";
  csv << "model,parameters,rank,condition_number,nominal_mean_mm,nominal_max_mm,in_sample_mean_mm,"
         "in_sample_max_mm,held_out_mean_mm,held_out_mean_std_mm,held_out_max_mm,solve_ms\n";
  JsonValue model_list = JsonValue::Array();
  for (const ModelComparison& r : results) {
    const MeanStd held_mean = Summarize(Field(r.held_out, &ErrorStats::mean_mm));
    const MeanStd held_max = Summarize(Field(r.held_out, &ErrorStats::max_mm));
    const IdentifiabilityReport& id = r.full.identifiability;
    md << "| " << r.model << " | " << r.num_parameters << " | " << id.rank << " | "
       << Fmt("%.1f", id.condition_number) << " | "
       << Fmt("%.3f / %.3f", r.nominal_all.mean_mm, r.nominal_all.max_mm) << " | "
       << Fmt("%.3f / %.3f", r.in_sample.mean_mm, r.in_sample.max_mm) << " | "
       << (splits.empty() ? std::string("-") : Fmt("%.3f ± %.3f", held_mean.mean, held_mean.std))
       << " | " << (splits.empty() ? std::string("-") : Fmt("%.3f", held_max.mean)) << " | "
       << Fmt("%.1f", r.full.seconds * 1e3) << " |\n";
    char row[512];
    std::snprintf(row, sizeof(row), "%s,%d,%d,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.6g\n",
                  r.model.c_str(), r.num_parameters, id.rank, id.condition_number,
                  r.nominal_all.mean_mm, r.nominal_all.max_mm, r.in_sample.mean_mm,
                  r.in_sample.max_mm, held_mean.mean, held_mean.std, held_max.mean,
                  r.full.seconds * 1e3);
    csv << row;

    const KinematicModel& model = *models[model_list.Size()];
    JsonValue entry = JsonValue::Object();
    entry.Set("model", r.model);
    entry.Set("nominal", ToJson(r.nominal_all));
    entry.Set("in_sample", ToJson(r.in_sample));
    entry.Set("identifiability", IdentifiabilityJson(model, id));
    JsonValue solver = JsonValue::Object();
    solver.Set("usable", r.full.usable);
    solver.Set("converged", r.full.converged);
    solver.Set("iterations", r.full.iterations);
    solver.Set("seconds", r.full.seconds);
    entry.Set("solver", solver);
    entry.Set("held_out", splits.empty() ? JsonValue() : HeldOutJson(r.held_out));
    entry.Set("nominal_held_out", splits.empty() ? JsonValue() : HeldOutJson(r.nominal_held_out));
    int unusable = 0;
    for (bool u : r.usable) unusable += u ? 0 : 1;
    entry.Set("unusable_splits", unusable);
    model_list.Push(entry);
  }
  JsonValue metrics = JsonValue::Object();
  metrics.Set("data", data.source);
  metrics.Set("poses", data.NumPoses());
  metrics.Set("robot", robot.name);
  metrics.Set("loss", LossSpecToString(options.loss));
  JsonValue protocol = JsonValue::Object();
  protocol.Set("kind", splits.empty() ? "none" : "repeated_random");
  protocol.Set("splits", static_cast<int>(splits.size()));
  protocol.Set("train_size", train_size);
  protocol.Set("seed", static_cast<long long>(seed));
  metrics.Set("protocol", protocol);
  metrics.Set("models", model_list);

  run.WriteFile("metrics.json", metrics.Dump() + "\n");
  run.WriteFile("splits.csv", splits_csv.str());
  run.WriteFile("table.md", md.str());
  run.WriteFile("table.csv", csv.str());
  run.Commit();
  out << md.str() << "wrote " << run.final_path() << "\n";
  return kExitOk;
}

}  // namespace cli
}  // namespace idcal

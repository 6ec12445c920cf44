// The machine-readable files of a run: metrics.json, per_split.csv, predictions.csv and
// tuning_log.json.
#include <cstdio>
#include <ctime>
#include <map>
#include <sstream>

#include "experiment_results.h"
#include "idcal/core/json_writer.h"
#include "idcal/core/statistics.h"

namespace idcal {
namespace internal {
namespace {

std::vector<double> Field(const std::vector<ErrorStats>& stats, double ErrorStats::*field) {
  std::vector<double> out;
  for (const ErrorStats& s : stats) out.push_back(s.*field);
  return out;
}

// {"test": {mean_mm, mean_mm_std, max_mm, max_mm_std, rms_mm, rms_mm_std, p95_mm, p95_mm_std}}
// over the splits.
JsonValue SplitStatsJson(const std::vector<ErrorStats>& per_split) {
  JsonValue test = JsonValue::Object();
  for (const auto& [key, field] : {std::pair<const char*, double ErrorStats::*>{"mean_mm", &ErrorStats::mean_mm},
                                   {"max_mm", &ErrorStats::max_mm},
                                   {"rms_mm", &ErrorStats::rms_mm},
                                   {"p95_mm", &ErrorStats::p95_mm}}) {
    const MeanStd s = Summarize(Field(per_split, field));
    test.Set(key, s.mean);
    test.Set(std::string(key) + "_std", s.std);
  }
  JsonValue out = JsonValue::Object();
  out.Set("test", test);
  return out;
}

std::vector<ErrorStats> StageStats(const ProtocolResult& r, ErrorStats SplitOutcome::*stage) {
  std::vector<ErrorStats> out;
  for (const SplitOutcome& s : r.splits) out.push_back(s.*stage);
  return out;
}

JsonValue MeanStdJson(const ProtocolResult& r,
                      const std::vector<std::pair<std::string, std::string>>& keys) {
  JsonValue out = JsonValue::Object();
  for (const auto& [json_key, metric] : keys) {
    const MeanStd s = Summarize(r.Values(metric));
    out.Set(json_key, s.mean);
    out.Set(json_key + "_std", s.std);
  }
  return out;
}

JsonValue ParamsJson(const ParamMap& params) {
  JsonValue out = JsonValue::Object();
  for (const auto& item : params.values()) out.Set(item.first, ParamValueToString(item.second));
  return out;
}

// The term selection of a model: the choice on every training row, each split's nested choice
// with its inner CV error and its outer test error, how often each term list was chosen, and
// the optimism of the inner CV and of non-nested selection.
JsonValue SelectionJson(const ModelResult& m) {
  JsonValue out = JsonValue::Object();
  JsonValue full = JsonValue::Object();
  full.Set("terms", TermsLabel(m.full_selection->terms));
  full.Set("prior_weight", m.full_selection->prior_weight);
  full.Set("cv_mean_mm", m.full_selection->cv_mean_mm);
  out.Set("all_training_rows", full);
  JsonValue splits = JsonValue::Array();
  for (size_t s = 0; s < m.selections.size(); ++s) {
    const TermSelectionResult& sel = *m.selections[s];
    JsonValue entry = JsonValue::Object();
    entry.Set("split", static_cast<int>(s));
    entry.Set("terms", TermsLabel(sel.terms));
    entry.Set("prior_weight", sel.prior_weight);
    entry.Set("cv_mean_mm", sel.cv_mean_mm);
    entry.Set("test_mean_mm", m.held_out[s].mean_mm);
    splits.Push(entry);
  }
  out.Set("splits", splits);
  JsonValue chosen = JsonValue::Object();
  for (const SelectionChoice& c : SelectionChoices(m)) {
    chosen.Set(SelectionKey(c.terms, c.prior_weight), c.count);
  }
  out.Set("chosen", chosen);
  const MeanStd in = Summarize(SelectionInnerCv(m));
  const MeanStd held = Summarize(Field(m.held_out, &ErrorStats::mean_mm));
  out.Set("inner_cv_mean_mm", in.mean);
  out.Set("nested_test_mean_mm", held.mean);
  out.Set("inner_cv_optimism_mm", held.mean - in.mean);
  if (!m.non_nested_held_out.empty()) {
    const MeanStd non_nested = Summarize(Field(m.non_nested_held_out, &ErrorStats::mean_mm));
    out.Set("non_nested_test_mean_mm", non_nested.mean);
    out.Set("non_nested_optimism_mm", held.mean - non_nested.mean);
  }
  return out;
}

// The joint error map of a model: the choice on every training row, each split's nested choice
// with its inner CV error and its outer test error, and the optimism of the inner CV.
JsonValue MapJson(const ModelResult& m) {
  JsonValue out = JsonValue::Object();
  if (m.full_map != nullptr) {
    out.Set("all_training_rows", m.full_map->ToJson(/*with_spectrum=*/false));
  }
  JsonValue splits = JsonValue::Array();
  std::vector<double> inner, held;
  for (size_t s = 0; s < m.maps.size(); ++s) {
    const JointMapResult& map = *m.maps[s];
    JsonValue entry = JsonValue::Object();
    entry.Set("split", static_cast<int>(s));
    entry.Set("orders", map.OrdersText());
    entry.Set("weight", map.weight);
    entry.Set("geometry_weight", map.geometry_weight);
    entry.Set("fit", EnumToName(JointMapFitNames(), map.fit));
    entry.Set("cv_rms_mm", map.cv_rms_mm);
    if (std::isfinite(map.cv_mean_second_mm)) {
      const double cv = map.fit == JointMapFit::kJoint ? map.cv_mean_joint_mm : map.cv_mean_second_mm;
      entry.Set("cv_mean_mm", cv);
      inner.push_back(cv);
      held.push_back(m.held_out[s].mean_mm);
    }
    entry.Set("test_mean_mm", m.held_out[s].mean_mm);
    entry.Set("seconds", map.seconds);
    splits.Push(entry);
  }
  out.Set("splits", splits);
  if (!inner.empty()) {
    const double in = Summarize(inner).mean, test = Summarize(held).mean;
    out.Set("inner_cv_mean_mm", in);
    out.Set("nested_test_mean_mm", test);
    out.Set("inner_cv_optimism_mm", test - in);
  }
  return out;
}

// learner.stacking: auto's decisions over the splits (null when it never ran): in how many the
// learner was kept, and the inner CV errors with and without it.
JsonValue StackingJson(const ProtocolResult& result) {
  std::vector<double> with, without;
  int kept = 0;
  JsonValue per_split = JsonValue::Array();
  for (const SplitOutcome& s : result.splits) {
    if (!s.stacking.evaluated) continue;
    kept += s.stacking.kept ? 1 : 0;
    with.push_back(s.stacking.cv_learner_mm);
    without.push_back(s.stacking.cv_geometry_mm);
    per_split.Push(s.stacking.kept);
  }
  if (with.empty()) return JsonValue();
  JsonValue out = JsonValue::Object();
  out.Set("kept", kept);
  out.Set("evaluated", static_cast<int>(with.size()));
  out.Set("kept_per_split", per_split);
  out.Set("cv_learner_mean_mm", Summarize(with).mean);
  out.Set("cv_geometry_mean_mm", Summarize(without).mean);
  return out;
}

// Where a run's time went: the stages in order; per model the geometric fits of the splits and
// the fit on every training row, per learner entry and variant its protocol (fits and
// predictions on every split, the geometry shared); wall and process CPU time [s] of each (CPU
// counts every thread: cpu / wall is the parallelism reached).
JsonValue TimingsJson(const ExperimentResults& results) {
  JsonValue out = JsonValue::Object();
  out.Set("wall_seconds", results.seconds);
  out.Set("cpu_seconds", ProcessCpuSeconds());
  JsonValue stages = JsonValue::Array();
  for (const auto& [name, time] : results.stages) {
    JsonValue entry = JsonValue::Object();
    entry.Set("stage", name);
    entry.Set("wall_seconds", time.wall_seconds);
    entry.Set("cpu_seconds", time.cpu_seconds);
    stages.Push(entry);
  }
  out.Set("stages", stages);
  JsonValue geometry = JsonValue::Array();
  for (const ModelResult& m : results.models) {
    JsonValue entry = JsonValue::Object();
    entry.Set("model", m.model);
    entry.Set("split_fits_seconds", m.split_fit_seconds);
    entry.Set("split_fits_cpu_seconds", m.split_fit_cpu_seconds);
    entry.Set("full_fit_seconds", m.full_fit_seconds);
    entry.Set("full_fit_cpu_seconds", m.full_fit_cpu_seconds);
    geometry.Push(entry);
  }
  out.Set("geometry", geometry);
  JsonValue learners = JsonValue::Array();
  for (const VariantResult& v : results.variants) {
    JsonValue entry = JsonValue::Object();
    entry.Set("learner", results.Label(v));
    entry.Set("variant", VariantName(v.variant));
    entry.Set("seconds", v.result.seconds);
    entry.Set("cpu_seconds", v.result.cpu_seconds);
    learners.Push(entry);
  }
  out.Set("learners", learners);
  return out;
}

JsonValue CalibrationJson(const ModelResult& m) {
  JsonValue entry = JsonValue::Object();
  entry.Set("model", m.model);
  entry.Set("nominal", ToJson(m.nominal_all));
  entry.Set("in_sample", ToJson(m.in_sample));
  entry.Set("identifiability", m.identifiability);
  if (!m.registration.IsNull()) entry.Set("registration", m.registration);
  if (!m.warnings.empty()) {
    JsonValue warnings = JsonValue::Array();
    for (const std::string& w : m.warnings) warnings.Push(w);
    entry.Set("warnings", warnings);
  }
  JsonValue solver = JsonValue::Object();
  solver.Set("usable", m.full.usable);
  solver.Set("converged", m.full.converged);
  solver.Set("iterations", m.full.iterations);
  solver.Set("seconds", m.full.seconds);
  entry.Set("solver", solver);
  entry.Set("held_out", SplitStatsJson(m.held_out));
  entry.Set("nominal_held_out", SplitStatsJson(m.model_nominal));
  if (m.full_selection != nullptr) entry.Set("selection", SelectionJson(m));
  if (m.full_map != nullptr || !m.maps.empty()) entry.Set("map", MapJson(m));
  if (m.spectrum.max_order > 0) entry.Set("spectrum", m.spectrum.ToJson());
  if (!m.support.Empty()) {
    JsonValue support = m.support.ToJson();
    if (!m.test_outside.empty()) {
      support.Set("test_outside_share", Summarize(m.test_outside).mean);
      support.Set("test_outside_share_per_split", JsonValue::NumberArray(m.test_outside));
      support.Set("test_far_share", Summarize(m.test_far).mean);
      support.Set("test_far_share_per_split", JsonValue::NumberArray(m.test_far));
    }
    entry.Set("support", support);
  }
  if (m.reach != nullptr) entry.Set("term_reach", m.reach->ToJson());
  entry.Set("outliers", OutliersJson(m.outliers));
  JsonValue rejected = JsonValue::Array();
  for (int n : m.rejected) rejected.Push(n);
  entry.Set("rejected_per_split", rejected);
  return entry;
}

JsonValue MetricsJson(const ExperimentResults& results) {
  const ExperimentConfig& config = results.config;
  JsonValue out = JsonValue::Object();
  out.Set("experiment", config.experiment);
  JsonValue protocol = JsonValue::Object();
  protocol.Set("kind", results.protocol_kind);
  protocol.Set("splits", results.num_splits);
  protocol.Set("seed", static_cast<long long>(config.seed));
  protocol.Set("leak_free", true);
  out.Set("protocol", protocol);
  // Uncompensated and geometric errors on the test poses: of the first model (or, in paper mode,
  // of the data's columns as the first learner's protocol saw them).
  std::vector<ErrorStats> nominal, geometric;
  if (!results.models.empty()) {
    nominal = results.models.front().nominal;
    geometric = results.models.front().held_out;
  } else if (!results.variants.empty()) {
    nominal = StageStats(results.variants.front().result, &SplitOutcome::nominal);
    geometric = StageStats(results.variants.front().result, &SplitOutcome::geometric);
  }
  out.Set("nominal", SplitStatsJson(nominal));
  JsonValue geometric_json = SplitStatsJson(geometric);
  geometric_json.Set("model", config.residuals == ResidualSource::kColumns
                                  ? std::string("columns")
                                  : config.models.front());
  out.Set("geometric", geometric_json);
  JsonValue calibration = JsonValue::Array();
  for (const ModelResult& m : results.models) calibration.Push(CalibrationJson(m));
  out.Set("calibration", calibration);
  JsonValue learners = JsonValue::Array();
  for (const VariantResult& v : results.variants) {
    JsonValue entry = JsonValue::Object();
    entry.Set("name", v.learner);
    entry.Set("model", v.model);
    entry.Set("variant", VariantName(v.variant));
    entry.Set("diffusion", v.diffusion);
    entry.Set("tuned", v.variant == Variant::kTuned);
    entry.Set("leaky", v.variant == Variant::kLeaky);
    if (v.variant == Variant::kLeaky) {
      entry.Set("warning", "LEAKY ABLATION: ID-DE ran on all poses before the split; test poses "
                           "leaked into training. Not a valid accuracy estimate.");
    }
    JsonValue residual = JsonValue::Object();
    residual.Set("test", MeanStdJson(v.result, {{"mae", "residual_mae"},
                                                {"mse", "residual_mse"},
                                                {"r2", "residual_r2"}}));
    entry.Set("residual", residual);
    entry.Set("compensated", SplitStatsJson(StageStats(v.result, &SplitOutcome::compensated)));
    if (v.variant == Variant::kTuned) {
      JsonValue chosen = JsonValue::Array();
      for (const SplitOutcome& s : v.result.splits) chosen.Push(ParamsJson(s.tuned));
      entry.Set("tuned_params", chosen);
    }
    if (const JsonValue stacking = StackingJson(v.result); !stacking.IsNull()) {
      entry.Set("stacking", stacking);
    }
    learners.Push(entry);
  }
  out.Set("learners", learners);
  if (!results.transfer.empty()) {
    JsonValue transfer = JsonValue::Array();
    for (const TransferEntry& e : results.transfer) {
      JsonValue entry = JsonValue::Object();
      entry.Set("model", e.model);
      entry.Set("learner", e.learner);
      entry.Set("source_in_sample", ToJson(e.result.source_in_sample));
      entry.Set("terms", e.result.terms);
      entry.Set("map", e.result.map);
      entry.Set("prior_weight", e.result.prior_weight);
      JsonValue source_warnings = JsonValue::Array();
      for (const std::string& w : e.result.warnings) source_warnings.Push(w);
      entry.Set("source_warnings", source_warnings);
      entry.Set("learner_kept", e.result.learner_kept);
      if (e.result.stacking.evaluated) {
        JsonValue stacking = JsonValue::Object();
        stacking.Set("cv_learner_mm", e.result.stacking.cv_learner_mm);
        stacking.Set("cv_geometry_mm", e.result.stacking.cv_geometry_mm);
        entry.Set("stacking", stacking);
      }
      JsonValue support = JsonValue::Object();
      support.Set("target_outside_share", e.result.target_outside_share);
      support.Set("target_far_share", e.result.target_far_share);
      entry.Set("support", support);
      JsonValue points = JsonValue::Array();
      for (const TransferPoint& p : e.result.points) {
        JsonValue point = JsonValue::Object();
        point.Set("poses", p.poses);
        point.Set("nominal", SplitStatsJson(p.nominal));
        point.Set("geometric", SplitStatsJson(p.geometric));
        point.Set("compensated", SplitStatsJson(p.compensated));
        point.Set("condition_per_draw", JsonValue::NumberArray(p.condition));
        point.Set("predicted_std_mm_per_draw", JsonValue::NumberArray(p.predicted_std));
        JsonValue failed = JsonValue::Array();
        for (int r : p.failed) failed.Push(r);
        point.Set("failed_draws", failed);
        // The same statistics over the determined draws alone (what a user who heeds the
        // warning gets).
        std::vector<ErrorStats> determined_geometric, determined_compensated;
        for (size_t r = 0; r < p.geometric.size(); ++r) {
          if (std::find(p.failed.begin(), p.failed.end(), static_cast<int>(r)) != p.failed.end()) continue;
          determined_geometric.push_back(p.geometric[r]);
          determined_compensated.push_back(p.compensated[r]);
        }
        point.Set("determined_draws", static_cast<int>(determined_geometric.size()));
        if (!determined_geometric.empty()) {
          point.Set("geometric_determined", SplitStatsJson(determined_geometric));
          point.Set("compensated_determined", SplitStatsJson(determined_compensated));
        }
        points.Push(point);
      }
      entry.Set("points", points);
      entry.Set("registration", EnumToName(TransferRegistrationNames(), results.config.transfer.registration));
      entry.Set("seconds", e.result.seconds);
      transfer.Push(entry);
    }
    out.Set("transfer", transfer);
  }
  if (!results.learning_curve.empty()) {
    JsonValue curve = JsonValue::Array();
    for (const LearningCurvePoint& point : results.learning_curve) {
      JsonValue entry = JsonValue::Object();
      entry.Set("train_size", point.train_size);
      entry.Set("selection", point.selection);
      if (!point.models.empty()) entry.Set("nominal", SplitStatsJson(point.models.front().nominal));
      JsonValue geometric = JsonValue::Object();
      for (const ModelResult& m : point.models) geometric.Set(m.model, SplitStatsJson(m.held_out));
      entry.Set("geometric", geometric);
      JsonValue compensated = JsonValue::Object();
      for (const VariantResult& v : point.variants) {
        compensated.Set(results.Label(v) + " " + VariantName(v.variant),
                        SplitStatsJson(StageStats(v.result, &SplitOutcome::compensated)));
      }
      entry.Set("compensated", compensated);
      curve.Push(entry);
    }
    out.Set("learning_curve", curve);
  }
  // Paired comparisons over the same splits (lower is better; R^2 enters as -R^2).
  JsonValue comparisons = JsonValue::Array();
  for (const VariantResult& v : results.variants) {
    for (Variant other : {Variant::kNone, Variant::kIdde}) {
      if (v.variant == other || v.variant == Variant::kLeaky || v.variant == Variant::kNone) continue;
      if (other == Variant::kIdde && v.variant != Variant::kTuned) continue;
      const VariantResult* b = FindVariant(results, v.model, v.learner, other);
      if (b == nullptr) continue;
      JsonValue c = JsonValue::Object();
      c.Set("learner", v.learner);
      c.Set("model", v.model);
      c.Set("a", VariantName(v.variant));
      c.Set("b", VariantName(other));
      for (const char* metric : {"residual_mse", "residual_r2", "compensated_mean_mm"}) {
        c.Set(metric, ToJson(CompareProtocols(v.result, b->result, metric)));
      }
      comparisons.Push(c);
    }
  }
  out.Set("paired_comparisons", comparisons);
  // Every learner entry against the first (the configuration's recommended pipeline), each in
  // its main variant (EntryResults), over the same splits.
  const std::vector<const VariantResult*> entries = EntryResults(results);
  if (entries.size() > 1) {
    JsonValue against = JsonValue::Array();
    for (size_t e = 1; e < entries.size(); ++e) {
      const VariantResult& a = *entries.front();
      const VariantResult& b = *entries[e];
      JsonValue c = JsonValue::Object();
      c.Set("a", results.Label(a) + " " + VariantName(a.variant));
      c.Set("b", results.Label(b) + " " + VariantName(b.variant));
      c.Set("compensated_mean_mm", ToJson(CompareProtocols(a.result, b.result, "compensated_mean_mm")));
      c.Set("compensated_max_mm", ToJson(CompareProtocols(a.result, b.result, "compensated_max_mm")));
      against.Push(c);
    }
    out.Set("paired_against_first", against);
  }
  if (!results.ablation.empty()) {
    JsonValue ablation = JsonValue::Object();
    ablation.Set("learner", results.ablation_learner);
    ablation.Set("baseline_no_diffusion",
                 MeanStdJson(results.ablation_baseline,
                             {{"mse", "residual_mse"},
                              {"r2", "residual_r2"},
                              {"compensated_mean_mm", "compensated_mean_mm"}}));
    JsonValue cells = JsonValue::Array();
    for (const AblationResult& cell : results.ablation) {
      JsonValue c = JsonValue::Object();
      JsonValue settings = JsonValue::Object();
      for (const ConfigOverride& o : cell.settings) settings.Set(o.path, o.value);
      c.Set("settings", settings);
      c.Set("test", MeanStdJson(cell.result, {{"mae", "residual_mae"},
                                              {"mse", "residual_mse"},
                                              {"r2", "residual_r2"},
                                              {"compensated_mean_mm", "compensated_mean_mm"}}));
      cells.Push(c);
    }
    ablation.Set("cells", cells);
    out.Set("ablation", ablation);
  }
  out.Set("seconds", results.seconds);
  out.Set("timings", TimingsJson(results));
  return out;
}

// The MetricNames() cells of a row that has only position errors (a calibration row, a transfer
// draw): the stages given, empty cells for the rest (null = no such stage).
void AppendStageCells(const ErrorStats* nominal, const ErrorStats* geometric,
                      const ErrorStats* compensated, std::ostringstream* csv) {
  char buffer[64];
  for (const std::string& name : MetricNames()) {
    double value = NAN;
    if (compensated != nullptr && name == "compensated_mean_mm") value = compensated->mean_mm;
    if (compensated != nullptr && name == "compensated_max_mm") value = compensated->max_mm;
    if (compensated != nullptr && name == "compensated_rms_mm") value = compensated->rms_mm;
    if (geometric != nullptr && name == "geometric_mean_mm") value = geometric->mean_mm;
    if (geometric != nullptr && name == "geometric_max_mm") value = geometric->max_mm;
    if (nominal != nullptr && name == "nominal_mean_mm") value = nominal->mean_mm;
    if (nominal != nullptr && name == "nominal_max_mm") value = nominal->max_mm;
    std::snprintf(buffer, sizeof(buffer), ",%.10g", value);
    *csv << (std::isnan(value) ? std::string(",") : std::string(buffer));
  }
}

std::string PerSplitCsv(const ExperimentResults& results) {
  std::ostringstream csv;
  csv << "model,learner,variant,split";
  for (const std::string& m : MetricNames()) csv << "," << m;
  csv << "\n";
  char buffer[64];
  for (const ModelResult& m : results.models) {
    for (size_t s = 0; s < m.held_out.size(); ++s) {
      csv << m.model << ",,calibration," << s;
      AppendStageCells(&m.nominal[s], &m.held_out[s], nullptr, &csv);
      csv << "\n";
    }
  }
  for (const VariantResult& v : results.variants) {
    std::vector<std::vector<double>> columns;
    for (const std::string& m : MetricNames()) columns.push_back(v.result.Values(m));
    for (size_t s = 0; s < v.result.splits.size(); ++s) {
      csv << v.model << "," << v.learner << "," << VariantName(v.variant) << "," << s;
      for (const auto& column : columns) {
        std::snprintf(buffer, sizeof(buffer), ",%.10g", column[s]);
        csv << buffer;
      }
      csv << "\n";
    }
  }
  // The transfer study: one row per draw, variant transfer_k<K>, split = the draw.
  for (const TransferEntry& e : results.transfer) {
    for (const TransferPoint& p : e.result.points) {
      for (size_t r = 0; r < p.geometric.size(); ++r) {
        csv << e.model << "," << e.learner << ",transfer_k" << p.poses << "," << r;
        AppendStageCells(&p.nominal[r], &p.geometric[r], &p.compensated[r], &csv);
        csv << "\n";
      }
    }
  }
  return csv.str();
}

std::string PredictionsCsv(const ExperimentResults& results) {
  std::ostringstream csv;
  csv << "id,split,model,learner,variant,pred_residual_x,pred_residual_y,pred_residual_z,"
         "compensated_x,compensated_y,compensated_z,measured_x,measured_y,measured_z\n";
  char buffer[512];
  for (const VariantResult& v : results.variants) {
    for (const SplitOutcome& s : v.result.splits) {
      for (size_t i = 0; i < s.test_ids.size(); ++i) {
        const auto& r = s.prediction.residual;
        const auto& c = s.prediction.compensated;
        std::snprintf(buffer, sizeof(buffer),
                      "%lld,%d,%s,%s,%s,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g\n",
                      s.test_ids[i], s.index, v.model.c_str(), v.learner.c_str(),
                      VariantName(v.variant).c_str(), r(i, 0), r(i, 1), r(i, 2), c(i, 0), c(i, 1), c(i, 2),
                      s.measured(i, 0), s.measured(i, 1), s.measured(i, 2));
        csv << buffer;
      }
    }
  }
  return csv.str();
}

}  // namespace

std::string SelectionCsv(const ExperimentResults& results) {
  std::ostringstream csv;
  csv << "model,split,step,tried,terms,prior_weight,cv_mean_mm,accepted\n";
  char buffer[64];
  for (const ModelResult& m : results.models) {
    for (size_t s = 0; s <= m.selections.size(); ++s) {
      // The splits, then the choice on every training row (split "all").
      const TermSelectionResult* sel =
          s < m.selections.size() ? m.selections[s].get() : m.full_selection.get();
      if (sel == nullptr) continue;
      for (size_t k = 0; k < sel->log.size(); ++k) {
        const TermSelectionStep& step = sel->log[k];
        std::snprintf(buffer, sizeof(buffer), "%.10g", step.cv_mean_mm);
        csv << m.model << "," << (s < m.selections.size() ? std::to_string(s) : "all") << "," << k
            << ",\"" << step.tried << "\",\"" << step.terms << "\","
            << ParamValueToString(ParamValue(step.prior_weight)) << "," << buffer << ","
            << (step.accepted ? "true" : "false") << "\n";
      }
    }
  }
  return csv.str();
}

std::string MapCsv(const ExperimentResults& results) {
  std::ostringstream csv;
  csv << "model,split,orders,weight,geometry_weight,fit,cv_rms_start_mm,cv_rms_mm,"
         "cv_mean_second_mm,cv_mean_joint_mm,seconds\n";
  char buffer[256];
  for (const ModelResult& m : results.models) {
    for (size_t s = 0; s <= m.maps.size(); ++s) {
      const JointMapResult* map = s < m.maps.size() ? m.maps[s].get() : m.full_map.get();
      if (map == nullptr) continue;
      std::snprintf(buffer, sizeof(buffer), "%.6g,%.6g,%s,%.10g,%.10g,%.10g,%.10g,%.4g",
                    map->weight, map->geometry_weight, EnumToName(JointMapFitNames(), map->fit).c_str(), map->cv_rms_start_mm,
                    map->cv_rms_mm, map->cv_mean_second_mm, map->cv_mean_joint_mm, map->seconds);
      csv << m.model << "," << (s < m.maps.size() ? std::to_string(s) : "all") << ",\""
          << map->OrdersText() << "\"," << buffer << "\n";
    }
  }
  return csv.str();
}

std::string SpectrumCsv(const ExperimentResults& results) {
  std::string csv = ResidualSpectrum::CsvHeader("model");
  for (const ModelResult& m : results.models) csv += m.spectrum.CsvRows(m.model);
  return csv;
}

void WriteResultFiles(const ExperimentResults& results, RunDirectory* run) {
  run->WriteFile("per_split.csv", PerSplitCsv(results));
  bool selection = false;
  for (const ModelResult& m : results.models) selection |= m.full_selection != nullptr;
  if (selection) run->WriteFile("selection.csv", SelectionCsv(results));
  bool map = false, spectrum = false;
  for (const ModelResult& m : results.models) {
    map |= m.full_map != nullptr || !m.maps.empty();
    spectrum |= m.spectrum.max_order > 0;
  }
  if (map) run->WriteFile("map.csv", MapCsv(results));
  if (spectrum) run->WriteFile("spectrum.csv", SpectrumCsv(results));
  if (!results.variants.empty()) run->WriteFile("predictions.csv", PredictionsCsv(results));
  JsonValue tuning_log = JsonValue::Array();
  for (const VariantResult& v : results.variants) {
    if (v.variant != Variant::kTuned) continue;
    for (const SplitOutcome& s : v.result.splits) {
      JsonValue entry = ToJson(s.tuning);
      entry.Set("learner", v.learner);
      entry.Set("model", v.model);
      entry.Set("split", s.index);
      tuning_log.Push(entry);
    }
  }
  if (tuning_log.Size() > 0) run->WriteFile("tuning_log.json", tuning_log.Dump() + "\n");
  // Per model, the calibration on every training row as `idcal calibrate` reports it.
  for (const ModelResult& m : results.models) {
    if (!m.fit_summary.IsNull()) {
      run->WriteFile("calibrations/" + m.model + ".json", m.fit_summary.Dump() + "\n");
    }
  }
  run->WriteFile("metrics.json", MetricsJson(results).Dump() + "\n");
}

}  // namespace internal
}  // namespace idcal

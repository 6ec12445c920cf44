// The figures of an experiment run: Fig. 4 (learners with and without ID-DE), Fig. 5 (ablation),
// Fig. 6 (per-axis predicted vs measured residuals), Fig. 7 (per-axis errors before and after).
#include <cmath>
#include <set>

#include "idcal/experiment/spectrum_figure.h"
#include "experiment_results.h"
#include "idcal/core/error_stats.h"
#include "idcal/report/figure.h"

namespace idcal {
namespace internal {
namespace {

const VariantResult* MainVariant(const ExperimentResults& results) {
  for (const VariantResult& v : results.variants) {
    if (v.variant == Variant::kIdde) return &v;
  }
  return &results.variants.front();
}

// The variant whose label (learner, or model and learner) is `label`.
const VariantResult* Find(const ExperimentResults& results, const std::string& label,
                          Variant variant) {
  for (const VariantResult& v : results.variants) {
    if (results.Label(v) == label && v.variant == variant) return &v;
  }
  return nullptr;
}

// Learners (config order) x honest variants, bars = mean over splits, error bars = std.
Figure LearnerBars(const ExperimentResults& results, const std::string& name,
                   const std::string& metric, const std::string& y_label) {
  BarChart chart;
  std::vector<Variant> variants;
  for (const VariantResult& v : results.variants) {
    if (v.variant == Variant::kLeaky) continue;
    bool known = false;
    for (const std::string& c : chart.categories) known |= c == results.Label(v);
    if (!known) chart.categories.push_back(results.Label(v));
    bool seen = false;
    for (Variant s : variants) seen |= s == v.variant;
    if (!seen) variants.push_back(v.variant);
  }
  for (Variant variant : variants) {
    // A bar series needs a value for every learner (tuning may cover only some of them).
    bool complete = true;
    for (const std::string& learner : chart.categories) {
      complete &= Find(results, learner, variant) != nullptr;
    }
    if (!complete) continue;
    BarSeries series;
    series.label = variant == Variant::kNone   ? "no diffusion"
                   : variant == Variant::kIdde ? "ID-DE"
                                               : "tuned";
    for (const std::string& learner : chart.categories) {
      const MeanStd s = Summarize(Find(results, learner, variant)->result.Values(metric));
      series.values.push_back(s.mean);
      series.errors.push_back(s.std);
    }
    chart.series.push_back(series);
  }
  Figure fig;
  fig.name = name;
  fig.title = "Residual learning on test poses (" + std::to_string(results.num_splits) +
              " splits, leak-free): " + y_label;
  fig.x_label = "learner";
  fig.y_label = y_label;
  fig.data = chart;
  return fig;
}

Figure AblationFigure(const ExperimentResults& results) {
  const double base = Summarize(results.ablation_baseline.Values("residual_mse")).mean;
  const auto change = [&](const AblationResult& cell) {
    return 100.0 * (Summarize(cell.result.Values("residual_mse")).mean - base) / base;
  };
  Figure fig;
  fig.name = "fig5_ablation";
  fig.title = results.ablation_learner + ": residual MSE change vs no diffusion [%]";
  const auto& axes = results.config.ablation.axes;
  if (axes.size() == 2) {
    HeatMap map;
    for (const ConfigNode& v : axes[0].second) map.y_labels.push_back(ToFlowYamlText(v));
    for (const ConfigNode& v : axes[1].second) map.x_labels.push_back(ToFlowYamlText(v));
    map.decimals = 1;
    map.value_label = "MSE change [%]";
    size_t k = 0;
    for (size_t r = 0; r < axes[0].second.size(); ++r) {
      std::vector<double> row;
      for (size_t c = 0; c < axes[1].second.size(); ++c) row.push_back(change(results.ablation[k++]));
      map.values.push_back(row);
    }
    fig.x_label = axes[1].first;
    fig.y_label = axes[0].first;
    fig.data = map;
  } else {
    BarChart chart;
    BarSeries series;
    series.label = "MSE change [%]";
    for (const AblationResult& cell : results.ablation) {
      std::string label;
      for (const ConfigOverride& o : cell.settings) label += (label.empty() ? "" : " ") + o.value;
      chart.categories.push_back(label);
      series.values.push_back(change(cell));
    }
    chart.series.push_back(series);
    fig.x_label = "setting";
    fig.y_label = "MSE change [%]";
    fig.data = chart;
  }
  return fig;
}

Figure PredictedVsMeasured(const VariantResult& v) {
  ScatterPanels panels;
  const char* axes[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    ScatterPanel panel;
    panel.title = std::string("residual ") + axes[a];
    for (const SplitOutcome& s : v.result.splits) {
      const Eigen::MatrixXd target = s.measured - s.prediction.geometric;
      for (Eigen::Index i = 0; i < target.rows(); ++i) {
        panel.measured.push_back(target(i, a));
        panel.predicted.push_back(s.prediction.residual(i, a));
      }
    }
    panels.panels.push_back(panel);
  }
  Figure fig;
  fig.name = "fig6_predicted_vs_measured";
  fig.title = v.model + " + " + v.learner + " (" +
              (v.variant == Variant::kIdde ? std::string("ID-DE") : VariantName(v.variant)) +
              "): predicted vs measured residuals, test poses of every split";
  fig.x_label = "measured residual [mm]";
  fig.y_label = "predicted residual [mm]";
  fig.data = panels;
  return fig;
}

Figure AxisErrors(const VariantResult& v, bool maximum) {
  BarChart chart;
  chart.categories = {"x", "y", "z"};
  const char* stages[3] = {"nominal", "geometric", "compensated"};
  for (int stage = 0; stage < 3; ++stage) {
    BarSeries series;
    series.label = stages[stage];
    for (int a = 0; a < 3; ++a) {
      std::vector<double> per_split;
      for (const SplitOutcome& s : v.result.splits) {
        const Eigen::MatrixXd& p = stage == 0   ? s.nominal_positions
                                   : stage == 1 ? s.prediction.geometric
                                                : s.prediction.compensated;
        const Eigen::ArrayXd e = (s.measured.col(a) - p.col(a)).array().abs();
        per_split.push_back(maximum ? e.maxCoeff() : e.mean());
      }
      const MeanStd m = Summarize(per_split);
      series.values.push_back(m.mean);
      series.errors.push_back(m.std);
    }
    chart.series.push_back(series);
  }
  Figure fig;
  fig.name = maximum ? "fig7_axis_errors_max" : "fig7_axis_errors";
  fig.title = std::string("Per-axis ") + (maximum ? "maximum" : "mean") +
              " absolute error on test poses, " + v.model + " + " + v.learner;
  fig.x_label = "axis";
  fig.y_label = std::string(maximum ? "max" : "mean") + " |error| [mm]";
  fig.data = chart;
  return fig;
}

}  // namespace

// Held-out (and in-sample) error of each kinematic model.
Figure CalibrationFigure(const ExperimentResults& results) {
  BarChart chart;
  BarSeries in_sample, held_out;
  in_sample.label = "in-sample";
  held_out.label = "held-out";
  for (const ModelResult& m : results.models) {
    chart.categories.push_back(m.model);
    in_sample.values.push_back(m.in_sample.mean_mm);
    in_sample.errors.push_back(0.0);
    std::vector<double> values;
    for (const ErrorStats& s : m.held_out) values.push_back(s.mean_mm);
    const MeanStd stats = Summarize(values);
    held_out.values.push_back(stats.mean);
    held_out.errors.push_back(stats.std);
  }
  chart.series = {in_sample, held_out};
  Figure fig;
  fig.name = "calibration_models";
  fig.title = "Geometric calibration: mean position error (" + std::to_string(results.num_splits) +
              " splits)";
  fig.x_label = "kinematic error model";
  fig.y_label = "mean |error| [mm]";
  fig.data = chart;
  return fig;
}

// Mean test error against the number of training poses (log x), one line per selection rule,
// model and learner.
Figure LearningCurveFigure(const ExperimentResults& results) {
  LinePlot plot;
  plot.log_x = true;
  const auto mean_of = [](const std::vector<double>& v) { return Summarize(v).mean; };
  const std::vector<std::string>& rules = results.config.learning_curve.selection;
  const bool several = rules.size() > 1 || rules.front() != "random";
  for (size_t r = 0; r < rules.size(); ++r) {
    const std::string& rule = rules[r];
    int colour = 0;  // one colour per pipeline, one dash type per rule
    std::vector<const LearningCurvePoint*> points;
    for (const LearningCurvePoint& p : results.learning_curve) {
      if (p.selection == rule) points.push_back(&p);
    }
    if (points.empty()) continue;
    const std::string prefix = several ? rule + ": " : "";
    for (size_t m = 0; m < points.front()->models.size(); ++m) {
      LineSeries line;
      line.label = prefix + points.front()->models[m].model + " geometric";
      line.colour = colour++;
      line.dash = several ? static_cast<int>(r) + 1 : 0;
      for (const LearningCurvePoint* p : points) {
        std::vector<double> values;
        for (const ErrorStats& e : p->models[m].held_out) values.push_back(e.mean_mm);
        line.x.push_back(p->train_size);
        line.y.push_back(mean_of(values));
      }
      plot.series.push_back(line);
    }
    for (size_t v = 0; v < points.front()->variants.size(); ++v) {
      LineSeries line;
      line.label = prefix + results.Label(points.front()->variants[v]) + " " +
                   VariantName(points.front()->variants[v].variant);
      line.colour = colour++;
      line.dash = several ? static_cast<int>(r) + 1 : 0;
      for (const LearningCurvePoint* p : points) {
        std::vector<double> values;
        for (const SplitOutcome& s : p->variants[v].result.splits) {
          values.push_back(s.compensated.mean_mm);
        }
        line.x.push_back(p->train_size);
        line.y.push_back(mean_of(values));
      }
      plot.series.push_back(line);
    }
  }
  Figure fig;
  fig.name = "learning_curve";
  fig.title = std::string("Mean position error on ") +
              (results.config.learning_curve.resample_test ? "test sets of " : "the fixed test set of ") +
              std::to_string(results.config.split.test_size) + " poses";
  fig.x_label = "training poses";
  fig.y_label = "mean |error| [mm]";
  fig.data = plot;
  return fig;
}

Figure RunSpectrumFigure(const ExperimentResults& results) {
  std::vector<std::pair<std::string, ResidualSpectrum>> spectra;
  for (const ModelResult& m : results.models) {
    spectra.emplace_back(results.models.size() > 1 ? m.model : std::string(), m.spectrum);
  }
  return SpectrumFigure(spectra, "Residual spectrum of the geometry per joint (all training poses)");
}

void WriteFigures(const ExperimentResults& results, RunDirectory* run) {
  std::vector<Figure> figs;
  if (!results.learning_curve.empty()) figs.push_back(LearningCurveFigure(results));
  if (!results.models.empty()) figs.push_back(CalibrationFigure(results));
  bool spectrum = false;
  for (const ModelResult& m : results.models) spectrum |= m.spectrum.max_order > 0;
  if (spectrum) figs.push_back(RunSpectrumFigure(results));
  if (!results.variants.empty()) {
    figs.push_back(LearnerBars(results, "fig4_learners", "residual_mse", "residual MSE [mm^2]"));
    figs.push_back(LearnerBars(results, "fig4_learners_mae", "residual_mae", "residual MAE [mm]"));
    figs.push_back(LearnerBars(results, "fig4_learners_r2", "residual_r2", "residual R^2"));
    if (!results.ablation.empty()) figs.push_back(AblationFigure(results));
    const VariantResult& main = *MainVariant(results);
    figs.push_back(PredictedVsMeasured(main));
    figs.push_back(AxisErrors(main, false));
    figs.push_back(AxisErrors(main, true));
  }
  RenderFigures(figs, run);  // one gnuplot process for the run
}

}  // namespace internal

Figure SpectrumFigure(const std::vector<std::pair<std::string, ResidualSpectrum>>& spectra,
                      const std::string& title) {
  LinePlot plot;
  plot.points = false;
  for (const auto& [label, spectrum] : spectra) {
    for (int j = 1; j <= spectrum.num_joints && spectrum.max_order > 0; ++j) {
      LineSeries line;
      line.label = (label.empty() ? std::string() : label + " ") + "joint " + std::to_string(j);
      for (int h = 1; h <= spectrum.max_order; ++h) {
        line.x.push_back(h);
        line.y.push_back(spectrum.At(j, h).rms_um);
      }
      plot.series.push_back(line);
    }
  }
  Figure fig;
  fig.name = "spectrum";
  fig.title = title;
  fig.x_label = "order h (cycles per revolution)";
  fig.y_label = "RMS position error explained [micrometre]";
  fig.data = plot;
  return fig;
}

}  // namespace idcal

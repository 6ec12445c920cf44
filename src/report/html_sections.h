// The sections of the HTML report, one function each: the section's HTML, or "" when the
// directory holds nothing it shows. Internal to the report (html_report.cc puts them in order).
#ifndef IDCAL_SRC_REPORT_HTML_SECTIONS_H_
#define IDCAL_SRC_REPORT_HTML_SECTIONS_H_

#include <string>
#include <vector>

#include "idcal/core/config_node.h"
#include "idcal/report/html_report.h"

namespace idcal {
namespace html {

// Where one calibration summary (calibrate's metrics.json layout, or a run's
// metrics.json "calibration" entry) sits in the sources.
struct CalibrationRef {
  std::string model;       // e.g. "mcpc"
  const ConfigNode* root;  // the parsed file
  std::string src;         // its name, e.g. "metrics.json"
  std::string path;        // the summary's path in it ("" or "calibration.0")
  std::string Key(const std::string& key) const { return path.empty() ? key : path + "." + key; }
};
// The calibration summaries of a calibrate output (one) or a run (one per model).
std::vector<CalibrationRef> Calibrations(const ReportSources& s);

// The summary fragment: what was calibrated on what, provenance, headline errors.
std::string SummaryFragment(const ReportSources& s);
// Error statistics before and after, train and test, and per axis.
std::string ErrorSection(const ReportSources& s);
// Per-pose errors: their distribution (ECDF), pose order (drift) and the workspace.
std::string PoseSection(const ReportSources& s);
// Identified parameters with their deltas against their standard deviations.
std::string ParameterSection(const ReportSources& s);
// Rank, condition number, observability indices, singular values, solver outcome, frame
// registration.
std::string IdentifiabilitySection(const ReportSources& s);
// Outlier poses, rejected poses and warnings.
std::string OutlierSection(const ReportSources& s);
// Per-joint ranges of the training poses (and the share of test poses outside them).
std::string CoverageSection(const ReportSources& s);
// The residual spectrum per joint (spectrum.csv, metrics' strongest orders).
std::string SpectrumSection(const ReportSources& s);
// Runs: learners, paired tests, learning curves, ablation, term selection and joint maps.
std::string RunSections(const ReportSources& s);
// The PNG figures of the directory, embedded as data: URIs.
std::string FigureSection(const ReportSources& s);
// Every tables/*.csv of a run as it is.
std::string TablesSection(const ReportSources& s);

}  // namespace html
}  // namespace idcal

#endif  // IDCAL_SRC_REPORT_HTML_SECTIONS_H_

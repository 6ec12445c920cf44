// A calibration report a person reads: one self-contained HTML page (inline CSS and SVG figures,
// PNG figures as data: URIs, no script, no network) for an output directory of `idcal calibrate`,
// `idcal run`, `idcal fit` (a model bundle) or `idcal evaluate`, and the summary fragment Python
// shows in Jupyter.
//
// Everything the page shows comes from the directory's files. A number taken from a file is
// printed rounded (mm with 3 decimals) in an element that carries the file's text of it:
//   <td data-value="0.6114256745370354" data-src="metrics.json" data-key="train.mean_mm">0.611</td>
// data-key is the dotted path in a JSON or YAML file (list items by index); a cell of a CSV file
// has data-row (1-based data row) and data-col (the header) instead. Numbers computed for the page
// (per-axis statistics, ranges of the training poses' joints) have data-value only. Every string
// from a file is HTML-escaped. A missing optional file omits its section.
//
// Built into idcal::experiment (it reads calibration.yaml and config.resolved.yaml through
// idcal::yaml).
#ifndef IDCAL_REPORT_HTML_REPORT_H_
#define IDCAL_REPORT_HTML_REPORT_H_

#include <cstddef>
#include <string>
#include <vector>

#include "idcal/core/run_directory.h"
#include "idcal/core/config_node.h"

namespace idcal {

// What kind of output directory a report is made from.
enum class ReportKind { kCalibration, kRun, kBundle, kEvaluation };
// "calibration", "run", "bundle", "evaluation".
std::string ReportKindName(ReportKind kind);

// A CSV file of the directory: header and rows as text (RFC 4180 quoting).
struct CsvTable {
  std::string name;  // path relative to the directory, e.g. "tables/learners.csv"
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;  // each as long as the header

  // The column's index, -1 when there is none.
  int Column(const std::string& column) const;
  // The cell as a number; NaN when the column is absent or the cell is empty or not a number.
  double Number(std::size_t row, int column) const;
};

// A PNG figure of the directory, base64-encoded for a data: URI.
struct EmbeddedImage {
  std::string name;  // e.g. "figures/fig4_learners.png"
  std::size_t bytes = 0;
  std::string base64;
};

// The files of one output directory, read and parsed.
struct ReportSources {
  ReportKind kind = ReportKind::kCalibration;
  std::string dir;         // as given
  ConfigNode metrics;      // metrics.json (calibration, run, evaluation)
  ConfigNode calibration;  // calibration.yaml (calibration, bundle)
  ConfigNode provenance;   // provenance.json (run, bundle)
  ConfigNode config;       // config.resolved.yaml (run, bundle)
  ConfigNode bundle;       // bundle.json (bundle)
  // residuals.csv (calibration), predictions.csv, spectrum.csv and tables/*.csv (run, sorted),
  // training_poses.csv (bundle), poses.csv (evaluation), whichever exist.
  std::vector<CsvTable> tables;
  std::vector<EmbeddedImage> images;  // figures/*.png, sorted by name

  // The table of that name, nullptr when the directory has none.
  const CsvTable* Table(const std::string& name) const;
};

// Reads an output directory. Throws InputError naming `dir` when it does not exist, is not a
// directory or is none of the four kinds (with what each kind holds), and the file, line and
// field of a file that cannot be parsed.
//   calibration: metrics.json and calibration.yaml       run: metrics.json with "protocol"
//   bundle: bundle.json of format idcal-bundle           evaluation: metrics.json and poses.csv
ReportSources ReadReportSources(const std::string& dir);

// The sources of a calibration made in memory (Python's idcal.calibrate): calibrate's
// metrics.json and calibration.yaml as text; `source` names them in messages.
ReportSources CalibrationReportSources(const std::string& metrics_json,
                                       const std::string& calibration_yaml,
                                       const std::string& source);

// The whole page (<!DOCTYPE html> ...), deterministic for the same sources.
std::string RenderHtmlReport(const ReportSources& sources);

// The page of a run directory still being staged, written into it as report.html
// (outputs.report: calibrate and run); the page names the directory's final path.
void WriteStagedReport(RunDirectory* run);

// The summary alone as an HTML fragment (a <div> with its own small style), the page's first
// section and Python's _repr_html_.
std::string RenderHtmlSummary(const ReportSources& sources);

// text with & < > " ' replaced by entities; invalid UTF-8 bytes and control characters other than
// tab and newline become U+FFFD.
std::string EscapeHtml(const std::string& text);

}  // namespace idcal

#endif  // IDCAL_REPORT_HTML_REPORT_H_

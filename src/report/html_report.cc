// The HTML report's page: head, style (screen and print), table of contents and the sections in
// order (html_sections.h).
#include "idcal/report/html_report.h"

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "html_format.h"
#include "html_sections.h"

#ifndef IDCAL_VERSION
#define IDCAL_VERSION "unknown"
#endif

namespace idcal {
namespace {

// Screen and print (A4 and Letter alike: 12 mm margins, the page's width left to the printer).
const char kStyle[] = R"css(
:root{--fg:#1b1b1b;--muted:#5a5a5a;--line:#d0d0d0}
body{font:14px/1.45 "DejaVu Sans",system-ui,sans-serif;color:var(--fg);max-width:1160px;
 margin:0 auto;padding:12px 24px 40px}
h1{font-size:1.45em;margin:0.3em 0 0.2em}
h2{font-size:1.15em;border-bottom:1px solid var(--line);padding-bottom:2px;margin:1.6em 0 0.5em}
nav ul{columns:4;list-style:none;padding:0;margin:0.4em 0;font-size:0.9em}
nav a{color:#0b5394}
div.table{overflow-x:auto}
table{border-collapse:collapse;margin:0.5em 0 1em;font-size:0.85em}
caption{text-align:left;font-weight:600;padding:2px 0 4px;caption-side:top}
th,td{padding:2px 8px;border-bottom:1px solid #e6e6e6;text-align:left;vertical-align:top}
thead th{border-bottom:1.5px solid #888;vertical-align:bottom}
tbody th{font-weight:600;white-space:nowrap}
.num{text-align:right;font-variant-numeric:tabular-nums}
td.num{white-space:nowrap}
.na{color:#9a9a9a}
td.fixed{color:#8a8a8a}
.note{color:var(--muted);font-size:0.87em;max-width:60em}
ul.warnings li{color:#7a4100}
figure{margin:0.6em 0 1em}
figure.plot svg{width:100%;height:auto;max-width:760px;display:block}
figcaption{font-size:0.85em;color:var(--muted)}
.panels{display:grid;grid-template-columns:repeat(auto-fit,minmax(340px,1fr));gap:4px 16px}
svg text{font:11px "DejaVu Sans",sans-serif;fill:#222}
svg .label{font-size:12px}
svg .grid{stroke:#e8e8e8;stroke-width:1}
svg .frame{fill:none;stroke:#888}
svg .line{fill:none;stroke-width:1.6}
svg .marker{stroke-dasharray:5 3;stroke-width:1.4}
svg .errbar{fill:none;stroke-width:1.2}
svg .range{fill:#a6cbe3}
svg .inner{fill:#1f5f99}
svg .limit{fill:none;stroke:#666}
svg .legend text{font-size:10.5px}
svg .legend-box{fill:#fff;fill-opacity:0.85;stroke:#ddd}
ul.legend{list-style:none;padding:0;margin:2px 0;columns:3;font-size:0.8em;max-width:760px}
ul.legend li{break-inside:avoid}
figure.plot svg.swatch{display:inline;width:18px;height:8px;max-width:none}
svg.deltabar{vertical-align:middle}
svg.deltabar .band{fill:#d3e5f3}
svg.deltabar .zero{stroke:#777}
svg.deltabar .in{fill:#0072b2}
svg.deltabar .out{fill:#d55e00}
figure.png img{max-width:min(100%,760px);height:auto;border:1px solid #eee}
footer{margin-top:2em;font-size:0.8em;color:var(--muted)}
@media print{
 @page{margin:12mm}
 body{max-width:none;padding:0;font-size:9pt}
 nav{display:none}
 h2{break-after:avoid}
 tr,figure{break-inside:avoid}
 div.table{overflow:visible}
 table{font-size:7.5pt}
 th,td{padding:1px 4px}
 .panels{grid-template-columns:1fr 1fr}
 figure.plot svg{max-width:125mm}
 .panels figure.plot svg{max-width:100%}
 figure.png img{max-width:140mm}
}
)css";

struct Part {
  std::string id, title;
  std::string (*render)(const ReportSources&);
};

// The sections in page order (a run's several sections come from RunSections).
const std::vector<Part>& Parts() {
  static const std::vector<Part> parts = {
      {"errors", "Position errors", html::ErrorSection},
      {"poses", "Errors per pose", html::PoseSection},
      {"parameters", "Identified parameters", html::ParameterSection},
      {"identifiability", "Identifiability, solver and frame", html::IdentifiabilitySection},
      {"outliers", "Outliers, rejected poses and warnings", html::OutlierSection},
      {"coverage", "Joint coverage", html::CoverageSection},
      {"spectrum", "Residual spectrum per joint", html::SpectrumSection},
      {"", "", html::RunSections},
      {"figures", "Figures of the directory", html::FigureSection},
      {"tables", "Tables of the run", html::TablesSection},
  };
  return parts;
}

// The run's sections, for the table of contents.
const std::vector<std::pair<std::string, std::string>>& RunParts() {
  static const std::vector<std::pair<std::string, std::string>> parts = {
      {"learners", "Learners"},
      {"paired", "Paired tests"},
      {"learning-curve", "Learning curve"},
      {"ablation", "Ablation"},
      {"terms", "Error terms and joint maps"}};
  return parts;
}

std::string Title(const ReportSources& s) {
  std::string name = html::TextAt(s.metrics, "experiment");
  if (name.empty()) name = std::filesystem::path(s.dir).filename().string();
  if (name.empty()) name = s.dir;
  return "idcal " + ReportKindName(s.kind) + " report: " + name;
}

}  // namespace

std::string RenderHtmlSummary(const ReportSources& sources) {
  return html::SummaryFragment(sources);
}

void WriteStagedReport(RunDirectory* run) {
  ReportSources sources = ReadReportSources(run->staging_path());
  sources.dir = run->final_path();
  run->WriteFile("report.html", RenderHtmlReport(sources));
}

std::string RenderHtmlReport(const ReportSources& sources) {
  std::vector<std::pair<std::string, std::string>> toc;
  std::string body;
  for (const Part& part : Parts()) {
    const std::string html = part.render(sources);
    if (html.empty()) continue;
    body += html;
    if (!part.id.empty()) {
      toc.emplace_back(part.id, part.title);
      continue;
    }
    for (const auto& [id, title] : RunParts()) {
      if (html.find("<section id=\"" + id + "\">") != std::string::npos)
        toc.emplace_back(id, title);
    }
  }
  std::ostringstream page;
  page << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
       << "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; img-src "
          "data:; "
          "style-src 'unsafe-inline'\">"
       << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
       << "<meta name=\"generator\" content=\"idcal " << IDCAL_VERSION << "\">"
       << "<title>" << EscapeHtml(Title(sources)) << "</title><style>" << kStyle
       << "</style></head>\n"
       << "<body data-kind=\"" << ReportKindName(sources.kind) << "\"><header><h1>"
       << EscapeHtml(Title(sources)) << "</h1>" << RenderHtmlSummary(sources)
       << "</header>\n<nav><ul>";
  for (const auto& [id, title] : toc)
    page << "<li><a href=\"#" << id << "\">" << EscapeHtml(title) << "</a></li>";
  page
      << "</ul></nav>\n<main>" << body << "</main>\n<footer>Written by idcal " << IDCAL_VERSION
      << " (idcal report) from the files of " << EscapeHtml(sources.dir)
      << ". Each number taken from a file carries that file's text of it in data-value, the file "
         "in data-src and its key in data-key (or data-row and data-col).</footer></body></html>\n";
  return page.str();
}

}  // namespace idcal

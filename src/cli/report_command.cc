// `idcal report DIR [--out FILE] [--force]`: one self-contained HTML page for an output directory
// of calibrate, run, fit or evaluate (include/idcal/report/html_report.h).
#include <chrono>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "idcal/cli/commands.h"
#include "idcal/core/error.h"
#include "idcal/core/run_directory.h"
#include "idcal/report/html_report.h"

namespace idcal {
namespace cli {

int RunHtmlReport(const std::vector<std::string>& args, std::ostream& out) {
  FlagSet flags(
      "report",
      "idcal report DIR [--out FILE] [--force]\n\n"
      "Writes one self-contained HTML page (inline CSS and SVG figures, the directory's PNG\n"
      "figures embedded, no script, nothing fetched; prints to A4 or Letter) for DIR, the first\n"
      "argument: an output directory of idcal calibrate, idcal run (results/<name>/<time>/),\n"
      "idcal fit (a model bundle) or idcal evaluate. Everything shown comes from DIR's files;\n"
      "each number carries its file's text in data-value. FILE must not exist unless --force.");
  flags.Add({"out", "FILE", "HTML file to write", "DIR/report.html"})
      .Add({"force", "", "replace FILE if it exists", ""});
  std::vector<std::string> rest = args;
  std::string dir;
  if (!rest.empty() && rest[0].rfind("--", 0) != 0) {
    dir = rest[0];
    rest.erase(rest.begin());
  }
  flags.Parse(rest);
  if (flags.HelpRequested()) {
    out << flags.Help();
    return kExitOk;
  }
  if (dir.empty()) throw InputError("idcal report: missing DIR (see --help)");
  const std::string out_path =
      flags.Has("out") ? flags.Get("out") : (std::filesystem::path(dir) / "report.html").string();
  CheckOutputFile(out_path, flags.GetSwitch("force"));
  const auto start = std::chrono::steady_clock::now();
  const ReportSources sources = ReadReportSources(dir);
  const std::string html = RenderHtmlReport(sources);
  WriteOutputFile(out_path, html);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  out << "wrote " << out_path << ": " << ReportKindName(sources.kind) << " report, " << html.size()
      << " bytes (" << sources.images.size() << " PNG figures embedded) in "
      << static_cast<long long>(ms + 0.5) << " ms\n";
  return kExitOk;
}

}  // namespace cli
}  // namespace idcal

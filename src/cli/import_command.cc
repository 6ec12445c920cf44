// `idcal import`: a pose table in another layout, read through a data dialect, written as idcal's
// pose CSV (what every other command reads).

#include "idcal/cli/commands.h"
#include "idcal/core/error.h"
#include "idcal/core/run_directory.h"
#include "idcal/data/csv_reader.h"
#include "idcal/experiment/data_loading.h"

namespace idcal {
namespace cli {
namespace {

// "orientation, position_std, temperature" or "none".
std::string KeptGroups(const PoseDataset& data) {
  std::vector<std::string> groups;
  if (data.orientation) groups.push_back("orientation");
  if (data.position_std) groups.push_back("position_std");
  if (data.orientation_std) groups.push_back("orientation_std");
  groups.insert(groups.end(), data.extra_names.begin(), data.extra_names.end());
  return groups.empty() ? "none" : JoinNames(groups);
}

}  // namespace

int RunImport(const std::vector<std::string>& args, std::ostream& out) {
  FlagSet flags(
      "import",
      "Reads a pose table in another layout (a data dialect: separators, columns, units,\n"
      "orientation convention; keys in data/landgraf2021/README.md) and writes it as\n"
      "idcal's pose CSV in mm, rad and unit quaternions (w, x, y, z).");
  flags.Add({"dialect", "FILE", "data dialect (YAML), e.g. configs/data/landgraf2021.yaml", "",
             true})
      .Add({"in", "FILE", "table to read", "", true})
      .Add({"out", "FILE", "pose CSV to write", "", true})
      .Add({"force", "", "replace FILE if it exists", ""});
  flags.Parse(args);
  if (flags.HelpRequested()) {
    out << flags.Help();
    return kExitOk;
  }
  const std::string in_path = flags.Get("in"), out_path = flags.Get("out");
  CheckOutputFile(out_path, flags.GetSwitch("force"), in_path);
  const DataDialect dialect = LoadDataDialect(flags.Get("dialect"));
  const PoseDataset data = ReadDialectCsv(in_path, dialect);
  WriteOutputFile(out_path, FormatPoseCsv(data));
  out << "imported " << data.NumPoses() << " rows, " << data.NumJoints() << " joints; kept "
      << KeptGroups(data) << "; wrote " << out_path << "\n";
  return kExitOk;
}

}  // namespace cli
}  // namespace idcal

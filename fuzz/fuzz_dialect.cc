// libFuzzer target: data dialects (ParseDataDialect, idcal/experiment/data_loading.h) and tables
// read with them (ParseDialectCsv, idcal/data/dialect.h).
//
// Input layout:
//   DIALECT_YAML \0 TABLE          the fuzz input is split at its first NUL byte, or
//   DIALECT_YAML %%CSV%%\n TABLE   at the first separator line "%%CSV%%" (readable seeds);
//   TABLE                          neither: the whole input is a table in the shipped dialect
//                                  configs/data/landgraf2021.yaml.
// A dialect that parses must pass DataDialect::IsValid; a table that parses is written back with
// FormatPoseCsv and read again (fuzz/pose_round_trip.h), as `idcal import` does.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <sstream>
#include <string>

#include "fuzz_support.h"
#include "idcal/core/error.h"
#include "idcal/data/dialect.h"
#include "idcal/experiment/data_loading.h"
#include "pose_round_trip.h"

namespace {

const idcal::DataDialect* landgraf = nullptr;

void ReadTable(const std::string& table, const idcal::DataDialect& dialect) {
  std::istringstream in(table);
  const idcal::PoseDataset poses = idcal::ParseDialectCsv(in, dialect, "fuzz-table.csv");
  idcal_fuzz::CheckPoseRoundTrip(poses);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  const std::string path = IDCAL_FUZZ_SOURCE_DIR "/configs/data/landgraf2021.yaml";
  try {
    landgraf = new idcal::DataDialect(idcal::LoadDataDialect(path));
  } catch (const idcal::InputError& e) {
    std::fprintf(stderr, "fuzz_dialect: cannot read the shipped dialect %s: %s\n", path.c_str(),
                 e.what());
    std::abort();
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string input = idcal_fuzz::AsString(data, size);
  idcal_fuzz::Split parts = idcal_fuzz::SplitAt(input, std::string(1, '\0'));
  if (!parts.found) {
    parts = idcal_fuzz::SplitAt(input, "%%CSV%%\n");
  }
  try {
    if (!parts.found) {
      ReadTable(input, *landgraf);
      return 0;
    }
    const idcal::DataDialect dialect = idcal::ParseDataDialect(parts.first, "fuzz-dialect.yaml");
    std::string error;
    if (!dialect.IsValid(&error)) {
      idcal_fuzz::Finding("ParseDataDialect accepted a dialect that IsValid refuses: " + error);
    }
    ReadTable(parts.second, dialect);
  } catch (const idcal::InputError& e) {
    idcal_fuzz::CheckReported(e);
  }
  return 0;
}

// libFuzzer target: idcal's pose CSV reader (ParsePoseCsv, idcal/data/csv_reader.h).
// The whole input is the file. On success the poses are written back with FormatPoseCsv and read
// again (fuzz/pose_round_trip.h).
#include <cstddef>
#include <cstdint>
#include <sstream>

#include "fuzz_support.h"
#include "idcal/core/error.h"
#include "idcal/data/csv_reader.h"
#include "pose_round_trip.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::istringstream in(idcal_fuzz::AsString(data, size));
  try {
    const idcal::PoseDataset poses = idcal::ParsePoseCsv(in, "fuzz.csv");
    idcal_fuzz::CheckPoseRoundTrip(poses);
  } catch (const idcal::InputError& e) {
    idcal_fuzz::CheckReported(e);
  }
  return 0;
}

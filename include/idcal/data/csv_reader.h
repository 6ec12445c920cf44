// Reading pose data sets from CSV files (schema: data/ur10/README.md).
#ifndef IDCAL_DATA_CSV_READER_H_
#define IDCAL_DATA_CSV_READER_H_

#include <cstddef>
#include <istream>
#include <string>
#include <vector>

#include "idcal/data/dataset.h"

namespace idcal {

// Reads a pose CSV file (the canonical format; other layouts: data_dialect.h). The header names
// the columns (any order, exact names): required `id` (integer), `q1`..`qN` (N >= 1, consecutive)
// and `meas_x/y/z`; optional complete groups `meas2_x/y/z` .. `measK_*` (further points of a
// multi-point tool), `meas_qw/qx/qy/qz` (orientation quaternion, normalised on reading),
// `meas_std_x/y/z` and `meas_std_rx/ry/rz` (instrument standard deviations, mm and rad),
// `nominal_*`, `calibrated_*`, `residual_*`. Every other column whose first value is a number is
// kept as an extra (`extra_names`, e.g. `temperature`); a text column is ignored. Accepts CRLF, a
// UTF-8 BOM, spaces around fields and blank lines. Every problem is reported as an InputError with
// the file, 1-based line and column name (line 0 for whole-file problems such as a missing file).
PoseDataset ReadPoseCsv(const std::string& path);

// The same, reading from a stream; source_name is used in messages and stored in the result.
PoseDataset ParsePoseCsv(std::istream& in, const std::string& source_name);

// One column of a pose table given as columns (a pandas DataFrame's): its name and values, as
// numbers, integers or text (`dtype` names the source's type in messages).
struct PoseColumn {
  enum Kind { kNumber, kInteger, kText };
  std::string name;
  Kind kind = kNumber;
  std::vector<double> numbers;
  std::vector<long long> integers;
  std::vector<std::string> texts;
  std::string dtype;
  std::size_t Size() const {
    return kind == kText ? texts.size() : kind == kInteger ? integers.size() : numbers.size();
  }
};

// A pose table given as columns, read by the rules of the pose CSV (the same column names and
// checks; row k is reported as line k + 2). Nothing is written or split as text: a cell cannot
// add fields or rows, and a column with a role (id, q*, meas_*, the groups) must not be text.
PoseDataset PosesFromColumns(const std::vector<PoseColumn>& columns, const std::string& source_name);

// The poses as a pose CSV that ReadPoseCsv reads back to the same numbers (17 significant
// digits): id, q1..qn, the measured points, the optional groups and the extras the data set has.
std::string FormatPoseCsv(const PoseDataset& data);

}  // namespace idcal

#endif  // IDCAL_DATA_CSV_READER_H_

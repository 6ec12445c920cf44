// Reads the small CSV reference tables of tests/fixtures/ (header row, comma-separated, no
// quoting) for parity tests.
#ifndef IDCAL_TESTS_FIXTURE_TABLE_H_
#define IDCAL_TESTS_FIXTURE_TABLE_H_

#include <Eigen/Core>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "idcal/data/csv_reader.h"

namespace idcal {
namespace testing_util {

struct FixtureTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  int Column(const std::string& name) const {
    for (size_t c = 0; c < header.size(); ++c) {
      if (header[c] == name) return static_cast<int>(c);
    }
    throw std::runtime_error("fixture has no column " + name);
  }
  double Number(size_t row, const std::string& column) const {
    return std::strtod(rows.at(row).at(Column(column)).c_str(), nullptr);
  }
};

inline std::vector<std::string> SplitCsvLine(std::string line) {
  if (!line.empty() && line.back() == '\r') line.pop_back();
  std::vector<std::string> cells;
  std::stringstream stream(line);
  std::string cell;
  while (std::getline(stream, cell, ',')) cells.push_back(cell);
  return cells;
}

inline FixtureTable ReadFixtureTable(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open fixture " + path);
  FixtureTable table;
  std::string line;
  std::getline(in, line);
  table.header = SplitCsvLine(line);
  while (std::getline(in, line)) {
    if (!line.empty()) table.rows.push_back(SplitCsvLine(line));
  }
  return table;
}

inline std::string FixturePath(const std::string& name) {
  return std::string(IDCAL_SOURCE_DIR) + "/tests/fixtures/sklearn/" + name;
}

// Reads a fixture "id,pred_x,pred_y,pred_z" file (full path) into ids and an n x 3 matrix.
inline Eigen::MatrixXd ReadPredictions(const std::string& path, std::vector<long long>* ids) {
  const FixtureTable table = ReadFixtureTable(path);
  Eigen::MatrixXd out(static_cast<Eigen::Index>(table.rows.size()), 3);
  for (size_t i = 0; i < table.rows.size(); ++i) {
    ids->push_back(std::stoll(table.rows[i].at(0)));
    for (int k = 0; k < 3; ++k) out(static_cast<Eigen::Index>(i), k) = std::stod(table.rows[i].at(k + 1));
  }
  return out;
}

// The fixtures' split of the shipped data: the first 42 rows in file order train, the other 18
// test; inputs q1..q6, targets residual_x/y/z.
constexpr int kTrainRows = 42;
struct Ur10Split {
  Eigen::MatrixXd x_train, y_train, x_test, y_test;
};
inline Ur10Split LoadSplit() {
  const PoseDataset data =
      ReadPoseCsv(std::string(IDCAL_SOURCE_DIR) + "/data/ur10/ur10_laser_tracker.csv");
  const int m = data.NumPoses();
  return {data.q.topRows(kTrainRows), data.residual->topRows(kTrainRows),
          data.q.bottomRows(m - kTrainRows), data.residual->bottomRows(m - kTrainRows)};
}

}  // namespace testing_util
}  // namespace idcal

#endif  // IDCAL_TESTS_FIXTURE_TABLE_H_

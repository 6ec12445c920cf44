// Reads the small CSV reference tables of tests/fixtures/ (header row, comma-separated, no
// quoting) for parity tests.
#ifndef IDCAL_TESTS_FIXTURE_TABLE_H_
#define IDCAL_TESTS_FIXTURE_TABLE_H_

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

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

}  // namespace testing_util
}  // namespace idcal

#endif  // IDCAL_TESTS_FIXTURE_TABLE_H_

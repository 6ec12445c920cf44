#include "idcal/data/numeric_table.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "idcal/core/error.h"

namespace idcal {
namespace {

std::vector<std::string> SplitLine(std::string line) {
  if (!line.empty() && line.back() == '\r') line.pop_back();
  std::vector<std::string> cells;
  std::stringstream stream(line);
  for (std::string cell; std::getline(stream, cell, ',');) cells.push_back(cell);
  return cells;
}

}  // namespace

NumericColumns ReadNumericColumns(const std::string& path, const std::vector<std::string>& columns,
                                  bool exact_header) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "", "cannot open file");
  std::string line;
  if (!std::getline(in, line)) throw InputError(path, 0, "", "file is empty");
  const std::vector<std::string> header = SplitLine(line);
  if (exact_header && header != columns) {
    std::string want;
    for (const std::string& c : columns) want += (want.empty() ? "" : ",") + c;
    throw InputError(path, 1, "", "unexpected header (want " + want + ")");
  }
  std::vector<int> index(columns.size(), -1);
  int id_column = -1;
  for (size_t c = 0; c < header.size(); ++c) {
    if (header[c] == "id") id_column = static_cast<int>(c);
    for (size_t k = 0; k < columns.size(); ++k) {
      if (header[c] == columns[k]) index[k] = static_cast<int>(c);
    }
  }
  for (size_t k = 0; k < columns.size(); ++k) {
    if (index[k] < 0) throw InputError(path, 1, columns[k], "missing required column");
  }
  NumericColumns table;
  std::vector<std::vector<double>> rows;
  for (int number = 2; std::getline(in, line); ++number) {
    const std::vector<std::string> cells = SplitLine(line);
    if (cells.empty()) continue;
    if (cells.size() != header.size()) {
      throw InputError(path, number, "", "expected " + std::to_string(header.size()) +
                                             " fields, got " + std::to_string(cells.size()));
    }
    std::vector<double> row;
    for (size_t k = 0; k < columns.size(); ++k) {
      const std::string& cell = cells[index[k]];
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      if (cell.empty() || *end != '\0' || !std::isfinite(v)) {
        throw InputError(path, number, columns[k], "not a finite number: '" + cell + "'");
      }
      row.push_back(v);
    }
    rows.push_back(row);
    table.ids.push_back(id_column >= 0 ? std::atoll(cells[id_column].c_str())
                                       : static_cast<long long>(rows.size()));
  }
  if (rows.empty()) throw InputError(path, 0, "", "no data rows");
  table.values.resize(static_cast<Eigen::Index>(rows.size()),
                      static_cast<Eigen::Index>(columns.size()));
  for (size_t r = 0; r < rows.size(); ++r) {
    for (size_t c = 0; c < columns.size(); ++c) table.values(r, c) = rows[r][c];
  }
  return table;
}

}  // namespace idcal

#include "idcal/data/numeric_table.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unordered_map>

#include "idcal/core/error.h"
#include "idcal/core/input_limits.h"
#include "idcal/data/dataset.h"

namespace idcal {
namespace {

// The comma-separated cells of line `number` of `path`, spaces and tabs around each removed (a
// blank line has none); the line and field limits are checked before it is split.
std::vector<std::string> SplitLine(std::string line, const std::string& path, int number) {
  CheckTableLine(path, number, line.size(),
                 1 + static_cast<size_t>(std::count(line.begin(), line.end(), ',')));
  if (!line.empty() && line.back() == '\r') line.pop_back();
  std::vector<std::string> cells;
  if (line.find_first_not_of(" \t") == std::string::npos) return cells;
  std::stringstream stream(line);
  for (std::string cell; std::getline(stream, cell, ',');) {
    const size_t first = cell.find_first_not_of(" \t");
    const size_t last = cell.find_last_not_of(" \t");
    cells.push_back(first == std::string::npos ? "" : cell.substr(first, last - first + 1));
  }
  if (line.back() == ',') cells.push_back("");
  return cells;
}

}  // namespace

NumericColumns ReadNumericColumns(const std::string& path, const std::vector<std::string>& columns,
                                  bool exact_header) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, 0, "", "is a directory");
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "", "cannot open file");
  std::string line;
  if (!ReadTableLine(in, path, 1, &line)) throw InputError(path, 0, "", "file is empty");
  if (line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // a UTF-8 byte order mark
  const std::vector<std::string> header = SplitLine(line, path, 1);
  if (exact_header && header != columns) {
    std::string want;
    for (const std::string& c : columns) want += (want.empty() ? "" : ",") + c;
    throw InputError(path, 1, "", "unexpected header (want " + want + ")");
  }
  std::vector<int> index(columns.size(), -1);
  int id_column = -1;
  for (size_t c = 0; c < header.size(); ++c) {
    for (size_t e = 0; e < c; ++e) {
      if (header[e] == header[c]) {
        throw InputError(path, 1, header[c], "column named twice (columns " +
                                                 std::to_string(e + 1) + " and " +
                                                 std::to_string(c + 1) + ")");
      }
    }
    if (header[c] == "id") id_column = static_cast<int>(c);
    for (size_t k = 0; k < columns.size(); ++k) {
      if (header[c] == columns[k]) index[k] = static_cast<int>(c);
    }
  }
  for (size_t k = 0; k < columns.size(); ++k) {
    if (index[k] < 0) throw InputError(path, 1, columns[k], "missing required column");
  }
  NumericColumns table;
  table.header = header;
  std::vector<std::vector<double>> rows;
  std::unordered_map<long long, int> line_of_id;
  for (int number = 2; ReadTableLine(in, path, number, &line); ++number) {
    const std::vector<std::string> cells = SplitLine(line, path, number);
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
    const long long id = id_column >= 0 ? ParsePoseId(cells[id_column], path, number, "id")
                                        : static_cast<long long>(rows.size());
    const auto [first, inserted] = line_of_id.emplace(id, number);
    if (!inserted) {
      throw InputError(path, number, "id", "duplicate id " + std::to_string(id) +
                                               " (first on line " +
                                               std::to_string(first->second) + ")");
    }
    table.ids.push_back(id);
    table.lines.push_back(number);
  }
  if (rows.empty()) throw InputError(path, 0, "", "no data rows");
  table.values.resize(static_cast<Eigen::Index>(rows.size()),
                      static_cast<Eigen::Index>(columns.size()));
  for (size_t r = 0; r < rows.size(); ++r) {
    for (size_t c = 0; c < columns.size(); ++c) table.values(r, c) = rows[r][c];
  }
  return table;
}

bool NumericColumns::HasColumn(const std::string& name) const {
  return std::find(header.begin(), header.end(), name) != header.end();
}

std::vector<long long> ReadIdColumn(const std::string& path, const std::string& key) {
  NumericColumns table;
  try {
    table = ReadNumericColumns(path, {});
  } catch (const InputError& e) {
    // A file that cannot be read at all is reported at the key that named it.
    if (e.line() == 0 && e.field().empty()) throw InputError(path, 0, key, e.message());
    throw;
  }
  if (!table.HasColumn("id")) throw InputError(path, 1, "id", "no id column (" + key + " needs one)");
  return table.ids;
}

}  // namespace idcal

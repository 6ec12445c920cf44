#include "idcal/data/csv_reader.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <algorithm>
#include <vector>

#include "idcal/core/error.h"
#include "idcal/core/input_limits.h"

namespace idcal {
namespace {

constexpr double kTwoPi = 6.283185307179586;

// Removes spaces and tabs at both ends.
std::string Trim(const std::string& s) {
  const std::size_t begin = s.find_first_not_of(" \t");
  if (begin == std::string::npos) return "";
  const std::size_t end = s.find_last_not_of(" \t");
  return s.substr(begin, end - begin + 1);
}

// Splits a line at commas and trims each field (no quoting).
std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(Trim(line.substr(start, comma - start)));
    if (comma == std::string::npos) return fields;
    start = comma + 1;
  }
}

// Returns k when name is "q<k>" with k >= 1 written without leading zeros, otherwise 0.
int JointIndex(const std::string& name) {
  if (name.size() < 2 || name.size() > 4 || name[0] != 'q' || name[1] == '0') return 0;
  int k = 0;
  for (std::size_t i = 1; i < name.size(); ++i) {
    if (name[i] < '0' || name[i] > '9') return 0;
    k = 10 * k + (name[i] - '0');
  }
  return k;
}

// Where the parser's records (the header, then the rows) come from.
class RecordSource {
 public:
  virtual ~RecordSource() = default;
  // The next record's fields and its 1-based line; false at the end.
  virtual bool Next(std::vector<std::string>* fields, int* line) = 0;
  // Called for each column the header gives a role (id, joints, points, groups).
  virtual void CheckRoleColumn(const std::string& /*name*/, std::size_t /*position*/) const {}
};

// The non-blank lines of a CSV stream, split at commas (the line and field limits enforced
// before a line is split).
class CsvLines final : public RecordSource {
 public:
  CsvLines(std::istream& in, const std::string& source) : in_(in), source_(source) {}

  bool Next(std::vector<std::string>* fields, int* line_number) override {
    std::string line;
    while (ReadTableLine(in_, source_, *line_number + 1, &line)) {
      ++*line_number;
      if (*line_number == 1 && line.compare(0, 3, "\xEF\xBB\xBF") == 0) line.erase(0, 3);
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (Trim(line).empty()) continue;
      CheckTableLine(source_, *line_number, line.size(),
                     1 + static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')));
      *fields = SplitFields(line);
      return true;
    }
    return false;
  }

 private:
  std::istream& in_;
  const std::string& source_;
};

// Given columns (a DataFrame's): the header is their names, row k is "line" k + 2, and no text
// is ever split, so a cell cannot add fields or rows. A column with a role must hold numbers.
class GivenColumns final : public RecordSource {
 public:
  GivenColumns(const std::vector<PoseColumn>& columns, const std::string& source)
      : columns_(columns), source_(source) {
    for (const PoseColumn& c : columns_) {
      if (c.name.find(',') != std::string::npos) {  // no pose CSV (to_csv) could hold it
        throw InputError(source_, 1, c.name, "a comma in a column name");
      }
      if (c.Size() != columns_.front().Size()) {
        throw InputError(source_, 0, c.name,
                         "column '" + c.name + "' has " + std::to_string(c.Size()) +
                             " values, column '" + columns_.front().name + "' " +
                             std::to_string(columns_.front().Size()));
      }
    }
    CheckTableLine(source_, 1, 0, columns_.size());
  }

  bool Next(std::vector<std::string>* fields, int* line) override {
    fields->clear();
    if (next_ == 0) {
      for (const PoseColumn& c : columns_) fields->push_back(c.name);
    } else {
      if (columns_.empty() || next_ > columns_.front().Size()) return false;
      char text[40];
      const std::size_t r = next_ - 1;
      for (const PoseColumn& c : columns_) {
        if (c.kind == PoseColumn::kText) {
          fields->push_back(c.texts[r]);
        } else if (c.kind == PoseColumn::kInteger) {
          fields->push_back(std::to_string(c.integers[r]));
        } else {
          std::snprintf(text, sizeof(text), "%.17g", c.numbers[r]);
          fields->push_back(text);
        }
      }
    }
    *line = static_cast<int>(++next_);
    return true;
  }

  void CheckRoleColumn(const std::string& name, std::size_t position) const override {
    const PoseColumn& c = columns_[position];
    if (c.kind == PoseColumn::kText) {
      throw InputError(source_, 1, name,
                       "column '" + name + "' holds " + (c.dtype.empty() ? "text" : c.dtype) +
                           " values; idcal reads it as numbers (convert it, e.g. astype(float))");
    }
  }

 private:
  const std::vector<PoseColumn>& columns_;
  const std::string& source_;
  std::size_t next_ = 0;
};

// Reads the header and data rows of a record source, tracking line numbers and column
// positions.
class PoseCsvParser {
 public:
  PoseCsvParser(RecordSource& records, const std::string& source)
      : records_(records), source_(source) {}

  PoseDataset Parse() {
    std::vector<std::string> header;
    if (!NextRecord(header)) throw InputError(source_, 0, "", "file is empty");
    header_line_ = line_number_;
    IndexHeader(header);
    ResolveColumns();
    std::vector<std::string> fields;
    while (NextRecord(fields)) ParseRow(fields);
    if (ids_.empty()) throw InputError(source_, 0, "", "no data rows after the header");
    return Build();
  }

 private:
  struct OptionalGroup {
    std::string prefix;
    std::optional<std::vector<std::size_t>> columns;  // positions when present
    std::vector<Eigen::VectorXd> rows;
  };
  struct Extra {
    std::string name;
    std::size_t position;
    bool numeric;
    std::vector<double> values;
  };
  static constexpr int kMaxPoints = 16;

  // The next record; false at the end.
  bool NextRecord(std::vector<std::string>& fields) { return records_.Next(&fields, &line_number_); }

  // Maps column names to positions; empty names are ignored, repeated names are an error.
  void IndexHeader(const std::vector<std::string>& header) {
    num_fields_ = header.size();
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i].empty()) continue;
      for (const char c : header[i]) {
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
          throw InputError(source_, header_line_, header[i],
                           "column " + std::to_string(i + 1) +
                               ": a control character in a column name");
        }
      }
      const auto [it, inserted] = columns_.emplace(header[i], i);
      if (!inserted) {
        throw InputError(source_, header_line_, header[i],
                         "duplicate column name (columns " + std::to_string(it->second + 1) +
                             " and " + std::to_string(i + 1) + ")");
      }
    }
  }

  // Position of a column that must exist.
  std::size_t Require(const std::string& name) const {
    const auto it = columns_.find(name);
    if (it == columns_.end()) {
      throw InputError(source_, header_line_, name, "missing required column");
    }
    return it->second;
  }

  // Positions of prefix + each suffix when the group is present; an incomplete group is an error.
  std::optional<std::vector<std::size_t>> Group(const std::string& prefix,
                                                const std::vector<std::string>& suffixes = {
                                                    "_x", "_y", "_z"}) const {
    int present = 0;
    for (const std::string& suffix : suffixes) present += columns_.count(prefix + suffix) ? 1 : 0;
    if (present == 0) return std::nullopt;
    std::vector<std::size_t> positions;
    for (const std::string& suffix : suffixes) {
      if (!columns_.count(prefix + suffix)) {
        std::string all;
        for (const std::string& s : suffixes) all += (all.empty() ? "" : ", ") + s;
        throw InputError(source_, header_line_, prefix + suffix,
                         "missing column: the " + prefix + "* group needs all of " + all);
      }
      positions.push_back(Require(prefix + suffix));
    }
    return positions;
  }

  // Finds the required and optional columns; joint columns must be q1..qN without gaps.
  void ResolveColumns() {
    id_column_ = Require("id");
    Require("q1");
    int num_joints = 0;
    while (columns_.count("q" + std::to_string(num_joints + 1))) ++num_joints;
    for (const auto& [name, position] : columns_) {
      if (JointIndex(name) > num_joints) {
        const std::string gap = "q" + std::to_string(num_joints + 1);
        throw InputError(source_, header_line_, gap,
                         "missing column: " + name + " is present, so joint columns q1.." + name +
                             " must all exist");
      }
    }
    for (int k = 1; k <= num_joints; ++k) q_columns_.push_back(Require("q" + std::to_string(k)));
    measured_columns_ = {Require("meas_x"), Require("meas_y"), Require("meas_z")};
    for (const char* name : {"nominal", "calibrated", "residual"}) {
      optional_groups_.push_back({name, Group(name), {}});
    }
    optional_groups_.push_back({"meas_std", Group("meas_std"), {}});
    optional_groups_.push_back({"meas_std_r", Group("meas_std", {"_rx", "_ry", "_rz"}), {}});
    optional_groups_.push_back({"meas_q", Group("meas", {"_qw", "_qx", "_qy", "_qz"}), {}});
    for (int k = 2; k <= kMaxPoints; ++k) {
      const std::string prefix = "meas" + std::to_string(k);
      std::optional<std::vector<std::size_t>> group = Group(prefix);
      if (!group) break;
      point_groups_.push_back({prefix, group, {}});
    }
    // Every other column is an extra (kept when its values are numbers).
    std::set<std::size_t> known(q_columns_.begin(), q_columns_.end());
    known.insert(id_column_);
    known.insert(measured_columns_.begin(), measured_columns_.end());
    for (const OptionalGroup* group : AllGroups()) {
      if (group->columns) known.insert(group->columns->begin(), group->columns->end());
    }
    for (const auto& [name, position] : columns_) {
      if (!known.count(position)) {
        extras_.push_back({name, position, true, {}});
      } else {
        records_.CheckRoleColumn(name, position);
      }
    }
    std::sort(extras_.begin(), extras_.end(),
              [](const Extra& a, const Extra& b) { return a.position < b.position; });
  }

  std::vector<OptionalGroup*> AllGroups() {
    std::vector<OptionalGroup*> groups;
    for (OptionalGroup& g : optional_groups_) groups.push_back(&g);
    for (OptionalGroup& g : point_groups_) groups.push_back(&g);
    return groups;
  }

  // The name of the column at a position (for messages).
  std::string ColumnName(std::size_t position) const {
    for (const auto& [name, p] : columns_) {
      if (p == position) return name;
    }
    return "";
  }

  // A finite number from the whole field.
  double ParseNumber(const std::vector<std::string>& fields, std::size_t position) const {
    const std::string& text = fields[position];
    if (text.empty()) throw InputError(source_, line_number_, ColumnName(position), "empty value");
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    if (end != text.c_str() + text.size()) {
      throw InputError(source_, line_number_, ColumnName(position), "not a number: '" + text + "'");
    }
    if (!std::isfinite(value)) {
      throw InputError(source_, line_number_, ColumnName(position),
                       "non-finite value '" + text + "'");
    }
    return value;
  }

  long long ParseId(const std::vector<std::string>& fields) const {
    return ParsePoseId(fields[id_column_], source_, line_number_, "id");
  }

  // Three numbers from the given columns.
  Eigen::Vector3d ParsePoint(const std::vector<std::string>& fields,
                             const std::vector<std::size_t>& positions) const {
    return Eigen::Vector3d(ParseNumber(fields, positions[0]), ParseNumber(fields, positions[1]),
                           ParseNumber(fields, positions[2]));
  }

  void ParseRow(const std::vector<std::string>& fields) {
    if (fields.size() != num_fields_) {
      throw InputError(source_, line_number_, "",
                       "expected " + std::to_string(num_fields_) + " fields, got " +
                           std::to_string(fields.size()));
    }
    const long long id = ParseId(fields);
    const auto [first, inserted] = line_of_id_.emplace(id, line_number_);
    if (!inserted) {
      throw InputError(source_, line_number_, "id",
                       "duplicate id " + std::to_string(id) + " (first on line " +
                           std::to_string(first->second) + ")");
    }
    std::vector<double> q;
    for (std::size_t position : q_columns_) {
      q.push_back(ParseNumber(fields, position));
      if (std::abs(q.back()) > kTwoPi) {
        throw InputError(
            source_, line_number_, ColumnName(position),
            "value " + fields[position] + " beyond ±2π rad: the file is probably in degrees");
      }
    }
    measured_.push_back(ParsePoint(fields, measured_columns_));
    for (OptionalGroup* group : AllGroups()) {
      if (!group->columns) continue;
      Eigen::VectorXd values(static_cast<Eigen::Index>(group->columns->size()));
      for (std::size_t c = 0; c < group->columns->size(); ++c) {
        values(static_cast<Eigen::Index>(c)) = ParseNumber(fields, (*group->columns)[c]);
      }
      group->rows.push_back(values);
    }
    for (Extra& extra : extras_) {
      if (!extra.numeric) continue;
      const std::string& text = fields[extra.position];
      char* end = nullptr;
      std::strtod(text.c_str(), &end);
      const bool is_number = !text.empty() && end == text.c_str() + text.size();
      if (!is_number && extra.values.empty()) {
        extra.numeric = false;  // a text column (a timestamp, a comment): not kept
        continue;
      }
      extra.values.push_back(ParseNumber(fields, extra.position));
    }
    ids_.push_back(id);
    lines_.push_back(line_number_);
    q_.push_back(std::move(q));
  }

  // Copies the collected rows into the data set's matrices.
  PoseDataset Build() const {
    const Eigen::Index m = static_cast<Eigen::Index>(ids_.size());
    const Eigen::Index n = static_cast<Eigen::Index>(q_columns_.size());
    PoseDataset data;
    data.source = source_;
    data.ids = ids_;
    data.lines = lines_;
    data.q.resize(m, n);
    data.measured.resize(m, 3);
    for (Eigen::Index i = 0; i < m; ++i) {
      for (Eigen::Index j = 0; j < n; ++j) data.q(i, j) = q_[i][j];
      data.measured.row(i) = measured_[i].transpose();
    }
    std::optional<Eigen::MatrixXd>* targets[] = {&data.nominal, &data.calibrated, &data.residual,
                                                 &data.position_std, &data.orientation_std,
                                                 &data.orientation};
    for (std::size_t g = 0; g < optional_groups_.size(); ++g) {
      if (optional_groups_[g].columns) *targets[g] = Rows(optional_groups_[g]);
    }
    if (data.orientation) {
      for (Eigen::Index i = 0; i < m; ++i) {
        const double norm = data.orientation->row(i).norm();
        if (!(std::abs(norm - 1.0) < 1e-3)) {
          throw InputError(source_, lines_[i], "meas_qw",
                           "quaternion of norm " + std::to_string(norm) +
                               " (w, x, y, z of a rotation have norm 1)");
        }
        data.orientation->row(i) /= norm;
      }
    }
    for (const OptionalGroup& group : point_groups_) data.extra_points.push_back(Rows(group));
    std::vector<const Extra*> kept;
    for (const Extra& extra : extras_) {
      if (extra.numeric) kept.push_back(&extra);
    }
    data.extra.resize(m, static_cast<Eigen::Index>(kept.size()));
    for (std::size_t c = 0; c < kept.size(); ++c) {
      data.extra_names.push_back(kept[c]->name);
      for (Eigen::Index i = 0; i < m; ++i) data.extra(i, c) = kept[c]->values[i];
    }
    return data;
  }

  Eigen::MatrixXd Rows(const OptionalGroup& group) const {
    const Eigen::Index m = static_cast<Eigen::Index>(group.rows.size());
    Eigen::MatrixXd values(m, static_cast<Eigen::Index>(group.columns->size()));
    for (Eigen::Index i = 0; i < m; ++i) values.row(i) = group.rows[i].transpose();
    return values;
  }

  RecordSource& records_;
  const std::string& source_;
  int line_number_ = 0;
  int header_line_ = 0;
  std::size_t num_fields_ = 0;
  std::map<std::string, std::size_t> columns_;
  std::size_t id_column_ = 0;
  std::vector<std::size_t> q_columns_;
  std::vector<std::size_t> measured_columns_;
  std::vector<OptionalGroup> optional_groups_;
  std::vector<OptionalGroup> point_groups_;
  std::vector<Extra> extras_;
  std::map<long long, int> line_of_id_;
  std::vector<long long> ids_;
  std::vector<int> lines_;
  std::vector<std::vector<double>> q_;
  std::vector<Eigen::Vector3d> measured_;
};

}  // namespace

PoseDataset ParsePoseCsv(std::istream& in, const std::string& source_name) {
  CsvLines lines(in, source_name);
  return PoseCsvParser(lines, source_name).Parse();
}

PoseDataset PosesFromColumns(const std::vector<PoseColumn>& columns,
                             const std::string& source_name) {
  GivenColumns given(columns, source_name);
  return PoseCsvParser(given, source_name).Parse();
}

PoseDataset ReadPoseCsv(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, 0, "", "is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot open file");
  return ParsePoseCsv(in, path);
}

std::string FormatPoseCsv(const PoseDataset& data) {
  // Every group as (column names, matrix), in the canonical column order.
  std::vector<std::pair<std::vector<std::string>, const Eigen::MatrixXd*>> groups;
  const auto xyz = [](const std::string& prefix) {
    return std::vector<std::string>{prefix + "_x", prefix + "_y", prefix + "_z"};
  };
  groups.push_back({xyz("meas"), &data.measured});
  for (size_t k = 0; k < data.extra_points.size(); ++k) {
    groups.push_back({xyz("meas" + std::to_string(k + 2)), &data.extra_points[k]});
  }
  if (data.orientation) groups.push_back({{"meas_qw", "meas_qx", "meas_qy", "meas_qz"}, &*data.orientation});
  if (data.position_std) groups.push_back({xyz("meas_std"), &*data.position_std});
  if (data.orientation_std) {
    groups.push_back({{"meas_std_rx", "meas_std_ry", "meas_std_rz"}, &*data.orientation_std});
  }
  if (data.nominal) groups.push_back({xyz("nominal"), &*data.nominal});
  if (data.calibrated) groups.push_back({xyz("calibrated"), &*data.calibrated});
  if (data.residual) groups.push_back({xyz("residual"), &*data.residual});
  std::string out = "id";
  for (int j = 1; j <= data.NumJoints(); ++j) out += ",q" + std::to_string(j);
  for (const auto& group : groups) {
    for (const std::string& name : group.first) out += "," + name;
  }
  for (const std::string& name : data.extra_names) out += "," + name;
  out += "\n";
  char buffer[40];
  const auto number = [&](double v) {
    std::snprintf(buffer, sizeof(buffer), ",%.17g", v);
    out += buffer;
  };
  for (int i = 0; i < data.NumPoses(); ++i) {
    out += std::to_string(data.ids[i]);
    for (int j = 0; j < data.NumJoints(); ++j) number(data.q(i, j));
    for (const auto& group : groups) {
      for (Eigen::Index c = 0; c < group.second->cols(); ++c) number((*group.second)(i, c));
    }
    for (Eigen::Index c = 0; c < data.extra.cols(); ++c) number(data.extra(i, c));
    out += "\n";
  }
  return out;
}

}  // namespace idcal

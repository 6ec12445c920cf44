// Data dialects: the reader (ParseDialectCsv, ReadDialectCsv). The declarations and the rotation
// conventions are in dialect.cc.
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <utility>

#include "idcal/core/error.h"
#include "idcal/core/input_limits.h"
#include "idcal/data/dialect.h"

namespace idcal {
namespace {

constexpr double kTwoPi = 2.0 * M_PI;

std::string Trim(const std::string& s) {
  const size_t begin = s.find_first_not_of(" \t");
  if (begin == std::string::npos) return "";
  return s.substr(begin, s.find_last_not_of(" \t") - begin + 1);
}

// Columns read together, converted by one factor (1 for quaternions and extras).
struct ColumnGroup {
  std::string key;                 // dialect key of the group ("position_std", "extras[0]")
  std::vector<std::string> names;  // column names, in the dialect's order
  bool optional = false;
  double scale = 1.0;
  std::vector<size_t> positions;  // in the header; empty when the file lacks the group
  std::vector<double> values;     // names.size() per row, converted
};

class DialectReader {
 public:
  DialectReader(std::istream& in, const DataDialect& dialect, const std::string& source)
      : in_(in), dialect_(dialect), source_(source) {}

  PoseDataset Read() {
    CheckDialect();
    MakeGroups();
    std::vector<std::string> fields;
    if (!NextRecord(&fields)) {
      throw InputError(source_, 0, "",
                       dialect_.skip_rows > 0
                           ? "no header row after the " + std::to_string(dialect_.skip_rows) +
                                 " skipped lines (skip_rows)"
                           : "no header row (the file is empty)");
    }
    header_line_ = line_;
    IndexHeader(fields);
    while (NextRecord(&fields)) ReadRow(fields);
    if (lines_.empty()) throw InputError(source_, 0, "", "no data rows after the header");
    return Build();
  }

 private:
  enum Group {
    kJoints,
    kPosition,
    kOrientation,
    kPositionStd,
    kOrientationStd,
    kDeviation,
    kFirstExtra
  };

  void CheckDialect() const {
    std::string message = ValidateObject(dialect_);
    std::string field;
    if (message.empty()) message = dialect_.CrossKeyProblem(&field);
    if (!message.empty()) throw InputError(dialect_.source, 0, field, "data dialect: " + message);
  }

  void MakeGroups() {
    const OrientationColumns& o = dialect_.orientation;
    groups_ = {{"joints", dialect_.joints.columns, false, RadiansPer(dialect_.joints.unit), {}, {}},
               {"position",
                dialect_.position.columns,
                false,
                MillimetresPer(dialect_.position.unit),
                {},
                {}},
               {"orientation",
                o.columns,
                o.optional,
                o.convention.HasAngleUnit() ? RadiansPer(o.unit) : 1.0,
                {},
                {}},
               {"position_std",
                dialect_.position_std.columns,
                dialect_.position_std.optional,
                MillimetresPer(dialect_.position_std.unit),
                {},
                {}},
               {"orientation_std",
                dialect_.orientation_std.columns,
                dialect_.orientation_std.optional,
                RadiansPer(dialect_.orientation_std.unit),
                {},
                {}},
               {"position.deviation",
                dialect_.position.deviation,
                false,
                MillimetresPer(dialect_.position.unit),
                {},
                {}}};
    for (size_t i = 0; i < dialect_.extras.size(); ++i) {
      const ExtraColumn& extra = dialect_.extras[i];
      groups_.push_back(
          {"extras[" + std::to_string(i) + "]", {extra.column}, extra.optional, 1.0, {}, {}});
    }
  }

  // The next line that is neither blank nor a comment, split into fields; false at the end.
  bool NextRecord(std::vector<std::string>* fields) {
    std::string line;
    while (ReadTableLine(in_, source_, line_ + 1, &line)) {
      ++line_;
      if (line_ == 1 && line.compare(0, 3, "\xEF\xBB\xBF") == 0) line.erase(0, 3);
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line_ <= dialect_.skip_rows) continue;
      const std::string trimmed = Trim(line);
      if (trimmed.empty()) continue;
      if (!dialect_.comment.empty() && trimmed.rfind(dialect_.comment, 0) == 0) continue;
      Split(line, fields);
      CheckTableLine(source_, line_, line.size(), fields->size());
      return true;
    }
    return false;
  }

  // Splits at the delimiter; a field that starts with the quote runs to the closing quote.
  void Split(const std::string& line, std::vector<std::string>* fields) const {
    const char delimiter = dialect_.delimiter[0];
    const char quote = dialect_.quote.empty() ? '\0' : dialect_.quote[0];
    fields->clear();
    size_t i = 0;
    for (;;) {
      while (i < line.size() && line[i] != delimiter && (line[i] == ' ' || line[i] == '\t')) ++i;
      std::string field;
      if (quote != '\0' && i < line.size() && line[i] == quote) {
        const size_t opened = i++;
        for (;; ++i) {
          if (i >= line.size()) {
            throw InputError(
                source_, line_, "",
                "unterminated quote (opened at character " + std::to_string(opened + 1) + ")");
          }
          if (line[i] != quote) {
            field += line[i];
          } else if (i + 1 < line.size() && line[i + 1] == quote) {
            field += quote;
            ++i;
          } else {
            break;
          }
        }
        ++i;
        while (i < line.size() && line[i] != delimiter && (line[i] == ' ' || line[i] == '\t')) ++i;
        if (i < line.size() && line[i] != delimiter) {
          throw InputError(source_, line_, "",
                           "text after a closing quote at character " + std::to_string(i + 1));
        }
      } else {
        const size_t end = line.find(delimiter, i);
        field = Trim(line.substr(i, end == std::string::npos ? std::string::npos : end - i));
        i = end == std::string::npos ? line.size() : end;
      }
      fields->push_back(std::move(field));
      if (i >= line.size()) return;
      CheckTableLine(source_, line_, line.size(), fields->size() + 1);  // while splitting
      ++i;  // the delimiter
    }
  }

  // Position of a column named once in the header, or npos.
  size_t Find(const std::string& name) const {
    const auto it = header_.find(name);
    if (it == header_.end()) return std::string::npos;
    if (it->second.size() > 1) {
      throw InputError(source_, header_line_, name,
                       "the header names this column twice (columns " +
                           std::to_string(it->second[0] + 1) + " and " +
                           std::to_string(it->second[1] + 1) + ")");
    }
    return it->second[0];
  }

  void IndexHeader(const std::vector<std::string>& header) {
    num_fields_ = header.size();
    for (size_t i = 0; i < header.size(); ++i) {
      if (!header[i].empty()) header_[header[i]].push_back(i);
    }
    if (!dialect_.id.empty()) {
      id_position_ = Find(dialect_.id);
      if (id_position_ == std::string::npos) {
        throw InputError(source_, header_line_, dialect_.id, "missing column (dialect key id)");
      }
    }
    for (ColumnGroup& group : groups_) {
      std::vector<size_t> positions;
      size_t missing = group.names.size();
      for (size_t k = 0; k < group.names.size(); ++k) {
        positions.push_back(Find(group.names[k]));
        if (positions.back() == std::string::npos && missing == group.names.size()) missing = k;
      }
      if (missing == group.names.size()) {
        group.positions = std::move(positions);
        continue;
      }
      size_t present = 0;
      for (size_t p : positions) present += p != std::string::npos ? 1 : 0;
      if (group.optional && present == 0) continue;
      const std::string key = group.key + (group.key.rfind("extras", 0) == 0
                                               ? ".column"
                                               : ".columns[" + std::to_string(missing) + "]");
      throw InputError(source_, header_line_, group.names[missing],
                       "missing column (dialect key " + key +
                           (group.optional ? "; the group is optional, but the file has " +
                                                 std::to_string(present) + " of its " +
                                                 std::to_string(group.names.size()) +
                                                 " columns: it is read whole or not at all)"
                                           : ")"));
    }
  }

  // A finite number in the dialect's notation.
  double Number(const std::vector<std::string>& fields, size_t position,
                const std::string& column) const {
    const std::string& text = fields[position];
    if (text.empty()) throw InputError(source_, line_, column, "empty value");
    std::string plain = text;
    if (dialect_.decimal == ",") {
      if (plain.find('.') != std::string::npos) {
        throw InputError(source_, line_, column,
                         "not a number: '" + text + "' (the decimal separator is ',')");
      }
      for (char& c : plain) c = c == ',' ? '.' : c;
    }
    const char* begin = plain.data();
    const char* end = begin + plain.size();
    if (*begin == '+' && end - begin > 1 && begin[1] != '-' && begin[1] != '+') ++begin;
    double value = 0;
    const std::from_chars_result result = std::from_chars(begin, end, value);
    if (result.ec == std::errc::result_out_of_range && result.ptr == end) {
      throw InputError(source_, line_, column, "number out of range: '" + text + "'");
    }
    if (result.ec != std::errc() || result.ptr != end) {
      throw InputError(source_, line_, column, "not a number: '" + text + "'");
    }
    if (!std::isfinite(value)) {
      throw InputError(source_, line_, column, "non-finite value '" + text + "'");
    }
    return value;
  }

  long long Id(const std::vector<std::string>& fields) const {
    return ParsePoseId(fields[id_position_], source_, line_, dialect_.id);
  }

  void ReadRow(const std::vector<std::string>& fields) {
    if (fields.size() != num_fields_) {
      throw InputError(source_, line_, "",
                       "expected " + std::to_string(num_fields_) +
                           " fields (as the header on line " + std::to_string(header_line_) +
                           "), got " + std::to_string(fields.size()));
    }
    const long long id =
        dialect_.id.empty() ? static_cast<long long>(lines_.size()) + 1 : Id(fields);
    const auto [first, inserted] = line_of_id_.emplace(id, line_);
    if (!inserted) {
      throw InputError(source_, line_, dialect_.id,
                       "duplicate id " + std::to_string(id) + " (first on line " +
                           std::to_string(first->second) + ")");
    }
    for (size_t g = 0; g < groups_.size(); ++g) {
      ColumnGroup& group = groups_[g];
      for (size_t k = 0; k < group.positions.size(); ++k) {
        const double value = group.scale * Number(fields, group.positions[k], group.names[k]);
        if (!std::isfinite(value)) {
          throw InputError(source_, line_, group.names[k],
                           "'" + fields[group.positions[k]] +
                               "' is not a finite number once converted to idcal's units");
        }
        if (g == kJoints && std::abs(value) > kTwoPi) {
          throw InputError(source_, line_, group.names[k],
                           "joint angle " + fields[group.positions[k]] +
                               " is beyond ±2π rad with "
                               "joints.unit " +
                               EnumToName(AngleUnitNames(), dialect_.joints.unit) +
                               ": is the unit right?");
        }
        group.values.push_back(value);
      }
    }
    if (!groups_[kOrientation].positions.empty()) ReadOrientation();
    lines_.push_back(line_);
    ids_.push_back(id);
  }

  // Turns the orientation values just read into a quaternion (w, x, y, z).
  void ReadOrientation() {
    ColumnGroup& group = groups_[kOrientation];
    const RotationConvention& convention = dialect_.orientation.convention;
    const size_t n = group.names.size();
    const double* values = group.values.data() + group.values.size() - n;
    if (!convention.HasAngleUnit()) {
      const double norm = Eigen::Map<const Eigen::Vector4d>(values).norm();
      if (!(std::abs(norm - 1.0) < 1e-3)) {
        throw InputError(source_, line_, group.names[0],
                         "quaternion of norm " + std::to_string(norm) +
                             " (the four values of a rotation have norm 1)");
      }
    }
    const Eigen::Quaterniond q = RotationFromValues(convention, values);
    quaternions_.insert(quaternions_.end(), {q.w(), q.x(), q.y(), q.z()});
  }

  // The rows of a group as an m x width matrix.
  static Eigen::MatrixXd Rows(const std::vector<double>& values, Eigen::Index m,
                              Eigen::Index width) {
    Eigen::MatrixXd out(m, width);
    for (Eigen::Index i = 0; i < m; ++i) {
      for (Eigen::Index c = 0; c < width; ++c) out(i, c) = values[i * width + c];
    }
    return out;
  }

  PoseDataset Build() const {
    const Eigen::Index m = static_cast<Eigen::Index>(lines_.size());
    const auto rows = [&](int g) {
      return Rows(groups_[g].values, m, static_cast<Eigen::Index>(groups_[g].names.size()));
    };
    PoseDataset data;
    data.source = source_;
    data.ids = ids_;
    data.lines = lines_;
    data.q = rows(kJoints);
    data.measured = rows(kPosition);
    if (!groups_[kDeviation].positions.empty()) data.measured += rows(kDeviation);
    if (!groups_[kOrientation].positions.empty()) data.orientation = Rows(quaternions_, m, 4);
    if (!groups_[kPositionStd].positions.empty()) data.position_std = rows(kPositionStd);
    if (!groups_[kOrientationStd].positions.empty()) data.orientation_std = rows(kOrientationStd);
    std::vector<int> kept;
    for (size_t g = kFirstExtra; g < groups_.size(); ++g) {
      if (!groups_[g].positions.empty()) kept.push_back(static_cast<int>(g));
    }
    data.extra.resize(m, static_cast<Eigen::Index>(kept.size()));
    for (size_t c = 0; c < kept.size(); ++c) {
      data.extra_names.push_back(dialect_.extras[kept[c] - kFirstExtra].name);
      data.extra.col(static_cast<Eigen::Index>(c)) = rows(kept[c]).col(0);
    }
    return data;
  }

  std::istream& in_;
  const DataDialect& dialect_;
  const std::string& source_;
  int line_ = 0;
  int header_line_ = 0;
  size_t num_fields_ = 0;
  std::map<std::string, std::vector<size_t>> header_;  // column name -> positions
  size_t id_position_ = std::string::npos;
  std::vector<ColumnGroup> groups_;
  std::vector<double> quaternions_;  // w, x, y, z per row
  std::map<long long, int> line_of_id_;
  std::vector<long long> ids_;
  std::vector<int> lines_;
};

}  // namespace

PoseDataset ParseDialectCsv(std::istream& in, const DataDialect& dialect,
                            const std::string& source) {
  return DialectReader(in, dialect, source).Read();
}

PoseDataset ReadDialectCsv(const std::string& path, const DataDialect& dialect) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, 0, "", "is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot open file");
  return ParseDialectCsv(in, dialect, path);
}

}  // namespace idcal

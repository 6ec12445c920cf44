// Reading an output directory for the HTML report: which kind it is, and its files parsed.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <system_error>

#include "idcal/core/error.h"
#include "idcal/core/input_limits.h"
#include "idcal/core/json_reader.h"
#include "idcal/report/html_report.h"
#include "idcal/yaml/yaml_reader.h"

namespace idcal {
namespace {
namespace fs = std::filesystem;

// A PNG figure embedded in a report: larger ones are refused rather than bloating the page.
constexpr std::size_t kMaxImageBytes = 16u << 20;

const char kExpected[] =
    "expected an output directory of idcal calibrate (metrics.json and calibration.yaml), "
    "idcal run (metrics.json with \"protocol\"), idcal fit (bundle.json) or idcal evaluate "
    "(metrics.json and poses.csv)";

// RFC 4180 records of `text` (quoted fields may hold commas, quotes and line breaks); blank
// lines are skipped. Each record's first line is kept for messages.
CsvTable ParseCsv(const std::string& text, const std::string& path, const std::string& name) {
  CsvTable table;
  table.name = name;
  std::vector<std::string> record;
  std::string field;
  bool quoted = false, any = false;
  int line = 1, record_line = 1;
  std::size_t record_start = 0;
  const auto finish_record = [&](std::size_t end) {
    record.push_back(field);
    field.clear();
    CheckTableLine(path, record_line, end - record_start, record.size());
    if (table.header.empty()) {
      table.header = record;
    } else if (record.size() != table.header.size()) {
      throw InputError(path, record_line, "",
                       "a row of " + std::to_string(record.size()) + " fields; the header has " +
                           std::to_string(table.header.size()));
    } else {
      table.rows.push_back(record);
    }
    record.clear();
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        if (c == '\n') ++line;
        field += c;
      }
      continue;
    }
    if (c == '"' && field.empty()) {
      quoted = any = true;
    } else if (c == ',') {
      record.push_back(field);
      field.clear();
      any = true;
    } else if (c == '\n' || c == '\r') {
      if (any || !field.empty()) finish_record(i);
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      any = false;
      ++line;
      record_line = line;
      record_start = i + 1;
    } else {
      field += c;
      any = true;
    }
  }
  if (quoted) throw InputError(path, record_line, "", "a quoted field is not closed");
  if (any || !field.empty()) finish_record(text.size());
  if (table.header.empty()) throw InputError(path, 0, "", "an empty CSV file");
  return table;
}

std::string Base64(const std::string& bytes) {
  static const char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    unsigned long v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size())
      v |= static_cast<unsigned long>(static_cast<unsigned char>(bytes[i + 1])) << 8;
    if (i + 2 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 2]);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kAlphabet[v & 63] : '=';
  }
  return out;
}

// The regular files of dir/sub ending in `extension`, sorted ("sub/name" each).
std::vector<std::string> FilesIn(const fs::path& dir,
                                 const std::string& sub,
                                 const std::string& extension) {
  std::vector<std::string> names;
  std::error_code ec;
  if (!fs::is_directory(dir / sub, ec)) return names;
  for (const fs::directory_entry& e : fs::directory_iterator(dir / sub, ec)) {
    const std::string name = e.path().filename().string();
    if (e.is_regular_file(ec) && name.size() > extension.size() &&
        name.compare(name.size() - extension.size(), extension.size(), extension) == 0) {
      names.push_back(sub + "/" + name);
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

class DirectoryReader {
 public:
  explicit DirectoryReader(const std::string& dir) : dir_(dir) {}

  bool Has(const std::string& name) const {
    std::error_code ec;
    return fs::is_regular_file(dir_ / name, ec);
  }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  ConfigNode Json(const std::string& name) const { return ReadJsonFile(Path(name)); }
  ConfigNode OptionalJson(const std::string& name) const {
    return Has(name) ? Json(name) : ConfigNode();
  }
  ConfigNode OptionalYaml(const std::string& name) const {
    return Has(name) ? ReadYamlFile(Path(name)) : ConfigNode();
  }
  void AddCsv(const std::string& name, ReportSources* out) const {
    if (!Has(name)) return;
    out->tables.push_back(
        ParseCsv(ReadTextFile(Path(name), kMaxBundleFileBytes, "CSV file"), Path(name), name));
  }
  void AddImages(ReportSources* out) const {
    for (const std::string& name : FilesIn(dir_, "figures", ".png")) {
      const std::string bytes = ReadTextFile(Path(name), kMaxImageBytes, "PNG figure");
      if (bytes.compare(0, 8, "\x89PNG\r\n\x1a\n", 8) != 0) {
        throw InputError(Path(name), 0, "", "not a PNG file");
      }
      out->images.push_back({name, bytes.size(), Base64(bytes)});
    }
  }

 private:
  fs::path dir_;
};

// metrics.json must hold an object (every idcal command writes one).
void RequireObject(const ConfigNode& node, const std::string& path) {
  if (!node.IsMap()) throw InputError(path, node.line, "", "expected a JSON object");
}

}  // namespace

std::string ReportKindName(ReportKind kind) {
  switch (kind) {
    case ReportKind::kCalibration:
      return "calibration";
    case ReportKind::kRun:
      return "run";
    case ReportKind::kBundle:
      return "bundle";
    case ReportKind::kEvaluation:
      return "evaluation";
  }
  return "unknown";
}

int CsvTable::Column(const std::string& column) const {
  const auto it = std::find(header.begin(), header.end(), column);
  return it == header.end() ? -1 : static_cast<int>(it - header.begin());
}

double CsvTable::Number(std::size_t row, int column) const {
  if (column < 0 || row >= rows.size()) return std::nan("");
  const std::string& text = rows[row][static_cast<std::size_t>(column)];
  double value = std::nan("");
  if (!ParseNumberText(text, &value)) return std::nan("");
  return value;
}

const CsvTable* ReportSources::Table(const std::string& name) const {
  for (const CsvTable& t : tables) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

ReportSources ReadReportSources(const std::string& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec))
    throw InputError(dir, 0, "", std::string("no such directory; ") + kExpected);
  if (!fs::is_directory(dir, ec))
    throw InputError(dir, 0, "", std::string("not a directory; ") + kExpected);
  const DirectoryReader files(dir);
  ReportSources s;
  s.dir = dir;
  if (files.Has("bundle.json")) {
    s.kind = ReportKind::kBundle;
    s.bundle = files.Json("bundle.json");
    RequireObject(s.bundle, files.Path("bundle.json"));
    const ConfigNode* format = s.bundle.Find("format");
    if (format == nullptr || !format->IsScalar() || format->text() != "idcal-bundle") {
      throw InputError(files.Path("bundle.json"), format != nullptr ? format->line : 1, "format",
                       "not an idcal model bundle (format idcal-bundle)");
    }
  } else if (files.Has("metrics.json")) {
    s.metrics = files.Json("metrics.json");
    RequireObject(s.metrics, files.Path("metrics.json"));
    if (s.metrics.Find("protocol") != nullptr) {
      s.kind = ReportKind::kRun;
    } else if (files.Has("calibration.yaml")) {
      s.kind = ReportKind::kCalibration;
    } else if (files.Has("poses.csv") && s.metrics.Find("evaluated") != nullptr) {
      s.kind = ReportKind::kEvaluation;
    } else {
      throw InputError(dir, 0, "",
                       std::string("metrics.json is none of the known kinds; ") + kExpected);
    }
  } else {
    throw InputError(dir, 0, "", std::string("neither metrics.json nor bundle.json; ") + kExpected);
  }
  switch (s.kind) {
    case ReportKind::kCalibration:
      s.calibration = files.OptionalYaml("calibration.yaml");
      files.AddCsv("residuals.csv", &s);
      files.AddCsv("spectrum.csv", &s);
      break;
    case ReportKind::kRun:
      files.AddCsv("predictions.csv", &s);
      files.AddCsv("spectrum.csv", &s);
      for (const std::string& name : FilesIn(dir, "tables", ".csv")) files.AddCsv(name, &s);
      break;
    case ReportKind::kBundle:
      s.calibration = files.OptionalYaml("calibration.yaml");
      files.AddCsv("training_poses.csv", &s);
      break;
    case ReportKind::kEvaluation:
      files.AddCsv("poses.csv", &s);
      break;
  }
  s.provenance = files.OptionalJson("provenance.json");
  s.config = files.OptionalYaml("config.resolved.yaml");
  files.AddImages(&s);
  return s;
}

ReportSources CalibrationReportSources(const std::string& metrics_json,
                                       const std::string& calibration_yaml,
                                       const std::string& source) {
  ReportSources s;
  s.kind = ReportKind::kCalibration;
  s.dir = source;
  s.metrics = ParseJson(metrics_json, source + " metrics.json");
  RequireObject(s.metrics, source + " metrics.json");
  s.calibration = ParseYaml(calibration_yaml, source + " calibration.yaml");
  return s;
}

}  // namespace idcal

// File helpers of the commands that write one output file. Internal to the command line.
#ifndef IDCAL_SRC_CLI_OUTPUT_FILES_H_
#define IDCAL_SRC_CLI_OUTPUT_FILES_H_

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "idcal/core/error.h"

namespace idcal {
namespace cli {

// A number as CSV and terminal output print it (%.10g).
inline std::string FormatNumber(double v) {
  char b[40];
  std::snprintf(b, sizeof(b), "%.10g", v);
  return b;
}

// "q1" .. "qn".
inline std::vector<std::string> JointColumns(int n) {
  std::vector<std::string> names;
  for (int j = 1; j <= n; ++j) names.push_back("q" + std::to_string(j));
  return names;
}

// Writes `content` to path.part, then renames it to `path`: the file appears complete or not at all.
inline void WriteTextFile(const std::string& path, const std::string& content) {
  const std::string part = path + ".part";
  {
    std::ofstream out(part);
    out << content;
    if (!out) throw std::runtime_error("cannot write " + part);
  }
  if (std::rename(part.c_str(), path.c_str()) != 0) throw std::runtime_error("cannot write " + path);
}

// Refuses to replace an existing output file unless forced.
inline void CheckOutputFile(const std::string& path, bool force) {
  std::ifstream existing(path);
  if (existing && !force) throw InputError(path + ": output file exists (use --force to replace it)");
}

}  // namespace cli
}  // namespace idcal

#endif  // IDCAL_SRC_CLI_OUTPUT_FILES_H_

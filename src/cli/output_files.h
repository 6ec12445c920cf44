// File helpers of the commands that write one output file. Internal to the command line.
#ifndef IDCAL_SRC_CLI_OUTPUT_FILES_H_
#define IDCAL_SRC_CLI_OUTPUT_FILES_H_

#include <cstdio>
#include <string>
#include <vector>

#include "idcal/core/error.h"
#include "idcal/core/run_directory.h"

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

}  // namespace cli
}  // namespace idcal

#endif  // IDCAL_SRC_CLI_OUTPUT_FILES_H_

#include "idcal/data/numeric_table.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "idcal/core/error.h"

namespace idcal {
namespace {

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("idcal_numeric_" + std::to_string(::getpid()) + "_" + name))
                               .string();
  std::ofstream(path) << text;
  return path;
}

TEST(NumericColumns, FindsColumnsByNameInAnyOrder) {
  const std::string path = Write("ok.csv", "z,id,x,y,extra\r\n3,7,1,2,a\n\n6,9,4,5,b\n");
  const NumericColumns t = ReadNumericColumns(path, {"x", "y", "z"});
  ASSERT_EQ(t.values.rows(), 2);
  EXPECT_EQ(t.ids, (std::vector<long long>{7, 9}));
  EXPECT_DOUBLE_EQ(t.values(0, 0), 1.0);
  EXPECT_DOUBLE_EQ(t.values(1, 2), 6.0);
  const NumericColumns no_id = ReadNumericColumns(Write("noid.csv", "x\n1\n2\n"), {"x"});
  EXPECT_EQ(no_id.ids, (std::vector<long long>{1, 2}));
  std::filesystem::remove(path);
}

TEST(NumericColumns, ErrorsNameFileLineAndColumn) {
  const auto expect_error = [](const std::string& text, bool exact, int line,
                               const std::string& field) {
    const std::string path = Write("bad.csv", text);
    try {
      ReadNumericColumns(path, {"x", "y"}, exact);
      FAIL() << text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), path);
      EXPECT_EQ(e.line(), line) << e.what();
      EXPECT_EQ(e.field(), field) << e.what();
    }
    std::filesystem::remove(path);
  };
  expect_error("x\n1\n", false, 1, "y");              // missing column
  expect_error("x,y\n1,abc\n", false, 2, "y");        // not a number
  expect_error("x,y\n1,inf\n", false, 2, "y");        // not finite
  expect_error("x,y\n1,2,3\n", false, 2, "");         // field count
  expect_error("x,y\n", false, 0, "");                // no data rows
  expect_error("", false, 0, "");                     // empty file
  expect_error("y,x\n1,2\n", true, 1, "");            // exact header required
  EXPECT_THROW(ReadNumericColumns("/nonexistent/x.csv", {"x"}), InputError);
}

}  // namespace
}  // namespace idcal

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
  // Ids as the pose loader reads them: integers, each once.
  expect_error("id,x,y\n1,1,2\n2,1,2\n1,1,2\n", false, 4, "id");  // duplicate id
  expect_error("id,x,y\n1.5,1,2\n", false, 2, "id");              // not an integer
  expect_error("id,x,y\n,1,2\n", false, 2, "id");                 // empty
  expect_error("id,x,y\n99999999999999999999,1,2\n", false, 2, "id");  // out of range
  expect_error("x,y,x\n1,2,3\n", false, 1, "x");                  // a column named twice
  const std::string dir = std::filesystem::temp_directory_path().string();
  EXPECT_THROW(ReadNumericColumns(dir, {"x"}), InputError);          // a directory
}

TEST(NumericColumns, ReadsWhatThePoseLoaderReads) {
  // A byte order mark, spaces around fields, blank and whitespace-only lines, CRLF.
  const std::string path =
      Write("loose.csv", "\xEF\xBB\xBFid , x,y\r\n\r\n 4 , 1.5 ,2\n   \n\t5,3,\t4\r\n\n");
  const NumericColumns t = ReadNumericColumns(path, {"x", "y"});
  ASSERT_EQ(t.values.rows(), 2);
  EXPECT_EQ(t.ids, (std::vector<long long>{4, 5}));
  EXPECT_EQ(t.lines, (std::vector<int>{3, 5}));
  EXPECT_DOUBLE_EQ(t.values(0, 0), 1.5);
  EXPECT_DOUBLE_EQ(t.values(1, 1), 4.0);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace idcal

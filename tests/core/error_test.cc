#include "idcal/core/error.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace idcal {
namespace {

TEST(InputErrorTest, FullLocationFormatsFileLineAndField) {
  const InputError error("poses.csv", 12, "q3", "not a number: 'abc'");
  EXPECT_STREQ(error.what(), "poses.csv:12: field 'q3': not a number: 'abc'");
  EXPECT_EQ(error.file(), "poses.csv");
  EXPECT_EQ(error.line(), 12);
  EXPECT_EQ(error.field(), "q3");
  EXPECT_EQ(error.message(), "not a number: 'abc'");
}

TEST(InputErrorTest, LineZeroIsOmitted) {
  const InputError error("poses.csv", 0, "id", "missing");
  EXPECT_STREQ(error.what(), "poses.csv: field 'id': missing");
  EXPECT_EQ(error.line(), 0);
}

TEST(InputErrorTest, EmptyFieldIsOmitted) {
  const InputError error("poses.csv", 3, "", "expected 4 fields, got 3");
  EXPECT_STREQ(error.what(), "poses.csv:3: expected 4 fields, got 3");
  EXPECT_EQ(error.field(), "");
}

TEST(InputErrorTest, FileOnly) {
  EXPECT_STREQ(InputError("missing.csv", 0, "", "cannot open file").what(),
               "missing.csv: cannot open file");
}

TEST(InputErrorTest, MessageOnlyConstructorHasNoLocation) {
  const InputError error("--train-size must be positive");
  EXPECT_STREQ(error.what(), "--train-size must be positive");
  EXPECT_EQ(error.file(), "");
  EXPECT_EQ(error.line(), 0);
  EXPECT_EQ(error.field(), "");
  EXPECT_EQ(error.message(), "--train-size must be positive");
}

TEST(InputErrorTest, MessagesShowControlBytesAndShortenHugeParts) {
  const InputError nul("c.yaml", 2, "calibration.model",
                       std::string("unknown value 'dh\0zz' (valid: dh)", 33));
  EXPECT_STREQ(nul.what(), "c.yaml:2: field 'calibration.model': unknown value 'dh\\x00zz' (valid: dh)");
  EXPECT_EQ(nul.message().size(), 33u);  // the message itself is kept as given
  const InputError huge("c.yaml", 2, "", "unknown value '" + std::string(10 << 20, 'd') + "'");
  const std::string what = huge.what();
  EXPECT_LT(what.size(), 1200u);
  EXPECT_NE(what.find("bytes left out"), std::string::npos);
  EXPECT_EQ(what.substr(what.size() - 3), "dd'");
}

TEST(InputErrorTest, CaughtAsRuntimeError) {
  try {
    throw InputError("a.json", 2, "model", "unknown model 'xyz'");
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "a.json:2: field 'model': unknown model 'xyz'");
    return;
  }
  FAIL() << "InputError was not caught as std::runtime_error";
}

}  // namespace
}  // namespace idcal

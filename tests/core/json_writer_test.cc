#include "idcal/core/json_writer.h"

#include "idcal/core/json_reader.h"

#include <gtest/gtest.h>

#include <cstddef>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace idcal {
namespace {

TEST(JsonValueTest, Scalars) {
  EXPECT_EQ(JsonValue().Dump(), "null");
  EXPECT_EQ(JsonValue(nullptr).Dump(), "null");
  EXPECT_EQ(JsonValue(true).Dump(), "true");
  EXPECT_EQ(JsonValue(false).Dump(), "false");
  EXPECT_EQ(JsonValue(42).Dump(), "42");
  EXPECT_EQ(JsonValue(-7LL).Dump(), "-7");
  EXPECT_EQ(JsonValue(9007199254740993LL).Dump(),
            "9007199254740993");  // not representable as double
  EXPECT_EQ(JsonValue(std::size_t{5}).Dump(), "5");
  EXPECT_EQ(JsonValue("text").Dump(), "\"text\"");
  EXPECT_EQ(JsonValue(std::string("s")).Dump(), "\"s\"");
}

TEST(JsonValueTest, IntegerAndNumberTypes) {
  EXPECT_EQ(JsonValue(3).type(), JsonValue::Type::kInteger);
  EXPECT_EQ(JsonValue(3.0).type(), JsonValue::Type::kNumber);
  EXPECT_EQ(JsonValue(2.5f).type(), JsonValue::Type::kNumber);
  EXPECT_EQ(JsonValue(true).type(), JsonValue::Type::kBool);
  EXPECT_EQ(JsonValue("x").type(), JsonValue::Type::kString);
  EXPECT_EQ(JsonValue(18446744073709551615ULL).type(), JsonValue::Type::kNumber);
}

TEST(JsonValueTest, DoublesUseShortestRoundTrip) {
  EXPECT_EQ(JsonValue(0.1).Dump(), "0.1");
  EXPECT_EQ(JsonValue(1.5).Dump(), "1.5");
  EXPECT_EQ(JsonValue(3.0).Dump(), "3");
  EXPECT_EQ(JsonValue(-0.25).Dump(), "-0.25");
  EXPECT_EQ(JsonValue(1e-300).Dump(), "1e-300");
  EXPECT_EQ(JsonValue(0.1 + 0.2).Dump(), "0.30000000000000004");  // needs 17 digits
  EXPECT_EQ(JsonValue(1.0 / 3.0).Dump(), "0.3333333333333333");   // 16 digits suffice
  EXPECT_EQ(JsonValue(3.141592653589793).Dump(), "3.141592653589793");
}

TEST(JsonValueTest, DoublesRoundTripExactly) {
  for (double v : {0.1, 1.0 / 3.0, 2.0 / 3.0, 6.02214076e23, -1.7976931348623157e308,
                   4.9406564584124654e-324, 123456.789012345678}) {
    EXPECT_EQ(std::strtod(JsonValue(v).Dump().c_str(), nullptr), v) << JsonValue(v).Dump();
  }
}

TEST(JsonValueTest, NonFiniteDoublesBecomeNull) {
  EXPECT_EQ(JsonValue(std::numeric_limits<double>::quiet_NaN()).Dump(), "null");
  EXPECT_EQ(JsonValue(std::numeric_limits<double>::infinity()).Dump(), "null");
  EXPECT_EQ(JsonValue(-std::numeric_limits<double>::infinity()).Dump(), "null");
}

TEST(JsonValueTest, StringEscaping) {
  EXPECT_EQ(JsonValue("a\"b\\c").Dump(), R"("a\"b\\c")");
  EXPECT_EQ(JsonValue("\n\r\t\b\f").Dump(), R"("\n\r\t\b\f")");
  EXPECT_EQ(JsonValue(std::string("\x01\x1f", 2)).Dump(), R"("\u0001\u001f")");
  EXPECT_EQ(JsonValue(std::string("a\0b", 3)).Dump(), R"("a\u0000b")");
  EXPECT_EQ(JsonValue("±2π").Dump(), "\"±2π\"");  // UTF-8 passes through
  EXPECT_EQ(JsonValue("/").Dump(), "\"/\"");
}

TEST(JsonValueTest, EmptyContainers) {
  EXPECT_EQ(JsonValue::Object().Dump(), "{}");
  EXPECT_EQ(JsonValue::Array().Dump(), "[]");
  EXPECT_EQ(JsonValue::Array().Dump(0), "[]");
}

TEST(JsonValueTest, PrettyPrintedNesting) {
  JsonValue inner = JsonValue::Array();
  inner.Push(1).Push(2.5).Push("x");
  JsonValue root = JsonValue::Object();
  root.Set("name", "ur10").Set("values", inner).Set("empty", JsonValue::Object()).Set("ok", true);
  EXPECT_EQ(root.Dump(),
            "{\n"
            "  \"name\": \"ur10\",\n"
            "  \"values\": [\n"
            "    1,\n"
            "    2.5,\n"
            "    \"x\"\n"
            "  ],\n"
            "  \"empty\": {},\n"
            "  \"ok\": true\n"
            "}");
  EXPECT_EQ(root.Dump(4).substr(0, 7), "{\n    \"");
  EXPECT_EQ(root.Dump(0), R"({"name":"ur10","values":[1,2.5,"x"],"empty":{},"ok":true})");
}

TEST(JsonValueTest, KeysKeepInsertionOrderAndSetReplacesInPlace) {
  JsonValue object = JsonValue::Object();
  object.Set("zeta", 1).Set("alpha", 2).Set("mid", 3);
  object.Set("zeta", "replaced");
  ASSERT_EQ(object.Size(), 3u);
  EXPECT_EQ(object.Keys(), (std::vector<std::string>{"zeta", "alpha", "mid"}));
  EXPECT_EQ(object.Dump(0), R"({"zeta":"replaced","alpha":2,"mid":3})");
}

TEST(JsonValueTest, FindAndAccessors) {
  JsonValue object = JsonValue::Object();
  object.Set("n", 60).Set("rms", 0.75).Set("label", "test").Set("flag", false);
  object.Set("list", JsonValue::NumberArray({1.0, 2.0}));
  ASSERT_NE(object.Find("n"), nullptr);
  EXPECT_EQ(object.Find("n")->AsInteger(), 60);
  EXPECT_EQ(object.Find("n")->AsNumber(), 60.0);
  EXPECT_EQ(object.Find("rms")->AsNumber(), 0.75);
  EXPECT_EQ(object.Find("label")->AsString(), "test");
  EXPECT_FALSE(object.Find("flag")->AsBool());
  EXPECT_EQ(object.Find("list")->Size(), 2u);
  EXPECT_EQ(object.Find("list")->At(1).AsNumber(), 2.0);
  EXPECT_EQ(object.Find("missing"), nullptr);
  EXPECT_EQ(JsonValue(1).Find("n"), nullptr);
}

TEST(JsonValueTest, TypeMismatchesThrow) {
  JsonValue number(1.5);
  EXPECT_THROW(number.Set("k", 1), std::logic_error);
  EXPECT_THROW(number.Push(1), std::logic_error);
  EXPECT_THROW(number.AsString(), std::logic_error);
  EXPECT_THROW(number.AsInteger(), std::logic_error);
  EXPECT_THROW(JsonValue("s").AsNumber(), std::logic_error);
  EXPECT_THROW(JsonValue(1).AsBool(), std::logic_error);
  EXPECT_THROW(JsonValue::Array().At(0), std::out_of_range);
}

// One value tree: a JsonValue is the ConfigNode it writes, so what the JSON reader reads back
// from Dump() has the same values and kinds, and the tree writes as YAML too.
TEST(JsonValueTest, IsTheConfigNodeItWrites) {
  JsonValue object = JsonValue::Object();
  object.Set("n", 60).Set("rms", 0.75).Set("whole", 3.0).Set("label", "true");
  object.Set("list", JsonValue::NumberArray({1.0, 2.5})).Set("none", nullptr).Set("ok", false);
  const ConfigNode& tree = object;
  const ConfigNode back = ParseJson(object.Dump(), "test.json");
  for (const char* key : {"n", "rms", "label", "ok"}) {
    ASSERT_NE(back.Find(key), nullptr) << key;
    EXPECT_EQ(back.Find(key)->Classify(), tree.Find(key)->Classify()) << key;
  }
  EXPECT_EQ(back.Find("n")->AsInteger(), 60);
  EXPECT_EQ(back.Find("rms")->AsNumber(), 0.75);
  EXPECT_EQ(back.Find("whole")->AsNumber(), 3.0);  // written "3": a number either way
  EXPECT_EQ(tree.Find("whole")->Classify(), ScalarClass::kDouble);
  EXPECT_EQ(back.Find("label")->AsString(), "true");  // a string, not a bool
  EXPECT_TRUE(back.Find("none")->IsNull());
  EXPECT_EQ(back.Find("list")->Size(), 2u);
  EXPECT_EQ(back.Find("list")->At(1).AsNumber(), 2.5);
  EXPECT_NE(ToYamlText(tree).find("label: \"true\""), std::string::npos) << ToYamlText(tree);
  // Non-finite numbers are kept in the tree and written as null.
  JsonValue nan(std::numeric_limits<double>::quiet_NaN());
  EXPECT_TRUE(std::isnan(nan.AsNumber()));
  EXPECT_EQ(nan.Dump(), "null");
}

}  // namespace
}  // namespace idcal

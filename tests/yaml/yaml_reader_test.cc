#include "idcal/yaml/yaml_reader.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "idcal/core/error.h"

namespace idcal {
namespace {

void ExpectYamlError(const std::string& text, int line, const std::string& fragment,
                     const YamlLimits& limits = {}) {
  try {
    ParseYaml(text, "t.yaml", limits);
    ADD_FAILURE() << "accepted: " << text;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "t.yaml");
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(e.message().find(fragment), std::string::npos) << e.what();
  }
}

TEST(YamlReader, KeepsLinesQuotesAndNulls) {
  const ConfigNode root = ParseYaml("a: 1\nb: '2'\nc:\nd: [x, \"y\"]\ne:\n  f: ~\n", "t.yaml");
  ASSERT_TRUE(root.IsMap());
  EXPECT_EQ(root.Find("a")->Classify(), ScalarClass::kInt);
  EXPECT_EQ(root.Find("b")->Classify(), ScalarClass::kString);  // quoted
  EXPECT_TRUE(root.Find("c")->IsNull());
  EXPECT_EQ(root.Find("c")->line, 3);  // an empty value is located at its key
  EXPECT_EQ(root.Find("d")->items()[1].Classify(), ScalarClass::kString);
  EXPECT_EQ(root.Find("d")->line, 4);
  EXPECT_EQ(root.Find("e")->Find("f")->line, 6);
  EXPECT_EQ(root.entries()[4].line, 5);
  EXPECT_TRUE(ParseYaml("", "t.yaml").IsNull());
}

TEST(YamlReader, ExpandsSmallAliases) {
  const ConfigNode root =
      ParseYaml("learners:\n  - &g {name: gbdt}\nablation:\n  learners: [[*g]]\n", "t.yaml");
  EXPECT_EQ(root.Find("ablation")->Find("learners")->items()[0].items()[0].Find("name")->text(),
            "gbdt");
}

TEST(YamlReader, RefusesDocumentsThatExpandTooFar) {
  // "Billion laughs": each level doubles the expanded size.
  std::string text = "a0: &a0 [x, x]\n";
  for (int i = 1; i <= 30; ++i) {
    text += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [*a" + std::to_string(i - 1) +
            ", *a" + std::to_string(i - 1) + "]\n";
  }
  text += "ablation: {diffusion.samples: *a30}\n";
  try {
    ParseYaml(text, "t.yaml");
    FAIL() << "accepted a billion laughs";
  } catch (const InputError& e) {
    EXPECT_NE(e.message().find("alias expansion"), std::string::npos) << e.what();
    EXPECT_EQ(e.field().rfind("a", 0), 0u) << e.what();  // the key path where it stopped
    EXPECT_NE(e.field().find("]["), std::string::npos) << e.what();
  }
  // A long list names its key.
  std::string long_list = "experiment: x\nablation:\n  diffusion.samples: [";
  for (int i = 0; i < 20001; ++i) long_list += (i == 0 ? "" : ",") + std::to_string(i % 60 + 5);
  long_list += "]\n";
  try {
    ParseYaml(long_list, "t.yaml");
    FAIL() << "accepted 20001 values";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "ablation.diffusion.samples") << e.what();
    EXPECT_EQ(e.line(), 3) << e.what();
    EXPECT_NE(e.message().find("a list of 20001 entries (limit 20000)"), std::string::npos);
  }
  YamlLimits small;
  small.max_list_items = 3;
  ExpectYamlError("x: [1, 2, 3, 4]\n", 1, "a list of 4 entries (limit 3)", small);
  small = YamlLimits();
  small.max_depth = 3;
  ExpectYamlError("a: [[[[1]]]]\n", 1, "nesting deeper than 3", small);
}

TEST(YamlReader, ATagWithoutAValueIsNull) {
  const ConfigNode root = ParseYaml("a: [42, !55, 65]\nb: !t\nc: !!str\n", "t.yaml");
  EXPECT_TRUE(root.Find("a")->items()[1].IsNull());
  EXPECT_TRUE(root.Find("b")->IsNull());
  EXPECT_FALSE(root.Find("c")->IsNull());  // an explicit string stays the empty string
  EXPECT_EQ(root.Find("c")->text(), "");
}

TEST(YamlReader, SyntaxErrorsDuplicateAndComplexKeys) {
  ExpectYamlError("a: [1, 2\nb: 3\n", 2, "YAML syntax error");
  ExpectYamlError("a: 1\na: 2\n", 2, "key given twice");
  try {
    ParseYaml("data:\n  train: x.csv\n  train: y.csv\n", "t.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "data.train") << e.what();
  }
  ExpectYamlError("? [1, 2]\n: 3\n", 1, "a key must be a name");
}

TEST(YamlReader, TextStartingWithByteOrderMarkBytesReadsBackAsWritten) {
  // Found by fuzz_yaml: a first key starting with the bytes FE FF was written plain, and the
  // document then read as UTF-16. Quoted, the bytes come back as they were.
  for (const std::string& start : {std::string("\xfe\xff"), std::string("\xff\xfe"),
                                  std::string("\xef\xbb\xbf")}) {
    ConfigNode root = ConfigNode::Map();
    root.Set(start + "key", ConfigNode::String(start + "value"));
    const std::string text = ToYamlText(root, 0);
    EXPECT_EQ(text.front(), '"') << text;
    const ConfigNode again = ParseYaml(text, "t.yaml");
    ASSERT_TRUE(again.IsMap()) << text;
    ASSERT_EQ(again.entries().size(), 1u);
    EXPECT_EQ(again.entries()[0].key, start + "key");
    EXPECT_EQ(again.entries()[0].value.text(), start + "value");
  }
}

TEST(YamlReader, TextStartingWithDocumentEndMarkerReadsBackAsWritten) {
  // Found by fuzz_yaml: " ..." reads as the plain scalar "...", which ToYamlText wrote plain; at
  // the start of a line "..." ends the document, so the text read back as null. Scalars and keys
  // starting with "..." are quoted now.
  const ConfigNode scalar = ParseYaml(" ...", "t.yaml");
  ASSERT_TRUE(scalar.IsScalar());
  ASSERT_EQ(scalar.text(), "...");
  ConfigNode map = ConfigNode::Map();
  map.Set("... x", ConfigNode::Scalar("..."));
  ConfigNode list = ConfigNode::List();
  list.Push(ConfigNode::Scalar("... y"));
  map.Set("list", list);
  for (int depth : {0, 1, 3}) {
    const ConfigNode again = ParseYaml(ToYamlText(scalar, depth), "t.yaml");
    ASSERT_TRUE(again.IsScalar()) << ToYamlText(scalar, depth);
    EXPECT_EQ(again.text(), "...");
    const std::string text = ToYamlText(map, depth);
    const ConfigNode back = ParseYaml(text, "t.yaml");
    ASSERT_TRUE(back.IsMap()) << text;
    ASSERT_NE(back.Find("... x"), nullptr) << text;
    EXPECT_EQ(back.Find("... x")->text(), "...") << text;
    ASSERT_NE(back.Find("list"), nullptr) << text;
    ASSERT_EQ(back.Find("list")->items().size(), 1u) << text;
    EXPECT_EQ(back.Find("list")->items()[0].text(), "... y") << text;
  }
}

TEST(YamlReader, QuestionMarksInsideFlowCollectionsReadBackAsWritten) {
  // Found by fuzz_urdf: a URDF joint named "j?2" made a robot file ParseRobotYaml refused
  // ("{name: j?2, ...}": yaml-cpp's syntax error). Such scalars are quoted now.
  ConfigNode entry = ConfigNode::Map();
  entry.Set("name", ConfigNode::String("j?2"));
  entry.Set("k?", ConfigNode::String("a ? b"));
  ConfigNode list = ConfigNode::List();
  list.Push(entry);
  ConfigNode root = ConfigNode::Map();
  root.Set("joints", list);
  for (int depth : {0, 1, 3}) {
    const std::string text = ToYamlText(root, depth);
    const ConfigNode again = ParseYaml(text, "t.yaml");
    const ConfigNode& e = again.Find("joints")->items().at(0);
    EXPECT_EQ(e.Find("name")->text(), "j?2") << text;
    EXPECT_EQ(e.Find("k?")->text(), "a ? b") << text;
  }
}

TEST(YamlReader, DirectoriesAndMissingFilesAreInputErrors) {
  EXPECT_THROW(ReadYamlFile(std::filesystem::temp_directory_path().string()), InputError);
  EXPECT_THROW(ReadYamlFile("/nonexistent/x.yaml"), InputError);
}

}  // namespace
}  // namespace idcal

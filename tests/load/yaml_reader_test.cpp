// The YAML text check before any tree is built, and the hash index of a mapping's keys.
#include <string>

#include <gtest/gtest.h>

#include "load/scene_error.hpp"
#include "load/yaml_reader.hpp"
#include "test_support.hpp"

namespace tubeswarm {
namespace {

// The location and message check_yaml_text gives for `text`, or "" if it accepts it.
std::string yaml_refusal(const std::string& text) {
  try {
    check_yaml_text(text, "f.yaml");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

TEST(CheckYamlText, AcceptsAnOrdinaryScene) {
  EXPECT_EQ(yaml_refusal(test::read_file(test::source_path("scenes/paper_narrow.yaml"))), "");
  EXPECT_EQ(yaml_refusal("a: 1\n...\n# a comment after the end\n"), "");
  EXPECT_EQ(yaml_refusal("name: \"caf\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x90\x9D\"\n"), "") << "two-, three- and four-byte UTF-8";
}

TEST(CheckYamlText, NamesTheFirstByteThatIsNotUtf8) {
  EXPECT_EQ(yaml_refusal("a: 1\nname: \"caf\xE9\"\n"),
            "f.yaml:2:11: not valid UTF-8 text (the byte 0xE9 begins no UTF-8 character): a scene is a UTF-8 YAML file");
  EXPECT_NE(yaml_refusal("a: \xC0\xAF\n").find("f.yaml:1:4: not valid UTF-8"), std::string::npos) << "an overlong '/'";
  EXPECT_NE(yaml_refusal("a: \xED\xA0\x80\n").find("f.yaml:1:4: not valid UTF-8"), std::string::npos) << "a surrogate";
  EXPECT_NE(yaml_refusal("a: \xF4\x90\x80\x80\n").find("f.yaml:1:4"), std::string::npos) << "above U+10FFFF";
  EXPECT_NE(yaml_refusal("a: \"\x01\"\n").find("f.yaml:1:5: not YAML text (control characters"), std::string::npos);
}

TEST(CheckYamlText, RefusesASecondDocumentAndTextAfterTheEnd) {
  EXPECT_EQ(yaml_refusal("a: 1\n---\nb: 2\n"), "f.yaml:2:1: a second YAML document starts here: a scene file holds one "
                                          "(remove the text after '---' or '...')");
  EXPECT_EQ(yaml_refusal("a: 1\n...\nb: 2\n"), "f.yaml:3:1: text after the end of the YAML document: a scene file holds one document");
}

TEST(CheckYamlText, BoundsNestingAtItsLimit) {
  auto nested = [](int depth) { return "a: " + std::string(depth - 1, '[') + std::string(depth - 1, ']') + "\n"; };
  EXPECT_EQ(yaml_refusal(nested(kMaxYamlDepth)), "") << "the root mapping and 63 lists: 64 levels";
  EXPECT_EQ(yaml_refusal(nested(kMaxYamlDepth + 1)), "f.yaml:1:67: lists and mappings nest deeper than 64 levels here");
  EXPECT_NE(yaml_refusal("a: " + std::string(100000, '[')).find("nest deeper than 64"), std::string::npos);
}

TEST(CheckYamlText, CountsNodesWithAliasesExpanded) {
  std::string list = "a: [";
  for (long k = 0; k < kMaxYamlNodes; ++k) list += "1,";
  list += "1]\n";
  EXPECT_NE(yaml_refusal(list).find("more than 500000 YAML values by here"), std::string::npos);
  // Ten aliases of a ten-item list, five times over: a5 repeats 10^6 values, in a few hundred bytes.
  std::string bomb = "a0: &a0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n";
  for (int k = 1; k <= 6; ++k) {
    bomb += "a" + std::to_string(k) + ": &a" + std::to_string(k) + " [";
    for (int j = 0; j < 10; ++j) bomb += (j ? ", *a" : "*a") + std::to_string(k - 1);
    bomb += "]\n";
  }
  EXPECT_NE(yaml_refusal(bomb).find("f.yaml:6:"), std::string::npos) << yaml_refusal(bomb);
  EXPECT_EQ(yaml_refusal(bomb.substr(0, bomb.find("a5:"))), "") << "up to a4, 1.2e5 values with aliases expanded, are fine";
}

TEST(CheckYamlText, LeavesSyntaxErrorsToTheParser) {
  EXPECT_EQ(yaml_refusal("a: [1, 2\n"), "") << "yaml-cpp words it with its position";
}

TEST(Utf8, ValidityAndPrintableForm) {
  EXPECT_TRUE(is_utf8("plain ascii"));
  EXPECT_TRUE(is_utf8("\xC3\xA9"));
  EXPECT_FALSE(is_utf8("\xC3"));
  EXPECT_FALSE(is_utf8("\xFF"));
  EXPECT_EQ(printable("n\xFF" "ame"), "n\\xFFame");
  EXPECT_EQ(printable("caf\xC3\xA9"), "caf\xC3\xA9");
}

TEST(YamlMap, TwoHundredThousandKeysAreRefusedAtTheDuplicate) {
  // Linear: the duplicate check is a hash lookup (tools/benchmarks/load_bench.sh times 64 MB files).
  std::string yaml = test::straight_tube_yaml(20, 3, "    - positions: [[2, 0]]\n");
  for (int k = 0; k < 200000; ++k) yaml += "k" + std::to_string(k) + ": 1\n";
  yaml += "k17: 2\n";
  try {
    test::scene_from(yaml);
    FAIL() << "accepted";
  } catch (const SceneError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("duplicate field 'k17' (first given on line"), std::string::npos) << what.substr(0, 200);
  }
}

}  // namespace
}  // namespace tubeswarm

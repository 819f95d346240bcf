// Reading YAML values with their positions, so that every error names file:line:col, the field and what
// was expected. The scene and sweep-spec loaders are its only users; nothing else in tubeswarm knows YAML
// (docs/architecture.md: load/).
#pragma once

#include <optional>
#include <set>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "base/geometry.hpp"
#include "load/scene_error.hpp"
#include "load/scene_override.hpp"

namespace tubeswarm {

// Where values come from: the file, and the --set overrides that replaced parts of it.
struct YamlSource {
  std::string file;
  std::vector<std::pair<std::string, std::string>> overrides;  // field path, what the command line said
};

class YamlValue {
 public:
  YamlValue(YAML::Node node, std::string path, const YamlSource* source, YAML::Mark mark);

  const YAML::Node& node() const { return node_; }
  const std::string& path() const { return path_; }
  // "file:line:col" (1-based), or "command line (--set ...)" for an overridden value.
  std::string location(int column_offset = 0) const;
  [[noreturn]] void fail(const std::string& message, int column_offset = 0) const;

  bool is_map() const { return node_.IsMap(); }
  bool is_sequence() const { return node_.IsSequence(); }
  bool is_scalar() const { return node_.IsScalar(); }
  // The raw text of a scalar, for messages.
  std::string shown() const;

  double number() const;                      // any finite number
  double positive() const;                    // > 0
  double at_least(double lo) const;           // >= lo
  long integer(long lo, long hi) const;       // whole number in [lo, hi]
  bool boolean() const;
  std::string text() const;                   // a string scalar
  std::string choice(const std::vector<std::string>& allowed) const;
  Vec2 vec2() const;                          // [x, y]
  std::vector<YamlValue> items(size_t min_count = 0) const;  // a sequence

  YamlValue child(const YAML::Node& node, const std::string& path_suffix) const;

 private:
  YAML::Node node_;
  std::string path_;
  const YamlSource* source_;
  YAML::Mark mark_;      // its own position, or its parent's
  bool marked_ = false;  // the node is in the file (a node --set made has no position)
};

// A mapping whose keys are taken one by one; finish() rejects the rest as unknown (with did-you-mean).
class YamlMap {
 public:
  explicit YamlMap(const YamlValue& value);

  const YamlValue& value() const { return value_; }
  bool has(const std::string& key) const;
  // The keys as written, in order: for mappings whose keys are data (a sweep's field paths).
  std::vector<std::string> keys() const;
  std::optional<YamlValue> get(const std::string& key);
  YamlValue require(const std::string& key, const std::string& expected);
  double number(const std::string& key, double fallback);
  double positive(const std::string& key, double fallback);
  // Exactly one of the keys must be present; returns it (used for tagged pieces).
  std::string one_of(const std::vector<std::string>& keys, const std::string& what);
  void finish() const;
  // Fails on a key that is none of `known` (with did-you-mean), before any field is read.
  void reject_unknown(const std::vector<std::string>& known) const;

 private:
  [[noreturn]] void fail_unknown(const std::string& key, const YAML::Node& node,
                                 const std::vector<std::string>& known) const;

  YamlValue value_;
  std::vector<std::pair<std::string, YAML::Node>> keys_;  // as written, with their key nodes
  std::vector<YAML::Node> values_;                        // the value of each of keys_
  std::unordered_map<std::string, size_t> index_;         // name -> its entry in keys_
  std::set<std::string> used_;                            // keys read
  mutable std::set<std::string> queried_;                 // keys asked for: the known fields
};

// Limits of the YAML text itself, checked by one streaming pass (libyaml's event parser) before any tree is
// built: yaml-cpp takes about 6 us and 0.5 KB per node, and its recursion follows the nesting.
inline constexpr long kMaxYamlNodes = 500'000;  // values, lists and mappings, aliases counted as what they repeat
inline constexpr int kMaxYamlDepth = 64;        // lists and mappings inside each other

// Refuses, with file:line:col, text that is not valid UTF-8, holds more than one YAML document, nests
// deeper than kMaxYamlDepth or has more than kMaxYamlNodes nodes (with aliases expanded); a syntax error
// is left to the full parse, which words it. `file` names the text in messages.
void check_yaml_text(const std::string& text, const std::string& file);

// Whether `text` is valid UTF-8 (file names and command-line text are checked before they reach outputs).
bool is_utf8(const std::string& text);
// `text` with each byte that is not valid UTF-8, and each control character, shown as \xNN, for messages.
std::string printable(const std::string& text);

// Replaces the field at `path` (dot-separated, list indices as numbers) with the YAML `value`.
void apply_override(YAML::Node root, const Override& given, YamlSource& source);

// The closest of the candidates to `word`, if it is close enough to be a likely typo.
std::optional<std::string> did_you_mean(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace tubeswarm

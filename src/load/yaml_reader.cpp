#include "load/yaml_reader.hpp"

#include "load/expression.hpp"

#include <algorithm>
#include <charconv>
#include <cctype>
#include <cmath>
#include <cerrno>
#include <cstdio>
#include <sstream>
#include <unordered_map>

#include <iconv.h>
#include <yaml.h>

namespace tubeswarm {

namespace {

std::string field_path_of(const std::string& dotted) {
  // "robots.placement.0.grid" -> "robots.placement[0].grid"
  std::string out;
  std::stringstream in(dotted);
  std::string part;
  while (std::getline(in, part, '.')) {
    const bool index = !part.empty() && std::all_of(part.begin(), part.end(), ::isdigit);
    if (index) out += "[" + part + "]";
    else out += (out.empty() ? "" : ".") + part;
  }
  return out;
}

bool within(const std::string& path, const std::string& prefix) {
  return path == prefix ||
         (path.size() > prefix.size() && path.compare(0, prefix.size(), prefix) == 0 &&
          (path[prefix.size()] == '.' || path[prefix.size()] == '['));
}

std::string in_single_quotes(const std::string& s) { return "'" + s + "'"; }

}  // namespace

YamlValue::YamlValue(YAML::Node node, std::string path, const YamlSource* source, YAML::Mark mark)
    : node_(std::move(node)), path_(std::move(path)), source_(source), mark_(mark) {
  marked_ = node_.IsDefined() && node_.Mark().line >= 0;
  if (marked_) mark_ = node_.Mark();
}

std::string YamlValue::location(int column_offset) const {
  for (const auto& [prefix, text] : source_->overrides)
    if (within(path_, prefix)) return "command line (" + text + ")";
  // A node the file never had (a key --set added on the way to its field) is the command line's too.
  if (!marked_)
    for (const auto& [prefix, text] : source_->overrides)
      if (within(prefix, path_)) return "command line (" + text + ")";
  return source_->file + ":" + std::to_string(mark_.line + 1) + ":" +
         std::to_string(mark_.column + 1 + column_offset);
}

void YamlValue::fail(const std::string& message, int column_offset) const {
  throw SceneError(location(column_offset), path_, message);
}

std::string YamlValue::shown() const {
  if (node_.IsScalar()) return in_single_quotes(node_.Scalar());
  if (node_.IsMap()) return "a mapping";
  if (node_.IsSequence()) return "a list";
  return "nothing";
}

double YamlValue::number() const {
  if (!node_.IsScalar() || node_.Tag() == "!")
    fail("expected a number, got " + (node_.Tag() == "!" ? "the quoted string " : std::string()) + shown());
  std::string s = node_.Scalar();
  if (!s.empty() && s[0] == '+') s.erase(0, 1);
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  const std::string lower = [&] {
    std::string t = s;
    std::transform(t.begin(), t.end(), t.begin(), ::tolower);
    return t;
  }();
  if (lower.find("nan") != std::string::npos || lower.find("inf") != std::string::npos)
    fail("expected a finite number, got " + shown());
  if (s.empty()) fail("expected a number, got " + shown());
  if (ec != std::errc() || end != s.data() + s.size()) {
    // Not a number as written: a constant expression (2*pi, 1/3, sqrt(2)), evaluated once here.
    try {
      v = constant_expression(s);
    } catch (const ExpressionError& e) {
      const bool word = std::all_of(s.begin(), s.end(), [](char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; });
      if (word) fail("expected a number (or a constant expression such as 2*pi), got " + shown());
      fail("expected a number or a constant expression such as 2*pi (docs/scene-format.md, Expressions), got " +
           shown() + ": " + e.what(), std::clamp(e.position, 0, static_cast<int>(s.size())));
    }
  }
  if (!std::isfinite(v)) fail("expected a finite number, got " + shown());
  return v;
}

double YamlValue::positive() const {
  const double v = number();
  if (!(v > 0.0)) fail("expected a positive number, got " + shown());
  return v;
}

double YamlValue::at_least(double lo) const {
  const double v = number();
  if (v < lo) {
    std::ostringstream s;
    s << "expected a number >= " << lo << ", got " << shown();
    fail(s.str());
  }
  return v;
}

long YamlValue::integer(long lo, long hi) const {
  const double v = number();
  if (v != std::floor(v)) fail("expected a whole number, got " + shown());
  if (v < static_cast<double>(lo) || v > static_cast<double>(hi))
    fail("expected a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) + ", got " + shown());
  return static_cast<long>(v);
}

bool YamlValue::boolean() const {
  if (node_.IsScalar()) {
    const std::string& s = node_.Scalar();
    if (s == "true" || s == "yes" || s == "on") return true;
    if (s == "false" || s == "no" || s == "off") return false;
  }
  fail("expected true or false, got " + shown());
}

std::string YamlValue::text() const {
  if (!node_.IsScalar()) fail("expected a string, got " + shown());
  return node_.Scalar();
}

std::string YamlValue::choice(const std::vector<std::string>& allowed) const {
  const std::string s = text();
  if (std::find(allowed.begin(), allowed.end(), s) != allowed.end()) return s;
  std::string list;
  for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
  std::string hint;
  if (auto near = did_you_mean(s, allowed)) hint = " (did you mean " + in_single_quotes(*near) + "?)";
  fail("expected one of " + list + ", got " + shown() + hint);
}

Vec2 YamlValue::vec2() const {
  if (!node_.IsSequence() || node_.size() != 2) fail("expected a point [x, y], got " + shown());
  const std::vector<YamlValue> xy = items();
  return {xy[0].number(), xy[1].number()};
}

std::vector<YamlValue> YamlValue::items(size_t min_count) const {
  if (!node_.IsSequence()) fail("expected a list, got " + shown());
  if (node_.size() < min_count)
    fail("expected a list of at least " + std::to_string(min_count) + " entries, got " +
         std::to_string(node_.size()));
  std::vector<YamlValue> out;
  for (size_t k = 0; k < node_.size(); ++k) out.push_back(child(node_[k], "[" + std::to_string(k) + "]"));
  return out;
}

YamlValue YamlValue::child(const YAML::Node& node, const std::string& path_suffix) const {
  std::string p = path_;
  if (!path_suffix.empty() && path_suffix[0] != '[' && !p.empty()) p += ".";
  return YamlValue(node, p + path_suffix, source_, mark_);
}

YamlMap::YamlMap(const YamlValue& value) : value_(value) {
  if (!value.is_map()) value.fail("expected a mapping of fields, got " + value.shown());
  for (auto it = value.node().begin(); it != value.node().end(); ++it) {
    const YAML::Node key = it->first;  // a copy: the iterator yields temporaries
    if (!key.IsScalar()) value_.child(key, "").fail("expected a field name, got " + value_.child(key, "").shown());
    const std::string name = key.Scalar();
    // A hash index: the check stays linear in the number of keys (a file may hold millions).
    const auto [seen, fresh] = index_.emplace(name, keys_.size());
    if (!fresh)
      value_.child(key, name).fail("duplicate field " + in_single_quotes(name) + " (first given on line " +
                                   std::to_string(keys_[seen->second].second.Mark().line + 1) + ")");
    keys_.emplace_back(name, key);
    values_.push_back(it->second);
  }
}

bool YamlMap::has(const std::string& key) const {
  queried_.insert(key);
  return index_.count(key) != 0;
}

std::vector<std::string> YamlMap::keys() const {
  std::vector<std::string> names;
  for (const auto& [name, node] : keys_) names.push_back(name);
  return names;
}

std::optional<YamlValue> YamlMap::get(const std::string& key) {
  if (!has(key)) return std::nullopt;
  used_.insert(key);
  return value_.child(values_[index_.at(key)], key);
}

YamlValue YamlMap::require(const std::string& key, const std::string& expected) {
  if (auto v = get(key)) return *v;
  // A field given under a misspelt name is an unknown field, not a missing one: say so where it is.
  for (const auto& [name, node] : keys_)
    if (!queried_.count(name) && did_you_mean(name, {key}))
      value_.child(node, name).fail("unknown field " + in_single_quotes(name) + " (did you mean " + in_single_quotes(key) + "?)");
  value_.fail("missing field " + in_single_quotes(key) + " (" + expected + ")");
}

double YamlMap::number(const std::string& key, double fallback) {
  const auto v = get(key);
  return v ? v->number() : fallback;
}

double YamlMap::positive(const std::string& key, double fallback) {
  const auto v = get(key);
  return v ? v->positive() : fallback;
}

std::string YamlMap::one_of(const std::vector<std::string>& keys, const std::string& what) {
  std::vector<std::string> present;
  for (const std::string& k : keys)
    if (has(k)) present.push_back(k);
  std::string list;
  for (const std::string& k : keys) list += (list.empty() ? "" : ", ") + k;
  if (present.size() != 1) {
    if (present.empty() && keys_.size() == 1) {
      std::string hint;
      if (auto near = did_you_mean(keys_[0].first, keys)) hint = " (did you mean " + in_single_quotes(*near) + "?)";
      value_.fail("unknown " + what + " " + in_single_quotes(keys_[0].first) + hint + "; expected one of " + list);
    }
    value_.fail("expected exactly one " + what + " (one of " + list + ")");
  }
  return present[0];
}

void YamlMap::fail_unknown(const std::string& key, const YAML::Node& node,
                           const std::vector<std::string>& known) const {
  std::string hint;
  if (auto near = did_you_mean(key, known)) hint = " (did you mean " + in_single_quotes(*near) + "?)";
  std::string list;
  for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
  value_.child(node, key).fail("unknown field " + in_single_quotes(key) + hint + "; the fields here are " + list);
}

void YamlMap::finish() const {
  const std::vector<std::string> known(queried_.begin(), queried_.end());
  for (const auto& [key, node] : keys_)
    if (!used_.count(key)) fail_unknown(key, node, known);
}

void YamlMap::reject_unknown(const std::vector<std::string>& known) const {
  for (const std::string& k : known) queried_.insert(k);
  for (const auto& [key, node] : keys_)
    if (std::find(known.begin(), known.end(), key) == known.end()) fail_unknown(key, node, known);
}

std::optional<std::string> did_you_mean(const std::string& word, const std::vector<std::string>& candidates) {
  std::optional<std::string> best;
  size_t best_d = std::max<size_t>(2, word.size() / 3) + 1;
  for (const std::string& c : candidates) {
    std::vector<size_t> row(c.size() + 1);
    for (size_t j = 0; j <= c.size(); ++j) row[j] = j;
    for (size_t i = 1; i <= word.size(); ++i) {
      size_t diag = row[0];
      row[0] = i;
      for (size_t j = 1; j <= c.size(); ++j) {
        const size_t up = row[j];
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (word[i - 1] == c[j - 1] ? 0 : 1)});
        diag = up;
      }
    }
    if (row[c.size()] < best_d) {
      best_d = row[c.size()];
      best = c;
    }
  }
  return best;
}

namespace {

// The offset of the first byte of `text` that begins no valid UTF-8 character, or npos: glibc's iconv,
// UTF-8 to UTF-8, stops there (it refuses overlong forms, surrogates and code points above U+10FFFF).
size_t first_invalid_utf8(const std::string& text) {
  const iconv_t cd = ::iconv_open("UTF-8", "UTF-8");
  if (cd == reinterpret_cast<iconv_t>(-1)) throw std::runtime_error("iconv cannot convert UTF-8");
  char* in = const_cast<char*>(text.data());
  size_t left = text.size();
  size_t bad = std::string::npos;
  while (left > 0) {
    char out[4096];
    char* o = out;
    size_t room = sizeof out;
    if (::iconv(cd, &in, &left, &o, &room) == static_cast<size_t>(-1) && errno != E2BIG) {
      bad = static_cast<size_t>(in - text.data());  // EILSEQ, or EINVAL: a sequence cut off at the end
      break;
    }
  }
  ::iconv_close(cd);
  return bad;
}

}  // namespace

bool is_utf8(const std::string& text) { return first_invalid_utf8(text) == std::string::npos; }

std::string printable(const std::string& text) {
  // Control characters too: a newline in a quoted name would end the message's one line (or forge another).
  auto escaped = [](const std::string& valid) {
    std::string out;
    for (char c : valid) {
      if (!std::iscntrl(static_cast<unsigned char>(c))) {
        out += c;
        continue;
      }
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02X", static_cast<unsigned char>(c));
      out += hex;
    }
    return out;
  };
  std::string out;
  for (size_t k = 0; k < text.size();) {
    const size_t bad = first_invalid_utf8(text.substr(k));
    if (bad == std::string::npos) return out + escaped(text.substr(k));
    out += escaped(text.substr(k, bad));
    char hex[8];
    std::snprintf(hex, sizeof hex, "\\x%02X", static_cast<unsigned char>(text[k + bad]));
    out += hex;
    k += bad + 1;
  }
  return out;
}

// Longer than most: one switch over libyaml's event stream, a case per kind of event.
void check_yaml_text(const std::string& text, const std::string& file) {
  yaml_parser_t parser;
  if (!yaml_parser_initialize(&parser)) throw std::bad_alloc();
  yaml_parser_set_input_string(&parser, reinterpret_cast<const unsigned char*>(text.data()), text.size());
  yaml_parser_set_encoding(&parser, YAML_UTF8_ENCODING);
  auto at = [&](const yaml_mark_t& m) {
    return file + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
  };
  auto mark_of = [&](size_t offset) {  // line and column (in characters) of a byte offset
    yaml_mark_t m{};
    for (size_t k = 0; k < offset && k < text.size(); ++k)
      if (text[k] == '\n') ++m.line, m.column = 0;
      else if ((static_cast<unsigned char>(text[k]) & 0xC0u) != 0x80u) ++m.column;
    return m;
  };
  if (const size_t bad = first_invalid_utf8(text); bad != std::string::npos) {
    char byte[8];
    std::snprintf(byte, sizeof byte, "0x%02X", static_cast<unsigned char>(text[bad]));
    yaml_parser_delete(&parser);
    throw SceneError(at(mark_of(bad)), "", std::string("not valid UTF-8 text (the byte ") + byte +
                                               " begins no UTF-8 character): a scene is a UTF-8 YAML file");
  }
  std::string where, problem;
  long nodes = 0;
  int documents = 0;
  bool ended = false;  // the first document has ended
  std::vector<std::pair<std::string, long>> open;  // the anchor of each open collection, nodes before it
  std::unordered_map<std::string, long> anchored;  // anchor -> nodes of what it names
  auto node = [&](const yaml_mark_t& m, long count) {
    nodes += count;
    if (nodes > kMaxYamlNodes && problem.empty()) {
      where = at(m);
      problem = "more than " + std::to_string(kMaxYamlNodes) +
                " YAML values by here (aliases counted as what they repeat): a scene is far smaller";
    }
  };
  auto name = [](const yaml_char_t* anchor) { return anchor ? std::string(reinterpret_cast<const char*>(anchor)) : ""; };
  while (problem.empty()) {
    yaml_event_t event;
    if (!yaml_parser_parse(&parser, &event)) {
      const std::string why = parser.problem ? parser.problem : "unreadable";
      if (parser.error == YAML_READER_ERROR) {  // characters YAML forbids: libyaml gives an offset, not a mark
        where = at(mark_of(parser.problem_offset));
        problem = "not YAML text (" + why + "): a scene is a UTF-8 YAML file";
      } else if (ended) {
        where = at(parser.problem_mark);
        problem = "text after the end of the YAML document: a scene file holds one document";
      }
      break;  // other syntax errors: yaml-cpp's parse words them with their position
    }
    const yaml_mark_t mark = event.start_mark;
    switch (event.type) {
      case YAML_DOCUMENT_START_EVENT:
        if (++documents > 1) {
          where = at(mark);
          problem = "a second YAML document starts here: a scene file holds one (remove the text after '---' or '...')";
        }
        break;
      case YAML_DOCUMENT_END_EVENT:
        ended = true;
        break;
      case YAML_SCALAR_EVENT:
        node(mark, 1);
        if (event.data.scalar.anchor) anchored[name(event.data.scalar.anchor)] = 1;
        break;
      case YAML_ALIAS_EVENT: {
        const auto it = anchored.find(name(event.data.alias.anchor));
        node(mark, it == anchored.end() ? 1 : it->second);
        break;
      }
      case YAML_SEQUENCE_START_EVENT:
      case YAML_MAPPING_START_EVENT: {
        const yaml_char_t* anchor = event.type == YAML_SEQUENCE_START_EVENT ? event.data.sequence_start.anchor
                                                                            : event.data.mapping_start.anchor;
        open.emplace_back(name(anchor), nodes);
        node(mark, 1);
        if (static_cast<int>(open.size()) > kMaxYamlDepth && problem.empty()) {
          where = at(mark);
          problem = "lists and mappings nest deeper than " + std::to_string(kMaxYamlDepth) + " levels here";
        }
        break;
      }
      case YAML_SEQUENCE_END_EVENT:
      case YAML_MAPPING_END_EVENT:
        if (!open.empty()) {
          if (!open.back().first.empty()) anchored[open.back().first] = nodes - open.back().second;
          open.pop_back();
        }
        break;
      default:
        break;
    }
    const bool end = event.type == YAML_STREAM_END_EVENT;
    yaml_event_delete(&event);
    if (end) break;
  }
  yaml_parser_delete(&parser);
  if (!problem.empty()) throw SceneError(where, "", problem);
}

void apply_override(YAML::Node root, const Override& given, YamlSource& source) {
  const std::string& assignment = given.assignment;
  const std::string shown = printable(given.named_as.empty() ? "--set " + assignment : given.named_as);
  if (!is_utf8(assignment) || !is_utf8(given.named_as))
    throw SceneError("command line (" + shown + ")", "", "not valid UTF-8 text");
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw SceneError("command line (" + shown + ")", "",
                     "expected --set path.to.field=value, such as --set controller.k1=2");
  const std::string dotted = assignment.substr(0, eq), text = assignment.substr(eq + 1);
  std::vector<std::string> parts;
  std::stringstream in(dotted);
  for (std::string part; std::getline(in, part, '.');) parts.push_back(part);
  const std::string where = "command line (" + shown + ")";
  YAML::Node value;
  try {
    check_yaml_text(text, "value");
  } catch (const SceneError& e) {  // "value:1:COL: what": the column within the value, then what
    throw SceneError(where, field_path_of(dotted), "the value, at " + e.location().substr(6) + ": " +
                                                       std::string(e.what()).substr(e.location().size() + 2));
  }
  try {
    value = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw SceneError(where, field_path_of(dotted), "the value is not valid YAML: " + e.msg);
  }
  YAML::Node node;
  node.reset(root);
  for (size_t k = 0; k < parts.size(); ++k) {
    const std::string& part = parts[k];
    if (part.empty()) throw SceneError(where, field_path_of(dotted), "empty field name in the path");
    const bool last = k + 1 == parts.size();
    YAML::Node next;
    if (node.IsSequence()) {
      if (!std::all_of(part.begin(), part.end(), ::isdigit))
        throw SceneError(where, field_path_of(dotted), in_single_quotes(part) + " indexes a list: expected a number");
      size_t index = 0;  // from_chars: a 30-digit index is past the end, not an internal "stoul" error
      const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), index);
      if (ec != std::errc() || end != part.data() + part.size() || index >= node.size())
        throw SceneError(where, field_path_of(dotted),
                         "index " + part + " is past the end of a list of " + std::to_string(node.size()));
      if (last) {
        node[index] = value;
        break;
      }
      next.reset(node[index]);
    } else {
      if (node.IsScalar())
        throw SceneError(where, field_path_of(dotted), in_single_quotes(part) + " is inside a value that is not a mapping");
      if (last) {
        node[part] = value;
        break;
      }
      if (!node[part].IsDefined() || node[part].IsNull()) node[part] = YAML::Node(YAML::NodeType::Map);
      next.reset(node[part]);
    }
    node.reset(next);
  }
  source.overrides.emplace_back(field_path_of(dotted), shown);
}

}  // namespace tubeswarm

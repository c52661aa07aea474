#include "etde/io/yaml_param_reader.h"

#include <cmath>
#include <string>

#include "etde/io/errors.h"
#include "etde/params.h"
#include "number_text.h"

namespace etde::io {

namespace {

std::string Quoted(std::string_view s) {
  return detail::Cat("'", s, "'");
}

std::string DescribeNode(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Null:
      return "nothing";
    case YAML::NodeType::Scalar:
      return Quoted(node.Scalar());
    case YAML::NodeType::Undefined:
      break;
  }
  return "nothing";
}

std::string Range(double min, double max, std::string_view unit) {
  std::string text =
      detail::Cat("(allowed: ", detail::FormatNumber(min), "..", detail::FormatNumber(max));
  if (!unit.empty()) text += detail::Cat(" ", unit);
  return text + ")";
}

std::string JoinNames(std::span<const std::string_view> names) {
  std::string text;
  for (std::string_view name : names) {
    if (!text.empty()) text += ", ";
    text += name;
  }
  return text;
}

}  // namespace

void ThrowConfigError(const std::string& file, const YAML::Node& at, const std::string& key,
                      const std::string& what) {
  std::string message = file;
  if (at.IsDefined() && at.Mark().line >= 0) message += ":" + std::to_string(at.Mark().line + 1);
  message += ": ";
  if (!key.empty()) message += "key " + Quoted(key) + ": ";
  message += what;
  throw ConfigError(message);
}

YamlParamReader::YamlParamReader(YAML::Node node, std::string where, std::string key_prefix,
                                 bool show_lines)
    : where_(std::move(where)), show_lines_(show_lines) {
  if (node.IsDefined() && !node.IsNull() && !node.IsMap()) {
    Fail(node, key_prefix.empty() ? std::string() : key_prefix.substr(0, key_prefix.size() - 1),
         "expected a map of keys, got " + DescribeNode(node));
  }
  levels_.push_back({node, std::move(key_prefix), {}, {}});
}

void YamlParamReader::Fail(const YAML::Node& at, std::string_view key,
                           const std::string& what) const {
  ThrowConfigError(where_, show_lines_ ? at : YAML::Node(), std::string(key), what);
}

std::string YamlParamReader::KeyPath(std::string_view key) const {
  return levels_.back().prefix + std::string(key);
}

YAML::Node YamlParamReader::Child(std::string_view key) {
  Level& level = levels_.back();
  level.known.insert(std::string(key));
  const YAML::Node& map = level.node;
  if (!map.IsDefined() || !map.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  const YAML::Node child = map[std::string(key)];
  if (child.IsDefined()) level.claimed.insert(std::string(key));
  return child;
}

YamlParamReader YamlParamReader::ElementReader(std::string_view key, std::size_t i,
                                               const YAML::Node& element) const {
  return YamlParamReader(element, where_, KeyPath(key) + "[" + std::to_string(i) + "].",
                         show_lines_);
}

std::string YamlParamReader::ScalarText(const YAML::Node& node, std::string_view key,
                                        std::string_view what) const {
  if (!node.IsScalar())
    Fail(node, KeyPath(key), "expected " + std::string(what) + ", got " + DescribeNode(node));
  return node.Scalar();
}

void YamlParamReader::BeginSection(std::string_view name) {
  const YAML::Node node = Child(name);
  if (node.IsDefined() && !node.IsNull() && !node.IsMap())
    Fail(node, KeyPath(name), "expected a section (a map of keys), got " + DescribeNode(node));
  levels_.push_back({node, KeyPath(name) + ".", {}, {}});
}

void YamlParamReader::EndSection() {
  CheckUnclaimed(levels_.back());
  levels_.pop_back();
}

void YamlParamReader::Finish() {
  while (levels_.size() > 1) EndSection();
  CheckUnclaimed(levels_.back());
}

void YamlParamReader::CheckUnclaimed(const Level& level) const {
  if (!level.node.IsDefined() || !level.node.IsMap()) return;
  std::set<std::string> seen;
  for (const auto& entry : level.node) {
    const std::string key = entry.first.Scalar();
    // yaml-cpp keeps the first of two equal keys; a second one is almost surely a mistake.
    if (!seen.insert(key).second)
      Fail(entry.first, level.prefix + key, "duplicate key (it is already set above)");
    if (level.claimed.count(key) != 0) continue;
    std::string known;
    for (const std::string& k : level.known) known += (known.empty() ? "" : ", ") + k;
    const std::string scope = level.prefix.empty()
                                  ? std::string("at the top level")
                                  : "in " + Quoted(level.prefix.substr(0, level.prefix.size() - 1));
    Fail(entry.first, level.prefix + key,
         "unknown key (known keys " + scope + ": " + (known.empty() ? "none" : known) + ")");
  }
}

void YamlParamReader::Real(std::string_view key, double& value, double min, double max,
                           std::string_view unit, std::string_view /*help*/) {
  const YAML::Node node = Child(key);
  if (!node.IsDefined()) return;
  const std::string text = ScalarText(node, key, "a number");
  const std::optional<double> parsed = detail::ParseNumber<double>(text);
  if (!parsed || !std::isfinite(*parsed))
    Fail(node, KeyPath(key), "expected a number, got " + Quoted(text));
  if (!(*parsed >= min && *parsed <= max))
    Fail(node, KeyPath(key), text + " is out of range " + Range(min, max, unit));
  value = *parsed;
}

void YamlParamReader::AngleDeg(std::string_view key, double& radians, double min_deg,
                               double max_deg, std::string_view help) {
  double degrees = RadToDeg(radians);
  const YAML::Node node = Child(key);
  if (!node.IsDefined()) return;
  Real(key, degrees, min_deg, max_deg, "deg", help);
  radians = DegToRad(degrees);
}

void YamlParamReader::Integer(std::string_view key, int& value, int min, int max,
                              std::string_view /*help*/) {
  const YAML::Node node = Child(key);
  if (!node.IsDefined()) return;
  const std::string text = ScalarText(node, key, "an integer");
  const std::optional<long long> parsed = detail::ParseNumber<long long>(text);
  if (!parsed) Fail(node, KeyPath(key), "expected an integer, got " + Quoted(text));
  if (*parsed < min || *parsed > max)
    Fail(node, KeyPath(key),
         detail::Cat(text, " is out of range (allowed: ", std::to_string(min), "..",
                     std::to_string(max), ")"));
  value = static_cast<int>(*parsed);
}

void YamlParamReader::Flag(std::string_view key, bool& value, std::string_view /*help*/) {
  const YAML::Node node = Child(key);
  if (!node.IsDefined()) return;
  const std::string text = ScalarText(node, key, "true or false");
  if (text == "true" || text == "True" || text == "TRUE") {
    value = true;
  } else if (text == "false" || text == "False" || text == "FALSE") {
    value = false;
  } else {
    Fail(node, KeyPath(key), "expected true or false, got " + Quoted(text));
  }
}

void YamlParamReader::Choice(std::string_view key, int& index,
                             std::span<const std::string_view> names, std::string_view /*help*/) {
  const YAML::Node node = Child(key);
  if (!node.IsDefined()) return;
  const std::string text = ScalarText(node, key, "one of: " + JoinNames(names));
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == text) {
      index = static_cast<int>(i);
      return;
    }
  }
  Fail(node, KeyPath(key), Quoted(text) + " is not one of: " + JoinNames(names));
}

void YamlParamReader::String(std::string_view key, std::string& value) {
  const YAML::Node node = Child(key);
  if (!node.IsDefined()) return;
  value = ScalarText(node, key, "a string");
}

}  // namespace etde::io

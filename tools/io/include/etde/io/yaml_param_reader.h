// Strict reading of YAML into any struct described by a ParamVisitor-style Visit function
// (Params here, the simulator's scenarios elsewhere). One description of each field (key, range,
// help) drives the reading, so every file gets the same checks and the same messages.
#pragma once

#include <yaml-cpp/yaml.h>

#include <set>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "etde/param_visitor.h"

namespace etde::io {

// Throws ConfigError "FILE:LINE: key 'KEY': WHAT" (LINE is 1-based and left out when `at` has
// no position, e.g. a node built in code; "key 'KEY': " is left out when `key` is empty).
[[noreturn]] void ThrowConfigError(const std::string& file, const YAML::Node& at,
                                   const std::string& key, const std::string& what);

// Reads `node` (a map) into the fields a visitor pass describes. Keys absent from the YAML keep
// the value the field already has (the struct defaults); keys present are type- and
// range-checked. Call Finish() after the pass: it rejects every key that no field claimed, in
// the root map and in every section visited.
//
// Usage, for any struct with a `void Visit(T&, ParamVisitor&)`:
//   YamlParamReader reader(YAML::LoadFile(path), path);
//   Visit(value, reader);
//   reader.Finish();
//
// Nested structs: BeginSection("name") ... EndSection() reads the sub-map `name`. Lists of
// structs (e.g. a scenario's segments) are read by constructing one reader per element with
// ElementReader(), which carries the file name and the key prefix (`segments[2].`) for messages.
class YamlParamReader : public ParamVisitor {
 public:
  // `where` names the source in messages (a file name, or "--set 'k=v'").
  // `key_prefix` is prepended to every key in messages (e.g. "segments[2].").
  YamlParamReader(YAML::Node node, std::string where, std::string key_prefix = {},
                  bool show_lines = true);

  void BeginSection(std::string_view name) override;
  void EndSection() override;
  void Real(std::string_view key, double& value, double min, double max, std::string_view unit,
            std::string_view help) override;
  void AngleDeg(std::string_view key, double& radians, double min_deg, double max_deg,
                std::string_view help) override;
  void Integer(std::string_view key, int& value, int min, int max, std::string_view help) override;
  void Flag(std::string_view key, bool& value, std::string_view help) override;
  void Choice(std::string_view key, int& index, std::span<const std::string_view> names,
              std::string_view help) override;

  // Rejects keys no field claimed. Throws ConfigError naming the first such key.
  void Finish();

  // A string field (outside ParamVisitor's vocabulary): left unchanged when absent.
  void String(std::string_view key, std::string& value);

  // For other fields outside ParamVisitor's vocabulary (lists): the child `key` of the
  // current map, marked as claimed (undefined when absent), and its full key path for messages.
  YAML::Node Child(std::string_view key);
  std::string KeyPath(std::string_view key) const;
  // A reader for one element of a sequence child (same file, prefix "key[i].").
  YamlParamReader ElementReader(std::string_view key, std::size_t i,
                                const YAML::Node& element) const;

  [[noreturn]] void Fail(const YAML::Node& at, std::string_view key, const std::string& what) const;

  const std::string& where() const { return where_; }

 private:
  struct Level {
    YAML::Node node;                // the map at this level (undefined when the section is absent)
    std::string prefix;             // "pose." for keys in section pose
    std::set<std::string> claimed;  // keys present in the map that a field has read
    std::set<std::string> known;    // every key a field asked for (for "known keys" hints)
  };

  void CheckUnclaimed(const Level& level) const;
  // The scalar text of `node`, or a ConfigError "expected WHAT, got a map/list".
  std::string ScalarText(const YAML::Node& node, std::string_view key, std::string_view what) const;

  std::string where_;
  bool show_lines_;
  std::vector<Level> levels_;  // root first; a section's unclaimed keys are checked at EndSection
};

}  // namespace etde::io

// A visitor over every tunable parameter, so one description of each parameter (key, range,
// unit, help) serves the YAML loader, `--set` overrides, documentation and tests alike.
#pragma once

#include <span>
#include <string_view>

namespace etde {

class ParamVisitor {
 public:
  virtual ~ParamVisitor() = default;

  virtual void BeginSection(std::string_view name) = 0;
  virtual void EndSection() = 0;

  // A real value in SI units (metres, seconds, hertz) within [min, max].
  virtual void Real(std::string_view key, double& value, double min, double max,
                    std::string_view unit, std::string_view help) = 0;
  // An angle held in radians but written in degrees: `key` ends in "_deg" (docs/conventions.md).
  virtual void AngleDeg(std::string_view key, double& radians, double min_deg, double max_deg,
                        std::string_view help) = 0;
  virtual void Integer(std::string_view key, int& value, int min, int max,
                       std::string_view help) = 0;
  virtual void Flag(std::string_view key, bool& value, std::string_view help) = 0;
  // One of `names`; `index` is the position of the chosen name.
  virtual void Choice(std::string_view key, int& index, std::span<const std::string_view> names,
                      std::string_view help) = 0;

  // Typed convenience for enums whose values are 0..N-1 in the order of `names`.
  template <typename Enum>
  void Enumeration(std::string_view key, Enum& value, std::span<const std::string_view> names,
                   std::string_view help) {
    int index = static_cast<int>(value);
    Choice(key, index, names, help);
    value = static_cast<Enum>(index);
  }
};

}  // namespace etde

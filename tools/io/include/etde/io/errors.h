// One exception type per boundary, so every executable maps failures to the house exit codes:
// a bad configuration or command line is the user's to fix (exit 2), a failed read or write of
// data is a runtime failure (exit 1).
#pragma once

#include <functional>
#include <stdexcept>
#include <string_view>

namespace etde::io {

// Bad configuration file, bad --set override or bad option value. Exit code 2.
class ConfigError : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A recording or other data file that is missing, unreadable, truncated or corrupt. Exit code 1.
class IoError : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

inline constexpr int kExitOk = 0;
inline constexpr int kExitRuntimeError = 1;
inline constexpr int kExitUsageError = 2;

// Runs `body` and returns its exit code; a ConfigError is printed to stderr as
// "PROGRAM: error: ..." and gives kExitUsageError, any other exception kExitRuntimeError.
int RunReportingErrors(std::string_view program, const std::function<int()>& body);

}  // namespace etde::io

#include "etde/io/errors.h"

#include <exception>
#include <iostream>
#include <string>

namespace etde::io {

int RunReportingErrors(std::string_view program, const std::function<int()>& body) {
  try {
    return body();
  } catch (const ConfigError& e) {
    std::cerr << program << ": error: " << e.what() << "\n";
    return kExitUsageError;
  } catch (const std::exception& e) {
    std::cerr << program << ": error: " << e.what() << "\n";
    return kExitRuntimeError;
  }
}

}  // namespace etde::io

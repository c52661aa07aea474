// Command-line parsing with the house exit codes (CLI11's own codes are 100+).
#pragma once

#include <optional>

namespace CLI {
class App;
}

namespace etde::io {

// Parses the command line. Returns nullopt when the program should go on, or the exit code to
// return at once: 0 after --help, kExitUsageError (2) after a usage error (message on stderr).
std::optional<int> ParseCommandLine(CLI::App& app, int argc, char** argv);

}  // namespace etde::io

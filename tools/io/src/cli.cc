#include "etde/io/cli.h"

#include <CLI/CLI.hpp>

#include "etde/io/errors.h"

namespace etde::io {

std::optional<int> ParseCommandLine(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // app.exit prints help, version or the error (with a hint to --help) and gives CLI11's code:
    // 0 for --help, else a parse failure, which is a usage error here.
    return app.exit(e) == 0 ? kExitOk : kExitUsageError;
  }
  return std::nullopt;
}

}  // namespace etde::io

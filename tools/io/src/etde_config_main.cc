// etde-config: prints the effective parameters (a config file plus --set overrides) as YAML,
// or the built-in defaults, which is how config/etde.yaml is generated:
//   etde-config --defaults > config/etde.yaml
#include <CLI/CLI.hpp>
#include <iostream>

#include "etde/io/cli.h"
#include "etde/io/config.h"
#include "etde/io/errors.h"

int main(int argc, char** argv) {
  CLI::App app{
      "Checks an etde parameter file and prints the effective parameters as YAML "
      "(every key, with its meaning, source and allowed range).",
      "etde-config"};
  const auto config = etde::io::AddConfigOptions(app);
  bool defaults = false;
  bool quiet = false;
  app.add_flag("--defaults", defaults,
               "print the built-in defaults (Table 4, §6.1) instead of loading a file");
  app.add_flag("-q,--quiet", quiet, "only check; print nothing on success");
  if (const auto exit_code = etde::io::ParseCommandLine(app, argc, argv)) return *exit_code;
  return etde::io::RunReportingErrors("etde-config", [&] {
    const etde::Params params = defaults ? etde::Params{} : config->Load();
    if (!quiet) std::cout << etde::io::DumpParams(params);
    return etde::io::kExitOk;
  });
}

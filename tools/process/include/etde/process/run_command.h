// Runs a shell command and collects its standard output (popen): the one way the tests and
// tools run a helper command and read what it prints.
#pragma once

#include <string>
#include <vector>

namespace etde::process {

struct CommandResult {
  int exit_code = -1;  // the command's exit code; 128 + N when signal N killed it; -1: not run
  std::string out;     // everything it wrote on stdout (stderr as the command redirects it)
};

// Runs `command` through /bin/sh.
CommandResult RunCommand(const std::string& command);

// `text` split at newlines (a last line without one included).
std::vector<std::string> Lines(const std::string& text);

}  // namespace etde::process

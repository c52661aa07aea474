#include "etde/io/data_dir.h"

#include <cstdlib>
#include <string>
#include <system_error>

#include "etde/io/errors.h"

#ifndef ETDE_BIN_TO_PREFIX
#error "ETDE_BIN_TO_PREFIX (the install's bin directory to its prefix, e.g. \"..\") must be defined"
#endif

namespace etde::io {

std::filesystem::path DataDir() {
  if (const char* env = std::getenv("ETDE_DATA_DIR"); env != nullptr && *env != '\0') return env;
  std::error_code ec;
  // Under qemu-user /proc/self/exe is the emulated program, as on the target.
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) {
    throw IoError("cannot locate the running executable (/proc/self/exe: " + ec.message() +
                  "), hence not its data directory; set ETDE_DATA_DIR to the install prefix "
                  "(the folder holding config/)");
  }
  return (exe.parent_path() / ETDE_BIN_TO_PREFIX).lexically_normal();
}

}  // namespace etde::io

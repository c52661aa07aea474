// Where an executable finds the project's data (config/etde.yaml, the evaluation suites in
// config/eval, the scenario files, deploy/): beside its own installed location, never through a
// source path compiled into it. The install layout (the Debian package: /opt/etde) is
//   <prefix>/bin/etde-*   <prefix>/config/...   <prefix>/deploy/...
// and the build tree has the same one (build/bin beside build/config and build/deploy, which the
// build links to the source's), so one rule serves both.
#pragma once

#include <filesystem>

namespace etde::io {

// The data prefix: $ETDE_DATA_DIR when set, else the running executable's directory
// (/proc/self/exe, symlinks resolved) followed by the build's bin-to-prefix path ("..").
std::filesystem::path DataDir();

}  // namespace etde::io

#include "etde/io/crash_safe_output.h"

#include <fstream>
#include <string>
#include <system_error>

#include "etde/io/errors.h"

namespace etde::io {

std::filesystem::path PartialPath(const std::filesystem::path& path) {
  std::filesystem::path partial = path;
  partial += ".partial";
  return partial;
}

void CommitPartial(const std::filesystem::path& path) {
  std::error_code ec;
  std::filesystem::rename(PartialPath(path), path, ec);
  if (ec) {
    throw IoError(path.string() + ": cannot rename from " + PartialPath(path).string() + ": " +
                  ec.message());
  }
}

void WriteCompleteOrAbsent(const std::filesystem::path& path, std::string_view text) {
  const std::filesystem::path partial = PartialPath(path);
  {
    std::ofstream out(partial, std::ios::binary | std::ios::trunc);
    if (!out) throw IoError(partial.string() + ": cannot create the file");
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.close();
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(partial, ec);
      throw IoError(partial.string() + ": cannot write the file (disk full?)");
    }
  }
  CommitPartial(path);
}

void WriteLineFlushed(std::ostream& out, std::string line) {
  line += '\n';
  // One sputn of the whole line: a filebuf with an empty buffer writes a line longer than its
  // buffer in one writev, a shorter one on the flush.
  out.write(line.data(), static_cast<std::streamsize>(line.size()));
  out.flush();
}

}  // namespace etde::io

// What a crash, a kill or Ctrl-C may leave of an output file (docs/conventions.md, "Output
// files"). Two kinds:
//   complete or absent: tables, plots, CSVs, PNGs, simulation.json, a recording's frames.csv.
//     The writer writes path.partial and renames it over path when the last byte is written, so
//     no reader ever opens a half-written path; one killed before the rename leaves
//     path.partial, whose name says it is incomplete.
//   line-complete: JSON Lines that stream by design (etde-offline's stdout and --preview,
//     etde-monitor's --events, --reports and --preview). Each line goes out with its newline in
//     one write and is flushed, so a killed writer leaves whole lines only; whether the run
//     finished is the reader's to tell (etde-offline: one line per frame of frames.csv).
#pragma once

#include <filesystem>
#include <ostream>
#include <string>
#include <string_view>

namespace etde::io {

// path.partial: where a file is written before it is complete.
std::filesystem::path PartialPath(const std::filesystem::path& path);

// Renames PartialPath(path) over `path` (atomic within a file system). Throws IoError.
void CommitPartial(const std::filesystem::path& path);

// Writes `text` into `path`, complete or absent. Throws IoError naming the file.
void WriteCompleteOrAbsent(const std::filesystem::path& path, std::string_view text);

// Appends `line` and a newline to a streaming output in one write, then flushes. `out` is a
// std::ofstream, or std::cout after std::ios::sync_with_stdio(false) (C stdio would split a
// long line into several writes).
void WriteLineFlushed(std::ostream& out, std::string line);

}  // namespace etde::io

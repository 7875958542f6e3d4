#pragma once
// Outputs checked before the work and written as a set.
//
// check_output_file: a command's output file (--out) is checked before any computation: not a
// folder, its folder can be created and written.
//
// A set of output files (results.json, the CSVs, report.md of a benchmark run) is bracketed by a
// marker file: begin_output_set writes DIR/.modelseg-incomplete, end_output_set removes it once
// the last file is in place. A run killed in between leaves the marker, and readers of the set
// (`modelseg compare`) refuse the folder instead of mixing files of two runs. A folder without
// the marker is complete (older runs and the committed references never have one).

#include <filesystem>

namespace modelseg {

/// The marker's file name inside an output folder.
inline constexpr const char* kIncompleteMarker = ".modelseg-incomplete";

/// InputError naming `file` if it is a folder or cannot be created (its folder is created).
void check_output_file(const std::filesystem::path& file);

/// Marks `dir`'s output set as being written (creates `dir`).
void begin_output_set(const std::filesystem::path& dir);
/// Marks `dir`'s output set as complete.
void end_output_set(const std::filesystem::path& dir);
/// InputError naming `dir` when its output set was left incomplete (see the file comment).
void require_complete_output_set(const std::filesystem::path& dir);

}  // namespace modelseg

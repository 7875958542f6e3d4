#pragma once
// File helpers. Results are written atomically: to a temporary file beside the target,
// then renamed over it, so a crash or an error never leaves a half-written result.

#include <filesystem>
#include <functional>
#include <string>

#include <nlohmann/json_fwd.hpp>

namespace modelseg {

/// Calls `write(tmp)` to write a temporary file next to `target`, then renames it to `target`.
/// If `write` throws, the temporary file is removed and the error propagates as an InputError
/// naming `target` (a library's own message kept); `target` being a folder is an InputError too.
void write_file_atomic(const std::filesystem::path& target,
                       const std::function<void(const std::filesystem::path& tmp)>& write);

/// Removes the temporaries write_file_atomic leaves when a process is killed while writing
/// (`<file>.tmp.<pid>`, the pid no longer running) in `dir` and its sub-folders; returns how
/// many. For a resumed run, so a killed run's `timings.csv.tmp.1234` does not outlive it.
int remove_stale_temporaries(const std::filesystem::path& dir);

/// Writes `text` to `target` atomically.
void write_text_atomic(const std::filesystem::path& target, const std::string& text);

/// Writes `j` (indented by 2) to `target` atomically.
void write_json_atomic(const std::filesystem::path& target, const nlohmann::json& j);

/// The check before an input file is opened: InputError naming `path` with `not_found` when it
/// does not exist, "is a directory, expected <expected>" for a folder, "is not a regular file
/// (a FIFO, socket or device), expected <expected>" for anything else that is no file (opening a
/// FIFO would block forever), and the system's reason when its status cannot be read (a symlink
/// loop: "Too many levels of symbolic links"). Symlinks to files are followed.
void require_regular_file(const std::filesystem::path& path, const std::string& not_found = "file not found",
                          const std::string& expected = "a file");

/// Reads a whole file; InputError naming the file if it is missing or unreadable.
std::string read_text_file(const std::filesystem::path& path);

/// Parses JSON text strictly: std::invalid_argument for a syntax error, a number that overflows
/// (1e999) or a key repeated within one object.
nlohmann::json parse_json_strict(const std::string& text);

/// Reads and parses a JSON file (parse_json_strict); InputError naming the file and the problem.
nlohmann::json read_json(const std::filesystem::path& path);

/// SHA-256 of a file's bytes, as lower-case hex (for cache keys and dataset checksums).
std::string sha256_file(const std::filesystem::path& path);
std::string sha256_text(const std::string& bytes);

}  // namespace modelseg

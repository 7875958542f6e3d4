#pragma once
// Metadata of a benchmark run for results.json: version and git commit, machine, date, and a
// checksum of the dataset.

#include <filesystem>
#include <string>

namespace modelseg {

/// $MODELSEG_GIT_COMMIT if set (a build from a source export), else `git rev-parse HEAD` of the
/// source tree (with "-dirty" when `git status` shows changes to tracked files), or "unknown"
/// when git or the repository is not there.
std::string git_commit(const std::filesystem::path& source_dir);

std::string hostname();
int cpu_cores();
/// The CPU's model name (/proc/cpuinfo "model name", e.g. "Intel(R) Xeon(R) CPU @ 2.20GHz"),
/// "" where the system does not say.
std::string cpu_model();

/// The current UTC time as ISO 8601, e.g. "2026-12-12T11:05:02Z".
std::string utc_now();

/// SHA-256 over the dataset's files (scenes/, groundtruth/, models/; the scene specifications
/// and any other file under them included), in sorted relative-path order: the hash of the
/// lines "<relative path> <sha256 of the file>\n". Same files, same checksum.
std::string dataset_checksum(const std::filesystem::path& root);

}  // namespace modelseg

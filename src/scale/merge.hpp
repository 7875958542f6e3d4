#pragma once
// `modelseg merge DIR... --out DIR` (docs/scale.md): combines the outputs of `bench --shard K/N` or
// `sweep --shard K/N` runs into exactly what one process would have written (timings and the
// run blocks aside). Checked before anything is written: every DIR has a finished shard's
// manifest (DIR/shard.json); all are of one kind, one N, one configuration (every setting's
// config hash) and one dataset (checksum); no shard appears twice and none is missing; --out
// is none of the inputs. Any problem: ConfigError / InputError naming the file, nothing written.

#include <filesystem>
#include <ostream>
#include <vector>

namespace modelseg {

/// Returns the exit code (0, or 1 when some records failed).
int merge_command(const std::vector<std::filesystem::path>& dirs, const std::filesystem::path& out,
                  std::ostream& summary_out, std::ostream& progress_out);

}  // namespace modelseg

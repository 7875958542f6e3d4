#pragma once
// Small pieces shared by the BOP importer and exporters: BOP's pose fields (R row-major 9
// numbers, t in millimetres) and writing a whole folder at once.

#include <filesystem>
#include <functional>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "core/pose.hpp"

namespace modelseg {

/// R of a pose as BOP's 9 row-major numbers.
nlohmann::json rotation_to_bop(const Pose& pose);
/// t of a pose in millimetres (3 numbers).
nlohmann::json translation_to_bop(const Pose& pose);

/// A pose from BOP's R (9 row-major numbers) and t (3 numbers, mm), t converted to metres.
/// InputError naming `file` and `where` unless R is a proper rotation (orthonormal within 1e-4,
/// determinant +1) and every number is finite.
Pose pose_from_bop(const nlohmann::json& R, const nlohmann::json& t, const std::filesystem::path& file,
                   const std::string& where);

/// InputError unless `out` does not exist or is an empty folder.
void check_output_folder(const std::filesystem::path& out);

/// Writes a folder at once: `write(tmp)` fills `out` + ".tmp", which then replaces `out`.
/// `out` must not exist or be an empty folder (InputError otherwise); on an exception the
/// temporary folder is removed. Returns what `write` returns.
int write_bop_folder(const std::filesystem::path& out,
                     const std::function<int(const std::filesystem::path&)>& write);

}  // namespace modelseg

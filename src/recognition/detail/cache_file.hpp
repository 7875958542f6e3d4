#pragma once
// The binary files of the on-disk caches (the model library's descriptors, model_cache.cpp; the
// point pair tables, point_pair_cache.cpp): raw little-endian values appended to a string,
// sealed by the SHA-256 (64 hex digits) of everything before it, written atomically (temp file
// + rename); read back whole and bounds-checked.

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>

namespace modelseg::detail {

template <class T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

template <class T>
void put_array(std::string& out, const T* v, std::size_t n) {
  if (n > 0) out.append(reinterpret_cast<const char*>(v), n * sizeof(T));
}

/// Reads values from `s` at `pos` on; a read past the end clears `ok` and reads nothing.
struct ByteReader {
  const std::string& s;
  std::size_t pos;
  bool ok = true;
  template <class T>
  T get() {
    T v{};
    if (ok && sizeof(T) <= s.size() - pos) {
      std::memcpy(&v, s.data() + pos, sizeof(T));
      pos += sizeof(T);
    } else {
      ok = false;
    }
    return v;
  }
  template <class T>
  bool array(T* dst, std::size_t n) {
    if (n == 0) return ok;
    if (!ok || n > (s.size() - pos) / sizeof(T)) return ok = false;
    std::memcpy(dst, s.data() + pos, n * sizeof(T));
    pos += n * sizeof(T);
    return true;
  }
};

/// `name` with every character other than a letter or digit replaced by '_' (for file names).
std::string file_safe(std::string name);

/// The whole file; nullopt when it does not exist.
std::optional<std::string> read_cache_file(const std::filesystem::path& file);

/// Whether `bytes` ends with the SHA-256 of the rest (and is long enough to).
bool sealed(const std::string& bytes);

/// Appends the SHA-256 of `bytes` and writes the file atomically; a failure is a warning on
/// stderr naming `what` (a cache is an optimisation).
void write_sealed_cache_file(const std::filesystem::path& file, std::string bytes, const std::string& what);

/// "modelseg: warning: <what> file <file> <problem>; rebuilding it" on stderr.
void warn_rebuilding(const std::string& what, const std::filesystem::path& file, const std::string& problem);

}  // namespace modelseg::detail

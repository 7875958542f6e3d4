// The binary files of the on-disk caches: see detail/cache_file.hpp.
#include "recognition/detail/cache_file.hpp"

#include <cctype>
#include <fstream>
#include <iostream>
#include <sstream>

#include "core/io.hpp"

namespace modelseg::detail {
namespace fs = std::filesystem;

namespace {
constexpr std::size_t kChecksum = 64;  // hex digits of a SHA-256
}

std::string file_safe(std::string name) {
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
}

std::optional<std::string> read_cache_file(const fs::path& file) {
  std::error_code ec;
  if (!fs::exists(file, ec)) return std::nullopt;
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

bool sealed(const std::string& bytes) {
  if (bytes.size() < kChecksum) return false;
  const std::size_t body = bytes.size() - kChecksum;
  return sha256_text(bytes.substr(0, body)) == bytes.substr(body);
}

void write_sealed_cache_file(const fs::path& file, std::string bytes, const std::string& what) {
  bytes += sha256_text(bytes);
  try {
    write_text_atomic(file, bytes);
  } catch (const std::exception& e) {
    std::cerr << "modelseg: warning: cannot write the " << what << " (" << e.what() << ")\n";
  }
}

void warn_rebuilding(const std::string& what, const fs::path& file, const std::string& problem) {
  std::cerr << "modelseg: warning: " << what << " file " << file.string() << " " << problem
            << "; rebuilding it\n";
}

}  // namespace modelseg::detail

#include "core/io.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>

#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <openssl/evp.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"

namespace modelseg {
namespace fs = std::filesystem;

void write_file_atomic(const fs::path& target, const std::function<void(const fs::path&)>& write) {
  if (fs::is_directory(target)) throw InputError(target, "is a folder; expected the name of a file to write");
  std::error_code ec;
  if (target.has_parent_path()) {
    fs::create_directories(target.parent_path(), ec);
    if (ec)
      throw InputError(target, "cannot be written: its folder cannot be created (" + ec.message() + ")");
  }
  fs::path tmp = target;
  tmp += ".tmp." + std::to_string(::getpid());
  try {
    write(tmp);
    fs::rename(tmp, target, ec);
    if (ec) throw InputError(target, "cannot be written: " + ec.message());
  } catch (const InputError&) {
    fs::remove(tmp, ec);
    throw;
  } catch (const std::exception& e) {
    // Library writers (PCL, libpng) report failures without the file name: name it here.
    fs::remove(tmp, ec);
    throw InputError(target, std::string("cannot be written: ") + e.what());
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
}

int remove_stale_temporaries(const fs::path& dir) {
  int removed = 0;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return 0;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    std::error_code st;
    if (!it->is_regular_file(st)) continue;
    const std::string name = it->path().filename().string();
    const std::size_t at = name.rfind(".tmp.");
    if (at == std::string::npos || at + 5 >= name.size()) continue;
    const std::string digits = name.substr(at + 5);
    if (digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    const long pid = std::stol(digits);
    if (pid == ::getpid() || pid <= 0 || ::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
    if (fs::remove(it->path(), st)) ++removed;
  }
  return removed;
}

void write_text_atomic(const fs::path& target, const std::string& text) {
  write_file_atomic(target, [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw InputError(target, "cannot be written (cannot create " + tmp.string() + ")");
    out << text;
    out.close();
    if (!out) throw InputError(target, "write failed");
  });
}

void write_json_atomic(const fs::path& target, const nlohmann::json& j) {
  write_text_atomic(target, j.dump(2) + "\n");
}

void require_regular_file(const fs::path& path, const std::string& not_found, const std::string& expected) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (st.type() == fs::file_type::not_found) throw InputError(path, not_found);
  if (ec) throw InputError(path, "cannot be read: " + ec.message());
  if (st.type() == fs::file_type::directory) throw InputError(path, "is a directory, expected " + expected);
  if (st.type() != fs::file_type::regular)
    throw InputError(path, "is not a regular file (a FIFO, socket or device), expected " + expected);
}

std::string read_text_file(const fs::path& path) {
  require_regular_file(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot be read");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

namespace {
struct DuplicateKey {
  std::string path;
};
}  // namespace

namespace {
/// nlohmann's message in the user's words: without its "[json.exception.parse_error.101] "
/// prefix, and out_of_range.406 ("number overflow parsing '1e999'") as "number 1e999 is out of
/// range".
std::string json_problem(std::string what) {
  if (what.rfind("[json.exception.", 0) == 0) {
    const std::size_t end = what.find("] ");
    if (end != std::string::npos) what.erase(0, end + 2);
  }
  const std::string overflow = "number overflow parsing '";
  if (what.rfind(overflow, 0) == 0) {
    std::string number = what.substr(overflow.size());
    if (!number.empty() && number.back() == '\'') number.pop_back();
    return "number " + quote_cut(number, 80) + " is out of range (beyond what a double holds)";
  }
  return what;
}
}  // namespace

nlohmann::json parse_json_strict(const std::string& text) {
  using json = nlohmann::json;
  // The parser callback sees every key as it is read; nlohmann keeps the last of duplicate keys
  // silently, so the check is done here (one set of keys per open object).
  struct Frame {
    bool object;
    std::set<std::string> keys;
    std::string key;
  };
  std::vector<Frame> stack;
  auto where = [&] {
    std::string path;
    for (const auto& f : stack) {
      if (!f.object)
        path += "[]";
      else if (!f.key.empty())
        path += (path.empty() ? "" : ".") + f.key;
    }
    return path;
  };
  const json::parser_callback_t cb = [&](int, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
        stack.push_back({true, {}, {}});
        break;
      case json::parse_event_t::array_start:
        stack.push_back({false, {}, {}});
        break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        if (!stack.empty()) stack.pop_back();
        break;
      case json::parse_event_t::key:
        if (!stack.empty()) {
          Frame& f = stack.back();
          f.key = parsed.get<std::string>();
          if (!f.keys.insert(f.key).second) throw DuplicateKey{where()};
        }
        break;
      case json::parse_event_t::value:
        break;
    }
    return true;
  };
  try {
    return json::parse(text, cb);
  } catch (const DuplicateKey& d) {
    throw std::invalid_argument("duplicate key \"" + quote_cut(d.path, 200) +
                                "\" (JSON objects must not repeat a key; which one would count is "
                                "ambiguous)");
  } catch (const json::exception& e) {
    throw std::invalid_argument(json_problem(e.what()));
  }
}

nlohmann::json read_json(const fs::path& path) {
  const std::string text = read_text_file(path);
  try {
    return parse_json_strict(text);
  } catch (const std::invalid_argument& e) {
    throw InputError(path, std::string("invalid JSON: ") + e.what());
  }
}

namespace {
std::string sha256_of(const std::function<bool(EVP_MD_CTX*)>& feed) {
  EVP_MD_CTX* ctx = EVP_MD_CTX_new();
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  const bool ok = ctx && EVP_DigestInit_ex(ctx, EVP_sha256(), nullptr) == 1 && feed(ctx) &&
                  EVP_DigestFinal_ex(ctx, digest, &len) == 1;
  EVP_MD_CTX_free(ctx);
  if (!ok) throw std::runtime_error("sha256 failed");
  std::ostringstream s;
  for (unsigned int i = 0; i < len; ++i) s << std::hex << std::setw(2) << std::setfill('0') << int(digest[i]);
  return s.str();
}
}  // namespace

std::string sha256_text(const std::string& bytes) {
  return sha256_of([&](EVP_MD_CTX* ctx) { return EVP_DigestUpdate(ctx, bytes.data(), bytes.size()) == 1; });
}

std::string sha256_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot be read");
  return sha256_of([&](EVP_MD_CTX* ctx) {
    std::vector<char> buf(1 << 16);
    while (in) {
      in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
      if (in.gcount() > 0 && EVP_DigestUpdate(ctx, buf.data(), static_cast<size_t>(in.gcount())) != 1)
        return false;
    }
    return true;
  });
}

}  // namespace modelseg

#pragma once
// Errors about the project's inputs. Every message names the file and the problem, so that
// the command-line program can print it as it is and exit non-zero.

#include <filesystem>
#include <stdexcept>
#include <string>

namespace modelseg {

/// `text` cut to at most about `max_chars` (its start and end, with the number of characters
/// left out), so an error never echoes a huge path or value whole; control characters (a NUL
/// would end the message where it is printed, a carriage return overwrite it) become '?'.
inline std::string quote_cut(const std::string& text, std::size_t max_chars = 300) {
  std::string out = text;
  if (out.size() > max_chars) {
    const std::size_t head = max_chars * 2 / 3, tail = max_chars - head;
    out = text.substr(0, head) + "...[" + std::to_string(text.size() - head - tail) + " characters cut]..." +
          text.substr(text.size() - tail);
  }
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  return out;
}

/// Bad input: a missing, unreadable, corrupt or implausible file.
struct InputError : std::runtime_error {
  InputError(const std::filesystem::path& file, const std::string& problem)
      : std::runtime_error(quote_cut(file.string()) + ": " + problem) {}
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace modelseg

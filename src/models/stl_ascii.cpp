// ASCII STL reader: see stl_ascii.hpp.
#include "models/stl_ascii.hpp"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <string_view>

#include "core/error.hpp"

namespace modelseg {

namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }

std::string read_all(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file, "cannot be read");
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// Whitespace-separated tokens with their line numbers.
class Tokens {
 public:
  Tokens(const std::filesystem::path& file, const std::string& text) : file_(file), text_(text) {}

  bool done() {
    skip();
    return pos_ >= text_.size();
  }
  /// The line of the next token (white space skipped).
  int line_ahead() {
    skip();
    return line_;
  }

  std::string_view next(const char* expected) {
    if (done()) fail("the file ends where " + std::string(expected) + " was expected");
    std::size_t end = pos_;
    while (end < text_.size() && !is_space(text_[end])) ++end;
    const std::string_view t(text_.data() + pos_, end - pos_);
    pos_ = end;
    return t;
  }

  void expect(const char* word) {
    const int at = line_ahead();
    const std::string_view t = next(word);
    if (t != word)
      fail_at(at, "\"" + quote_cut(std::string(t), 40) + "\" where \"" + word + "\" was expected");
  }

  float number(const char* what) {
    const int at = line_ahead();
    const std::string t(next(what));
    char* end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    if (end != t.c_str() + t.size() || t.empty())
      fail_at(at, "\"" + quote_cut(t, 40) + "\" where a number (" + what + ") was expected");
    if (!std::isfinite(v) || std::abs(v) > 3.0e38)
      fail_at(at, "the number " + quote_cut(t, 40) + " (" + what + ") is not finite in single precision");
    return static_cast<float>(v);
  }

  void rest_of_line() {
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  }

  [[noreturn]] void fail(const std::string& problem) const { fail_at(line_, problem); }
  [[noreturn]] void fail_at(int line, const std::string& problem) const {
    throw InputError(file_, "corrupt ASCII STL: line " + std::to_string(line) + ": " + problem);
  }

 private:
  void skip() {
    while (pos_ < text_.size() && is_space(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }

  const std::filesystem::path& file_;
  const std::string& text_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

}  // namespace

bool is_ascii_stl(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return false;
  std::string head(200, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  std::size_t i = 0;
  while (i < head.size() && is_space(head[i])) ++i;
  if (head.compare(i, 5, "solid") != 0) return false;
  const auto size = std::filesystem::file_size(file);
  if (size >= 84 && head.size() >= 84) {
    std::uint32_t facets = 0;
    for (int b = 0; b < 4; ++b) facets |= std::uint32_t(static_cast<unsigned char>(head[80 + b])) << (8 * b);
    if (84 + 50 * std::uint64_t(facets) == size) return false;  // a binary STL named "solid..."
  }
  return true;
}

std::vector<std::array<Eigen::Vector3f, 3>> read_ascii_stl(const std::filesystem::path& file) {
  const std::string text = read_all(file);
  if (text.find('\0') != std::string::npos)
    throw InputError(file,
                     "corrupt ASCII STL: holds a NUL byte (a binary STL whose header starts with "
                     "\"solid\" but whose size does not match its facet count?)");
  Tokens tokens(file, text);
  std::vector<std::array<Eigen::Vector3f, 3>> triangles;
  while (!tokens.done()) {
    tokens.expect("solid");
    tokens.rest_of_line();  // the solid's name
    for (;;) {
      const int at = tokens.line_ahead();
      const std::string_view t = tokens.next("facet or endsolid");
      if (t == "endsolid") {
        tokens.rest_of_line();
        break;
      }
      if (t != "facet")
        tokens.fail_at(
            at, "\"" + quote_cut(std::string(t), 40) + "\" where \"facet\" or \"endsolid\" was expected");
      tokens.expect("normal");
      for (const char* c : {"normal x", "normal y", "normal z"}) tokens.number(c);
      tokens.expect("outer");
      tokens.expect("loop");
      std::array<Eigen::Vector3f, 3> tri;
      for (auto& v : tri) {
        const int vertex_line = tokens.line_ahead();
        const std::string_view w = tokens.next("vertex");
        if (w != "vertex")
          tokens.fail_at(vertex_line, "the facet at line " + std::to_string(at) + " has " +
                                          std::to_string(&v - tri.data()) + " vertices, expected 3 (\"" +
                                          quote_cut(std::string(w), 40) +
                                          "\" where \"vertex\" was expected)");
        v = Eigen::Vector3f(tokens.number("vertex x"), tokens.number("vertex y"), tokens.number("vertex z"));
      }
      const int end_line = tokens.line_ahead();
      const std::string_view e = tokens.next("endloop");
      if (e == "vertex")
        tokens.fail_at(end_line, "the facet at line " + std::to_string(at) + " has more than 3 vertices");
      if (e != "endloop")
        tokens.fail_at(end_line, "\"" + quote_cut(std::string(e), 40) + "\" where \"endloop\" was expected");
      tokens.expect("endfacet");
      triangles.push_back(tri);
    }
  }
  if (triangles.empty()) throw InputError(file, "contains no triangles (an ASCII STL without facets)");
  return triangles;
}

}  // namespace modelseg

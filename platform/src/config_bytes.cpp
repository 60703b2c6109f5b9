// The byte check before toml++ (see header). A small lexer that knows only what decides where
// toml++ would look at a character as code: comments, the four string kinds, and the bracket
// stack that tells a table header from an array. Where a text is bad TOML the lexer's state may
// differ from toml++'s, but toml++ stops at its first error, so only valid prefixes matter.
#include "footfollow/platform/config_bytes.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace ff::platform {
namespace {

enum class Mode : std::uint8_t { kCode, kComment, kBasic, kLiteral, kMlBasic, kMlLiteral };

bool isBareKeyChar(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
}
bool isSpace(char c) { return c == ' ' || c == '\t'; }
// toml++'s is_value_terminator() for ASCII.
bool isValueTerminator(char c) {
  return isSpace(c) || (c >= '\n' && c <= '\r') || c == ']' || c == '}' || c == ',' || c == '#';
}

// Length of the well-formed UTF-8 sequence at s[i] (a byte >= 0x80), 0 if it is not one.
std::size_t utf8Length(std::string_view s, std::size_t i) {
  const auto b = [&](std::size_t k) { return i + k < s.size() ? static_cast<std::uint8_t>(s[i + k]) : std::uint8_t{0}; };
  const auto cont = [&](std::size_t k) { return (b(k) & 0xC0u) == 0x80u; };
  const std::uint8_t b0 = b(0);
  if (b0 >= 0xC2 && b0 <= 0xDF) return cont(1) ? 2 : 0;
  if (b0 >= 0xE0 && b0 <= 0xEF) {
    const std::uint8_t lo = b0 == 0xE0 ? 0xA0 : 0x80;  // no overlong forms
    const std::uint8_t hi = b0 == 0xED ? 0x9F : 0xBF;  // no surrogates
    return b(1) >= lo && b(1) <= hi && cont(2) ? 3 : 0;
  }
  if (b0 >= 0xF0 && b0 <= 0xF4) {
    const std::uint8_t lo = b0 == 0xF0 ? 0x90 : 0x80;  // no overlong forms
    const std::uint8_t hi = b0 == 0xF4 ? 0x8F : 0xBF;  // nothing above U+10FFFF
    return b(1) >= lo && b(1) <= hi && cont(2) && cont(3) ? 4 : 0;
  }
  return 0;
}

// Counts the run of c starting at s[i].
std::size_t runOf(std::string_view s, std::size_t i, char c) {
  std::size_t n = 0;
  while (i + n < s.size() && s[i + n] == c) ++n;
  return n;
}

class Scanner {
 public:
  explicit Scanner(std::string_view s) : s_(s) {}
  std::optional<ConfigByteError> run();

 private:
  std::optional<ConfigByteError> error(const char* problem) const { return ConfigByteError{line_, column_, problem}; }
  const char* code(char c);
  bool dateThenOneDigit() const;
  void openString(char quote);
  void newline();
  const char* tableHeader() const;
  void basic(char c);
  void mlBasic(char c);
  void closeMultiLine(char quote);
  void step(std::size_t bytes) {
    i_ += bytes;
    ++column_;
  }

  std::string_view s_;
  std::size_t i_ = 0;
  int line_ = 1, column_ = 1;
  Mode mode_ = Mode::kCode;
  std::array<char, 256> open_{};  // the open '[' and '{' of values (toml++ nests at most 256)
  int depth_ = 0;
  bool value_ = false;        // a value may come next (after '=', in an array), not a key
  bool in_token_ = false;     // inside a bare value (number, date, boolean)
  bool line_blank_ = true;    // only spaces or tabs so far on this line (code)
  bool header_line_ = false;  // this line holds a table header
  bool escaped_ = false;      // the previous character was a backslash (basic strings)
  bool trimming_ = false;     // after a line-ending backslash (multi-line basic strings)
};

std::optional<ConfigByteError> Scanner::run() {
  if (s_.starts_with("\xEF\xBB\xBF")) i_ = 3;  // a UTF-8 byte order mark: toml++ skips it
  while (i_ < s_.size()) {
    const char c = s_[i_];
    const auto u = static_cast<std::uint8_t>(c);
    if (c == '\n') {
      newline();
      continue;
    }
    if ((u < 0x20 && c != '\t' && c != '\r') || u == 0x7F) return error("control character (only tab, CR and LF are allowed)");
    if (u >= 0x80) {
      if (mode_ == Mode::kCode) return error("non-ASCII character outside a string or comment");
      const std::size_t n = utf8Length(s_, i_);
      if (n == 0) return error("invalid UTF-8");
      // toml++ 3.3.0 asks is_non_ascii_horizontal_whitespace() here, which is undefined for most characters.
      if (mode_ == Mode::kMlBasic && (escaped_ || trimming_))
        return error("non-ASCII character right after a backslash or a line-ending backslash (write it as \\uXXXX)");
      escaped_ = false;
      step(n);
      continue;
    }
    switch (mode_) {
      case Mode::kCode:
        if (const char* p = code(c)) return error(p);
        break;
      case Mode::kComment: step(1); break;
      case Mode::kBasic: basic(c); break;
      case Mode::kLiteral:
        if (c == '\'') {
          mode_ = Mode::kCode;
          line_blank_ = false;
        }
        step(1);
        break;
      case Mode::kMlBasic: mlBasic(c); break;
      case Mode::kMlLiteral:
        if (c == '\'') closeMultiLine('\'');
        else step(1);
        break;
    }
  }
  return std::nullopt;
}

// One ASCII character of code; a problem, or nullptr.
const char* Scanner::code(char c) {
  if (in_token_ && !isValueTerminator(c)) {  // quotes and brackets inside a bare value are not code
    step(1);
    return nullptr;
  }
  in_token_ = false;
  const bool array = depth_ > 0 && open_[static_cast<std::size_t>(depth_ - 1)] == '[';
  if (c == '#') {
    mode_ = Mode::kComment;
  } else if (c == '"' || c == '\'') {
    openString(c);
  } else if (c == '[' && line_blank_ && depth_ == 0 && !header_line_) {
    if (const char* p = tableHeader()) return p;
    header_line_ = true;
  } else if (header_line_) {
    // the rest of a header line: a key, then only a comment is valid
  } else if (c == '[' || c == '{') {
    if (depth_ == static_cast<int>(open_.size())) return "arrays or inline tables nested too deep";
    open_[static_cast<std::size_t>(depth_++)] = c;
    value_ = c == '[';
  } else if ((c == ']' || c == '}') && depth_ > 0) {
    // toml++ 3.3.0 ASSUMES a value where an array expects one: "[}" and "[1, }" are undefined
    // behaviour. A closing bracket of the other kind is never valid TOML: rejected.
    if (open_[static_cast<std::size_t>(depth_ - 1)] != (c == ']' ? '[' : '{')) return "mismatched bracket";
    --depth_;
    value_ = true;
  } else if (c == ',') {
    value_ = array;
  } else if (c == '=' && !value_) {
    value_ = true;
  } else if (value_ && !isValueTerminator(c)) {
    in_token_ = true;  // toml++ scans a number, date or boolean up to a value terminator
    if (dateThenOneDigit()) return "a date followed by a space and one digit";
  }
  if (!isSpace(c) && c != '\r') line_blank_ = false;
  step(1);
  return nullptr;
}

// At the start of a bare value: "1979-05-27 1" then a terminator. toml++ 3.3.0 reads a date,
// a space and a digit as the start of a date-time and then ASSUMES more characters (an
// assertion). Never valid TOML; checked as: digit after a space after digits, '-' or '_'.
bool Scanner::dateThenOneDigit() const {
  if (s_[i_] < '0' || s_[i_] > '9' || i_ < 2 || s_[i_ - 1] != ' ') return false;
  if (i_ + 1 < s_.size() && !isValueTerminator(s_[i_ + 1])) return false;
  std::size_t j = i_ - 1;
  const auto datey = [](char k) { return (k >= '0' && k <= '9') || k == '-' || k == '_'; };
  if (!datey(s_[j - 1])) return false;
  while (j > 0 && datey(s_[j - 1])) --j;
  return j == 0 || isValueTerminator(s_[j - 1]) || s_[j - 1] == '=' || s_[j - 1] == '[';
}

void Scanner::openString(char quote) {
  const bool multi = runOf(s_, i_, quote) >= 3;
  mode_ = quote == '"' ? (multi ? Mode::kMlBasic : Mode::kBasic) : (multi ? Mode::kMlLiteral : Mode::kLiteral);
  escaped_ = trimming_ = false;
  if (multi) {
    i_ += 2;
    column_ += 2;
  }
}

void Scanner::newline() {
  if (mode_ != Mode::kMlBasic && mode_ != Mode::kMlLiteral) {
    mode_ = Mode::kCode;  // a comment ends; a single-line string here is an error in toml++
    in_token_ = false;
    if (depth_ == 0) value_ = false;
  }
  if (mode_ == Mode::kMlBasic && escaped_) trimming_ = true;  // a line-ending backslash
  line_blank_ = true;
  header_line_ = false;
  escaped_ = false;
  ++line_;
  column_ = 1;
  ++i_;
}

// At a table header's '['. toml++ 3.3.0 skips "[", spaces or tabs, an optional second "[" and
// spaces or tabs, then (unless it sees "]") calls parse_key(), which ASSUMES a bare key
// character or a quote there: "[#]", "[ =]" or "[\n" are undefined behaviour. After that first
// character parse_key() reports anything else as an error, so checking it is enough.
const char* Scanner::tableHeader() const {
  std::size_t j = i_ + 1;
  while (j < s_.size() && isSpace(s_[j])) ++j;
  if (j < s_.size() && s_[j] == '[') ++j;
  while (j < s_.size() && isSpace(s_[j])) ++j;
  if (j >= s_.size()) return nullptr;  // toml++ reports the end of the file
  const char k = s_[j];
  if (isBareKeyChar(k) || k == '"' || k == '\'' || k == ']') return nullptr;
  return "a table header must start with a key (a bare key or a quoted one)";
}

void Scanner::basic(char c) {
  if (escaped_) escaped_ = false;
  else if (c == '\\') escaped_ = true;
  else if (c == '"') {
    mode_ = Mode::kCode;
    line_blank_ = false;
  }
  step(1);
}

void Scanner::mlBasic(char c) {
  const bool space = isSpace(c) || c == '\r';
  if (escaped_) {
    escaped_ = false;
    trimming_ = space;  // a line-ending backslash: toml++ then skips whitespace and newlines
    step(1);
    return;
  }
  if (!space) trimming_ = false;
  if (c == '\\') {
    escaped_ = true;
    step(1);
  } else if (c == '"') {
    closeMultiLine('"');
  } else {
    step(1);
  }
}

// At a quote in a multi-line string: 3 to 5 quotes close it (the last 3 are the delimiter),
// fewer are content. toml++ reads at most 5; a sixth is code again (and a syntax error).
void Scanner::closeMultiLine(char quote) {
  const std::size_t n = runOf(s_, i_, quote);
  if (n >= 3) {
    mode_ = Mode::kCode;
    line_blank_ = false;
  }
  const std::size_t take = n > 5 ? 5 : n;
  i_ += take;
  column_ += static_cast<int>(take);
  trimming_ = false;
}

}  // namespace

std::optional<ConfigByteError> checkConfigBytes(std::string_view toml_text) noexcept { return Scanner(toml_text).run(); }

}  // namespace ff::platform

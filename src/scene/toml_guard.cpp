#include "scene/toml_guard.h"

#include <cstdio>

namespace wingbeat::scene {
namespace {

class Cursor {
 public:
  explicit Cursor(std::string_view text) : text_(text) {
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") i_ = 3;  // a BOM, which toml++ skips
  }
  bool done() const { return i_ >= text_.size(); }
  unsigned char peek(std::size_t ahead = 0) const {
    return i_ + ahead < text_.size() ? static_cast<unsigned char>(text_[i_ + ahead]) : 0;
  }
  bool at(std::string_view s) const { return text_.substr(i_, s.size()) == s; }
  void advance() {
    const unsigned char c = peek();
    ++i_;
    if (c == '\n') {
      ++line_;
      column_ = 1;
    } else if ((c & 0xC0) != 0x80) {
      ++column_;  // continuation bytes belong to the code point before them
    }
  }
  SourcePos pos() const { return {line_, column_}; }

  // "U+0427" for the code point starting here.
  std::string code_point() const {
    const unsigned char b0 = peek();
    const int n = b0 >= 0xF0 ? 4 : b0 >= 0xE0 ? 3 : b0 >= 0xC0 ? 2 : 1;
    unsigned long cp = n == 1 ? b0 : (b0 & (0x7Fu >> n));
    for (int k = 1; k < n; ++k) cp = (cp << 6) | (peek(static_cast<std::size_t>(k)) & 0x3Fu);
    char buf[16];
    std::snprintf(buf, sizeof buf, "U+%04lX", cp);
    return buf;
  }

 private:
  std::string_view text_;
  std::size_t i_ = 0;
  std::uint32_t line_ = 1, column_ = 1;
};

bool is_space_or_break(unsigned char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n';
}

// Skips a string starting at its opening quote(s). Stops at the end of the
// line for an unterminated single-line string: toml++ will report it.
std::optional<GuardProblem> skip_string(Cursor& c) {
  const unsigned char quote = c.peek();
  const bool basic = quote == '"';
  const std::string_view triple = basic ? "\"\"\"" : "'''";
  const bool multi_line = c.at(triple);
  for (std::size_t k = 0; k < (multi_line ? 3u : 1u); ++k) c.advance();
  while (!c.done()) {
    const unsigned char ch = c.peek();
    if (!multi_line && ch == '\n') return std::nullopt;
    if (basic && ch == '\\') {
      c.advance();
      if (c.peek() >= 0x80) {
        return GuardProblem{c.pos(), "non-ASCII character " + c.code_point() +
                                         " after a backslash (not an escape sequence)"};
      }
      if (multi_line && is_space_or_break(c.peek())) {
        while (!c.done() && is_space_or_break(c.peek())) c.advance();
        if (c.peek() >= 0x80) {
          return GuardProblem{c.pos(),
                              "the first character after a line-ending backslash must "
                              "be ASCII, found " +
                                  c.code_point()};
        }
        continue;
      }
      if (!c.done()) c.advance();
      continue;
    }
    if (multi_line && c.at(triple)) {
      for (int k = 0; k < 3; ++k) c.advance();
      // Up to two more quotes belong to the string ("""a"""" ends in a quote).
      for (int k = 0; k < 2 && c.peek() == quote; ++k) c.advance();
      return std::nullopt;
    }
    if (!multi_line && ch == quote) {
      c.advance();
      return std::nullopt;
    }
    c.advance();
  }
  return std::nullopt;
}

bool is_bare_key_char(unsigned char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-';
}

// Where the scan is in TOML's grammar, just finely enough to know which quote
// opens a string. toml++ reads a bare value (number, date, bool) up to the
// next value terminator whatever it holds, so `4"é"` is one bare value to it,
// not a 4 and a string.
enum class State {
  KeyStart,    // a key segment may start: a quote opens a string
  InKey,       // after a key segment: '.', '=', or a header's ']'
  ValueStart,  // a value may start: a quote opens a string
  Bare,        // inside a bare value
  AfterValue,  // after a value: ',', ']', '}', a comment or the line's end
  Lost,        // not TOML as modelled: no quote opens a string any more
};

// The walk through the file: one method per state of the grammar, each
// deciding what one ASCII character outside a string means there.
class TomlScan {
 public:
  explicit TomlScan(std::string_view text) : c_(text) {}
  std::optional<GuardProblem> run();

 private:
  char top() const { return open_.empty() ? '\0' : open_.back(); }
  void lose(unsigned char ch);
  void after_close() {
    open_.pop_back();
    state_ = State::AfterValue;
  }
  GuardProblem non_ascii() const;
  void skip_comment();
  void line_end();
  void key_start(unsigned char ch, bool space);
  void in_key(unsigned char ch, bool space);
  void value_start(unsigned char ch, bool space);
  void after_value(unsigned char ch, bool space);

  Cursor c_;
  State state_ = State::KeyStart;
  std::string open_;  // '[' array, '{' inline table, 'h' table header, 'H' [[array of tables]]
  SourcePos lost_at_;
  unsigned char lost_char_ = 0;
};

void TomlScan::lose(unsigned char ch) {
  if (state_ == State::Lost) return;
  state_ = State::Lost;
  lost_at_ = c_.pos();
  lost_char_ = ch;
}

GuardProblem TomlScan::non_ascii() const {
  if (state_ == State::Lost) {
    // Our model stopped following the file at lost_at_, which is most likely
    // the real syntax error; report that rather than a later character.
    char shown[8];
    std::snprintf(shown, sizeof shown, lost_char_ >= 0x20 && lost_char_ < 0x7f ? "'%c'" : "0x%02x",
                  lost_char_);
    return GuardProblem{lost_at_, "unexpected character " + std::string(shown)};
  }
  return GuardProblem{c_.pos(),
                      "non-ASCII character " + c_.code_point() + " outside a string or comment"};
}

void TomlScan::skip_comment() {
  while (!c_.done() && c_.peek() != '\n') c_.advance();
}

void TomlScan::line_end() {
  if (state_ != State::Lost) {
    if (top() == '[') {
      if (state_ == State::Bare) state_ = State::AfterValue;
    } else {
      open_.clear();  // a line ends everything but an array
      state_ = State::KeyStart;
    }
  }
  c_.advance();
}

void TomlScan::key_start(unsigned char ch, bool space) {
  if (is_bare_key_char(ch)) {
    state_ = State::InKey;
  } else if (ch == '[' && open_.empty()) {
    open_ += 'h';
    if (c_.peek(1) == '[') {
      open_.back() = 'H';
      c_.advance();
    }
  } else if (ch == '}' && top() == '{') {
    after_close();
  } else if (!space) {
    lose(ch);
  }
}

void TomlScan::in_key(unsigned char ch, bool space) {
  if (ch == '"' || ch == '\'') {
    lose(ch);
  } else if (ch == '.') {
    state_ = State::KeyStart;
  } else if (ch == '=' && (top() == '\0' || top() == '{')) {
    state_ = State::ValueStart;
  } else if (ch == ']' && (top() == 'h' || top() == 'H')) {
    if (top() == 'H') {
      if (c_.peek(1) != ']') return lose(ch);
      c_.advance();
    }
    after_close();
  } else if (!space && !is_bare_key_char(ch)) {
    lose(ch);
  }
}

void TomlScan::value_start(unsigned char ch, bool space) {
  if (ch == '[') {
    open_ += '[';
  } else if (ch == '{') {
    open_ += '{';
    state_ = State::KeyStart;
  } else if (ch == ']' && top() == '[') {
    after_close();  // [] or a trailing comma
  } else if (!space) {
    state_ = State::Bare;
  }
}

// State::Bare and State::AfterValue.
void TomlScan::after_value(unsigned char ch, bool space) {
  if (space) {
    state_ = State::AfterValue;
  } else if (ch == ',' && top() == '[') {
    state_ = State::ValueStart;
  } else if (ch == ',' && top() == '{') {
    state_ = State::KeyStart;
  } else if ((ch == ']' && top() == '[') || (ch == '}' && top() == '{')) {
    after_close();
  } else if (state_ == State::AfterValue && ch >= '0' && ch <= '9') {
    state_ = State::Bare;  // the time of "1979-05-27 07:32:00"
  } else if (state_ == State::AfterValue) {
    lose(ch);
  }
  // Anything else, quotes included, is part of the bare value.
}

std::optional<GuardProblem> TomlScan::run() {
  while (!c_.done()) {
    const unsigned char ch = c_.peek();
    if (ch >= 0x80) return non_ascii();
    if (ch == '#' && state_ != State::Lost) {
      skip_comment();
      continue;
    }
    if (ch == '\n') {
      line_end();
      continue;
    }
    const bool space = ch == ' ' || ch == '\t' || ch == '\r';
    const bool quote = ch == '"' || ch == '\'';
    // Where a key or a value may start, a quote opens a string.
    if (quote && (state_ == State::KeyStart || state_ == State::ValueStart)) {
      if (auto problem = skip_string(c_)) return problem;
      state_ = state_ == State::KeyStart ? State::InKey : State::AfterValue;
      continue;
    }
    switch (state_) {
      case State::KeyStart:
        key_start(ch, space);
        break;
      case State::InKey:
        in_key(ch, space);
        break;
      case State::ValueStart:
        value_start(ch, space);
        break;
      case State::Bare:
      case State::AfterValue:
        after_value(ch, space);
        break;
      case State::Lost:
        break;
    }
    c_.advance();
  }
  return std::nullopt;
}

}  // namespace

std::optional<GuardProblem> find_unsafe_toml(std::string_view text) {
  return TomlScan(text).run();
}

}  // namespace wingbeat::scene

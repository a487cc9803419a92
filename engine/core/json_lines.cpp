#include "core/json_lines.hpp"

#include <algorithm>
#include <charconv>
#include <streambuf>
#include <system_error>
#include <utility>

#include "core/track_text.hpp"

namespace vks {

namespace {

constexpr std::size_t kKeptDepth = 3;

// What JSON allows between tokens.
bool is_json_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n';
}

}  // namespace

std::string escape_pointer_token(std::string_view key) {
  std::string out;
  for (char c : key) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

// Reads a text in memory as a stream, without copying it.
class MemoryBuffer : public std::streambuf {
 public:
  explicit MemoryBuffer(std::string_view text) {
    // Only read (nothing here writes or puts back), so the const_cast never writes.
    char* begin = const_cast<char*>(text.data());
    setg(begin, begin, begin + text.size());
  }
};

// One walk over the text, read forward once. Iterative, so that deep nesting cannot overflow
// the stack.
class JsonLines::Scanner {
 public:
  Scanner(std::streambuf& text, JsonLines& out) : text_(text), out_(out) {}

  void run() {
    if (!value("")) return;
    while (!stack_.empty()) {
      skip_space();
      if (at_end()) return;
      if (peek() == '}' || peek() == ']') {
        stack_.pop_back();
        advance();
        continue;
      }
      if (peek() == ',') {
        advance();
        skip_space();
        if (at_end()) return;
      }
      std::string child;
      if (!member(child) || !value(std::move(child))) return;
    }
  }

 private:
  using Traits = std::streambuf::traits_type;

  struct Frame {
    bool object;
    std::string pointer;  // empty below kKeptDepth, where it is not needed
    std::size_t count = 0;
  };

  bool at_end() const { return Traits::eq_int_type(text_.sgetc(), Traits::eof()); }
  char peek() const { return Traits::to_char_type(text_.sgetc()); }
  void advance() { text_.sbumpc(); }

  void skip_space() {
    for (; !at_end() && is_json_space(peek()); advance()) {
      if (peek() == '\n') ++line_;
    }
  }

  // At the opening quote; returns the raw contents (escapes as written).
  std::string skip_string() {
    advance();
    std::string contents;
    while (!at_end() && peek() != '"') {
      const char c = peek();
      contents += c;
      advance();
      if (c == '\\' && !at_end()) {
        contents += peek();
        advance();
      }
    }
    advance();
    return contents;
  }

  // Before the next member of the innermost container: reads an object's key, and sets `child`
  // to the member's pointer where it is kept. False on anything unexpected.
  bool member(std::string& child) {
    Frame& top = stack_.back();
    const bool keep = stack_.size() <= kKeptDepth;
    if (top.object) {
      if (peek() != '"') return false;
      const std::string key = skip_string();
      skip_space();
      if (at_end() || peek() != ':') return false;
      advance();
      if (keep) child = top.pointer + "/" + escape_pointer_token(key);
    } else if (keep) {
      child = top.pointer + "/" + std::to_string(top.count);
    }
    ++top.count;
    return true;
  }

  // Records where the value at `pointer` starts and steps over it (into it, for a container).
  bool value(std::string pointer) {
    skip_space();
    if (at_end()) return false;
    const std::size_t depth = stack_.size();
    if (depth <= kKeptDepth) {
      out_.values_[pointer] = line_;
    } else if (depth == kKeptDepth + 1 && !stack_.back().object) {
      out_.elements_[stack_.back().pointer].push_back(line_);
    }
    const char c = peek();
    if (c == '{' || c == '[') {
      stack_.push_back({c == '{', depth <= kKeptDepth ? std::move(pointer) : std::string()});
      advance();
    } else if (c == '"') {
      skip_string();
    } else {
      while (!at_end() && !track_text::is_space(peek()) && peek() != ',' && peek() != ']' &&
             peek() != '}') {
        advance();
      }
    }
    return true;
  }

  std::streambuf& text_;
  JsonLines& out_;
  std::vector<Frame> stack_;
  std::size_t line_ = 1;
};

JsonLines::JsonLines(std::string_view text) {
  MemoryBuffer buffer(text);
  Scanner(buffer, *this).run();
}

JsonLines::JsonLines(std::istream& in) {
  if (in.rdbuf() != nullptr) Scanner(*in.rdbuf(), *this).run();
}

std::size_t JsonLines::line(std::string pointer) const {
  while (true) {
    if (const auto it = values_.find(pointer); it != values_.end()) return it->second;
    const std::size_t slash = pointer.rfind('/');
    if (slash == std::string::npos) return 1;
    std::string parent = pointer.substr(0, slash);
    if (const auto it = elements_.find(parent); it != elements_.end()) {
      std::size_t index = 0;
      const std::string_view digits = std::string_view(pointer).substr(slash + 1);
      const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), index);
      if (ec == std::errc() && index < it->second.size()) return it->second[index];
    }
    pointer = std::move(parent);
  }
}

}  // namespace vks

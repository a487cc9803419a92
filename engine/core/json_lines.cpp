#include "core/json_lines.hpp"

#include <algorithm>
#include <charconv>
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

// One walk over the text. Iterative, so that deep nesting cannot overflow the stack.
class JsonLines::Scanner {
 public:
  Scanner(std::string_view text, JsonLines& out) : text_(text), out_(out) {}

  void run() {
    if (!value("")) return;
    while (!stack_.empty()) {
      skip_space();
      if (at_end()) return;
      if (text_[pos_] == '}' || text_[pos_] == ']') {
        stack_.pop_back();
        ++pos_;
        continue;
      }
      if (text_[pos_] == ',') {
        ++pos_;
        skip_space();
        if (at_end()) return;
      }
      std::string child;
      if (!member(child) || !value(std::move(child))) return;
    }
  }

 private:
  struct Frame {
    bool object;
    std::string pointer;  // empty below kKeptDepth, where it is not needed
    std::size_t count = 0;
  };

  bool at_end() const { return pos_ >= text_.size(); }

  void skip_space() {
    for (; !at_end() && is_json_space(text_[pos_]); ++pos_) {
      if (text_[pos_] == '\n') ++line_;
    }
  }

  // At the opening quote; returns the raw contents.
  std::string_view skip_string() {
    const std::size_t start = ++pos_;
    while (!at_end() && text_[pos_] != '"') pos_ += text_[pos_] == '\\' ? 2 : 1;
    const std::string_view contents = text_.substr(start, std::min(pos_, text_.size()) - start);
    ++pos_;
    return contents;
  }

  // Before the next member of the innermost container: reads an object's key, and sets `child`
  // to the member's pointer where it is kept. False on anything unexpected.
  bool member(std::string& child) {
    Frame& top = stack_.back();
    const bool keep = stack_.size() <= kKeptDepth;
    if (top.object) {
      if (text_[pos_] != '"') return false;
      const std::string_view key = skip_string();
      skip_space();
      if (at_end() || text_[pos_] != ':') return false;
      ++pos_;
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
    const char c = text_[pos_];
    if (c == '{' || c == '[') {
      stack_.push_back({c == '{', depth <= kKeptDepth ? std::move(pointer) : std::string()});
      ++pos_;
    } else if (c == '"') {
      skip_string();
    } else {
      while (!at_end() && !track_text::is_space(text_[pos_]) && text_[pos_] != ',' &&
             text_[pos_] != ']' && text_[pos_] != '}') {
        ++pos_;
      }
    }
    return true;
  }

  std::string_view text_;
  JsonLines& out_;
  std::vector<Frame> stack_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
};

JsonLines::JsonLines(std::string_view text) {
  Scanner(text, *this).run();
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

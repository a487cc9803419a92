#include "core/track_json_dom.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <utility>

namespace vks {

namespace {

using Json = nlohmann::json;

// Builds a DOM as nlohmann's own SAX DOM parser does: a value goes to the root, the end of the
// open array or the open object's last key (a repeated key's later value replaces the earlier).
class DomBuilder {
 public:
  explicit DomBuilder(Json& root) : root_(&root) {}

  // Adds a value where the text has it; returns where it now lives.
  Json* add(Json&& value) {
    if (stack_.empty()) {
      *root_ = std::move(value);
      return root_;
    }
    Json& top = *stack_.back();
    if (top.is_array()) {
      top.push_back(std::move(value));
      return &top.back();
    }
    *member_ = std::move(value);
    return member_;
  }
  void open(Json&& container) { stack_.push_back(add(std::move(container))); }
  void key(const std::string& key) { member_ = &(*stack_.back())[key]; }
  void close() { stack_.pop_back(); }

  std::size_t depth() const { return stack_.size(); }
  const Json& open_at(std::size_t depth) const { return *stack_[depth]; }

 private:
  Json* root_;
  std::vector<Json*> stack_;  // the open containers, outermost first
  Json* member_ = nullptr;    // the open object's last key's value
};

// nlohmann's SAX interface (json_sax): the DOM, with the curves' points read aside.
class TrackDomSax {
 public:
  using number_integer_t = Json::number_integer_t;
  using number_unsigned_t = Json::number_unsigned_t;
  using number_float_t = Json::number_float_t;
  using string_t = Json::string_t;
  using binary_t = Json::binary_t;

  TrackDomSax(TrackDom& out, std::size_t max_points)
      : out_(out), max_points_(max_points), dom_(out.root), other_(other_root_) {}

  bool null() { return scalar(Json(nullptr)); }
  bool boolean(bool value) { return scalar(Json(value)); }
  bool number_integer(number_integer_t value) {
    return number(Json(value), static_cast<double>(value));
  }
  bool number_unsigned(number_unsigned_t value) {
    return number(Json(value), static_cast<double>(value));
  }
  bool number_float(number_float_t value, const string_t& /*text*/) {
    return number(Json(value), value);
  }
  bool string(string_t& value) { return scalar(Json(std::move(value))); }
  bool binary(binary_t& value) { return scalar(Json::binary(std::move(value))); }

  bool start_object(std::size_t /*elements*/) { return open(Json::value_t::object); }
  bool start_array(std::size_t /*elements*/) { return open(Json::value_t::array); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }

  bool key(string_t& key) {
    if (mode_ == Mode::Dom) {
      key_ = key;
      dom_.key(key);
    } else if (mode_ == Mode::Other) {
      other_.key(key);
    }
    return true;
  }

  // As nlohmann's DOM parser: the parser's exception, thrown as it made it.
  template <class Exception>
  bool parse_error(std::size_t /*position*/, const std::string& /*token*/, const Exception& error) {
    throw error;
  }

 private:
  enum class Mode {
    Dom,      // outside any points array
    Points,   // directly inside one, between elements
    Element,  // inside an element, all numbers so far (numbers_ of them)
    Other,    // inside the first element that is not 3 numbers: built as a DOM in other_root_
    Skip,     // inside an element after that one, or past the limit: counted only
  };

  PointArray& points() { return out_.point_arrays.back(); }

  // The next element of the points array begins; false when it is not to be kept.
  bool keeping_next() {
    PointArray& array = points();
    if (++array.size > max_points_ && !array.front.empty()) {
      // The reader refuses the curve for its count: keep nothing more.
      array.front.clear();
      array.front.shrink_to_fit();
    }
    return array.size <= max_points_ && !array.first_other;
  }

  // Is the value about to be added a curve's "points" (the root object's "curves" array's
  // object's member)?
  bool at_points() const {
    return dom_.depth() == 3 && key_ == "points" && curves_open_ && dom_.open_at(1).is_array() &&
           dom_.open_at(2).is_object();
  }

  // The element so far (numbers_ numbers) becomes the first other one, built on as a DOM.
  void element_to_dom() {
    other_root_ = Json();
    other_ = DomBuilder(other_root_);
    other_.open(Json::array());
    for (std::size_t i = 0; i < numbers_; ++i) other_.add(std::move(numbers_as_json_[i]));
    mode_ = Mode::Other;
  }

  void other_done() {
    points().first_other = std::move(other_root_);
    mode_ = Mode::Points;
  }

  bool scalar(Json&& value) {
    switch (mode_) {
      case Mode::Dom:
        dom_.add(std::move(value));
        break;
      case Mode::Points:
        if (keeping_next()) points().first_other = std::move(value);
        break;
      case Mode::Element:
        element_to_dom();
        other_.add(std::move(value));
        break;
      case Mode::Other:
        other_.add(std::move(value));
        break;
      case Mode::Skip:
        break;
    }
    return true;
  }

  bool number(Json&& value, double number) {
    if (mode_ != Mode::Element || numbers_ == 3) return scalar(std::move(value));
    numbers_as_json_[numbers_] = std::move(value);
    numbers_as_double_[numbers_] = number;
    ++numbers_;
    return true;
  }

  bool open(Json::value_t type) {
    switch (mode_) {
      case Mode::Dom:
        if (type == Json::value_t::array && at_points()) {
          const std::uint64_t index = out_.point_arrays.size();
          out_.point_arrays.emplace_back();
          dom_.add(Json::binary({}, index));
          mode_ = Mode::Points;
        } else {
          // The key a container sits under matters only at the root ("curves").
          if (dom_.depth() == 1) curves_open_ = key_ == "curves" && dom_.open_at(0).is_object();
          dom_.open(Json(type));
        }
        break;
      case Mode::Points:
        if (!keeping_next()) {
          mode_ = Mode::Skip;
          skip_depth_ = 1;
        } else if (type == Json::value_t::array) {
          mode_ = Mode::Element;
          numbers_ = 0;
        } else {
          other_root_ = Json();
          other_ = DomBuilder(other_root_);
          other_.open(Json(type));
          mode_ = Mode::Other;
        }
        break;
      case Mode::Element:
        element_to_dom();
        other_.open(Json(type));
        break;
      case Mode::Other:
        other_.open(Json(type));
        break;
      case Mode::Skip:
        ++skip_depth_;
        break;
    }
    return true;
  }

  bool close() {
    switch (mode_) {
      case Mode::Dom:
        dom_.close();
        if (dom_.depth() == 1) curves_open_ = false;
        break;
      case Mode::Points:  // the points array ends
        mode_ = Mode::Dom;
        break;
      case Mode::Element:
        if (numbers_ == 3) {
          points().front.emplace_back(numbers_as_double_[0], numbers_as_double_[1],
                                      numbers_as_double_[2]);
          mode_ = Mode::Points;
        } else {
          element_to_dom();
          other_.close();
          other_done();
        }
        break;
      case Mode::Other:
        other_.close();
        if (other_.depth() == 0) other_done();
        break;
      case Mode::Skip:
        if (--skip_depth_ == 0) mode_ = Mode::Points;
        break;
    }
    return true;
  }

  TrackDom& out_;
  std::size_t max_points_;
  DomBuilder dom_;
  std::string key_;           // the last key read outside the points
  bool curves_open_ = false;  // the open container at depth 1 is the root's "curves"
  Mode mode_ = Mode::Dom;
  std::size_t numbers_ = 0;
  std::array<Json, 3> numbers_as_json_{};
  std::array<double, 3> numbers_as_double_{};
  Json other_root_;
  DomBuilder other_;
  std::size_t skip_depth_ = 0;
};

}  // namespace

PointArray* TrackDom::points_of(const Json& value) {
  if (!value.is_binary() || !value.get_binary().has_subtype()) return nullptr;
  const std::uint64_t index = value.get_binary().subtype();
  return index < point_arrays.size() ? &point_arrays[index] : nullptr;
}

TrackDom parse_track_dom(std::string_view text, std::size_t max_points) {
  TrackDom dom;
  TrackDomSax sax(dom, max_points);
  Json::sax_parse(text.data(), text.data() + text.size(), &sax);
  return dom;
}

TrackDom parse_track_dom(std::istream& in, std::size_t max_points) {
  TrackDom dom;
  TrackDomSax sax(dom, max_points);
  Json::sax_parse(in, &sax);
  return dom;
}

}  // namespace vks

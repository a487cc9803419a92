#include "vkspline/core/track_schema.hpp"

#include "core/track_text.hpp"

namespace vks::track_schema {

namespace {

struct NamedForm {
  std::string_view name;
  KnotForm form;
};
constexpr std::array<NamedForm, 3> kKnotForms = {{
    {"clamped", KnotForm::Clamped},
    {"uniform", KnotForm::Uniform},
    {"periodic", KnotForm::Periodic},
}};

}  // namespace

std::optional<UpAxis> parse_up(std::string_view name) {
  const std::string value = track_text::lower(name);
  if (value == up_name(UpAxis::Z)) return UpAxis::Z;
  if (value == up_name(UpAxis::Y)) return UpAxis::Y;
  return std::nullopt;
}

std::string_view up_name(UpAxis up) {
  return up == UpAxis::Y ? "y" : "z";
}

std::string degree_range() {
  return "a whole number from " + std::to_string(kMinDegree) + " to " + std::to_string(kMaxDegree);
}

std::string_view knot_form_name(KnotForm form) {
  for (const NamedForm& named : kKnotForms) {
    if (named.form == form) return named.name;
  }
  return "explicit";
}

std::optional<KnotForm> parse_knot_form(std::string_view name) {
  const std::string value = track_text::lower(name);
  for (const NamedForm& named : kKnotForms) {
    if (named.name == value) return named.form;
  }
  return std::nullopt;
}

std::string knot_form_list(std::string_view last_separator) {
  std::string list;
  for (std::size_t i = 0; i < kKnotForms.size(); ++i) {
    if (i > 0) list += i + 1 == kKnotForms.size() ? std::string(last_separator) : ", ";
    list += "\"" + std::string(kKnotForms[i].name) + "\"";
  }
  return list;
}

}  // namespace vks::track_schema

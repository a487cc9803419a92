// One visitor from several lambdas, one per alternative of a std::variant:
//   std::visit(Overloaded{[](const A& a) { ... }, [](const B& b) { ... }}, variant);
#pragma once

namespace vks {

template <typename... Lambdas>
struct Overloaded : Lambdas... {
  using Lambdas::operator()...;
};
// C++20 deduces this for an aggregate by itself; clang before 17 (Debian 12's 14, which builds
// the fuzz targets) needs the guide.
template <typename... Lambdas>
Overloaded(Lambdas...) -> Overloaded<Lambdas...>;

}  // namespace vks

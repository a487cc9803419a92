// One visitor from several lambdas, one per alternative of a std::variant:
//   std::visit(Overloaded{[](const A& a) { ... }, [](const B& b) { ... }}, variant);
#pragma once

namespace vks {

template <typename... Lambdas>
struct Overloaded : Lambdas... {
  using Lambdas::operator()...;
};

}  // namespace vks

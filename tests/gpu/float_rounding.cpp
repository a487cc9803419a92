#include "float_rounding.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vks::gpu_test {

Fl rounded_op(double v, double e, double units) {
  return {v, e + (units * kUnit + kDouble) * (std::abs(v) + e) + kFlush};
}
Fl exact(double v) {
  return {v, 0.0};
}
Fl input(double v) {
  return {v, std::abs(static_cast<double>(static_cast<float>(v)) - v)};
}
Fl operator+(Fl a, Fl b) {
  return rounded_op(a.v + b.v, a.e + b.e, 1.0);
}
Fl operator-(Fl a, Fl b) {
  return rounded_op(a.v - b.v, a.e + b.e, 1.0);
}
Fl operator*(Fl a, Fl b) {
  return rounded_op(a.v * b.v, std::abs(a.v) * b.e + std::abs(b.v) * a.e + a.e * b.e, 1.0);
}
Fl operator/(Fl a, Fl b) {
  const double q = a.v / b.v;
  if (!(std::abs(b.v) > b.e)) return {q, std::numeric_limits<double>::infinity()};
  const double e =
      (std::abs(a.v) * b.e + std::abs(b.v) * a.e) / (std::abs(b.v) * (std::abs(b.v) - b.e));
  return rounded_op(q, e, 5.0);
}
Fl scaled(Fl a, double power_of_two) {
  return {a.v * power_of_two, a.e * power_of_two + kFlush};
}
Fl fl_sqrt(Fl a) {
  const double v = std::sqrt(std::max(a.v, 0.0));
  const double hi = std::sqrt(std::max(a.v + a.e, 0.0));
  const double lo = std::sqrt(std::max(a.v - a.e, 0.0));
  return rounded_op(v, std::max(hi - v, v - lo), 10.0);
}
Fl fl_max(Fl a, Fl b) {
  return {std::max(a.v, b.v), std::max(a.e, b.e)};
}
Fl fl_min(Fl a, Fl b) {
  return {std::min(a.v, b.v), std::max(a.e, b.e)};
}
Fl fl_abs(Fl a) {
  return {std::abs(a.v), a.e};
}
Fl sum_any_order(std::initializer_list<Fl> terms) {
  double v = 0.0, e = 0.0, magnitude = 0.0;
  for (const Fl& t : terms) {
    v += t.v;
    e += t.e;
    magnitude += std::abs(t.v) + t.e;
  }
  const double n = static_cast<double>(terms.size()) - 1.0;
  return {v, e + 1.001 * n * (kUnit + kDouble) * magnitude + n * kFlush};
}
Fl length_of(const Fl3& x) {
  return fl_sqrt(sum_any_order({x[0] * x[0], x[1] * x[1], x[2] * x[2]}));
}
Fl length_of(const Fl2& x) {
  return fl_sqrt(sum_any_order({x[0] * x[0], x[1] * x[1]}));
}

}  // namespace vks::gpu_test

// Running error analysis of a float32 computation (Higham, Accuracy and Stability, 3.3): the
// test side of the ambiguity policy (docs/SUBDIVISION.md). The GPU decides in float32 what the
// CPU reference decides in double (a ceil() of a count, a split |p(u1) - p(u0)| > L); to tell
// a decision float32 could take either way, the tests run the shader's arithmetic again on
// Fl values: the exact value v (in double) of an expression and a bound e on how far the
// GPU's float32 result of the same expression can be from it.
//
// Every + - * is correctly rounded (relative error u), a division is within 2.5 ulp (5u
// relative, Vulkan's precision table) and sqrt within 1/inversesqrt's 2 + 2.5 ulp (10u).
// kDouble covers the rounding of the double computations themselves (ours and the CPU
// reference's, which differ in order), and kFlush lavapipe's flushed denormals. The shaders
// mark these expressions `precise`, so the GPU rounds each operation once, as this analysis
// assumes; a sum the compiler may associate in any order gets an order-independent bound.
#pragma once

#include <array>
#include <cstddef>
#include <initializer_list>

namespace vks::gpu_test {

constexpr double kUnit = 0x1p-24;
constexpr double kDouble = 0x1p-48;
constexpr double kFlush = 0x1p-125;

struct Fl {
  double v = 0.0;
  double e = 0.0;
};

// The result v of one operation rounded within `units` ulps, on inputs that carried e.
Fl rounded_op(double v, double e, double units);
// A value the GPU holds exactly (small integers, powers of two, exact weights).
Fl exact(double v);
// An input rounded once to float on the host.
Fl input(double v);
Fl operator+(Fl a, Fl b);
Fl operator-(Fl a, Fl b);
Fl operator*(Fl a, Fl b);
Fl operator/(Fl a, Fl b);
// Multiplication by a power of two: exact but for underflow.
Fl scaled(Fl a, double power_of_two);
Fl fl_sqrt(Fl a);
Fl fl_max(Fl a, Fl b);
Fl fl_min(Fl a, Fl b);
Fl fl_abs(Fl a);
// A sum of n terms in any association: |fl(sum) - sum| <= gamma_(n-1) sum |t_i| (Higham 4.2).
Fl sum_any_order(std::initializer_list<Fl> terms);

using Fl3 = std::array<Fl, 3>;
using Fl2 = std::array<Fl, 2>;

template <std::size_t N>
std::array<Fl, N> operator-(const std::array<Fl, N>& a, const std::array<Fl, N>& b) {
  std::array<Fl, N> out;
  for (std::size_t i = 0; i < N; ++i) out[i] = a[i] - b[i];
  return out;
}
template <std::size_t N>
std::array<Fl, N> operator+(const std::array<Fl, N>& a, const std::array<Fl, N>& b) {
  std::array<Fl, N> out;
  for (std::size_t i = 0; i < N; ++i) out[i] = a[i] + b[i];
  return out;
}
template <std::size_t N>
std::array<Fl, N> operator*(Fl s, const std::array<Fl, N>& a) {
  std::array<Fl, N> out;
  for (std::size_t i = 0; i < N; ++i) out[i] = s * a[i];
  return out;
}
template <std::size_t N>
std::array<Fl, N> scaled(const std::array<Fl, N>& a, double power_of_two) {
  std::array<Fl, N> out;
  for (std::size_t i = 0; i < N; ++i) out[i] = scaled(a[i], power_of_two);
  return out;
}
Fl length_of(const Fl3& x);
Fl length_of(const Fl2& x);

}  // namespace vks::gpu_test

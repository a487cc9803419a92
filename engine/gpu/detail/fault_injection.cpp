#include "gpu/detail/fault_injection.hpp"

#include <array>
#include <charconv>
#include <cstdlib>
#include <limits>
#include <mutex>

#include "vkspline/core/error.hpp"

namespace vks::gpu::detail {

std::atomic<bool> any_fault_armed{false};

namespace {

constexpr std::array<Fault, 3> kFaults = {Fault::Allocation, Fault::Submission, Fault::FenceWait};

struct Armed {
  bool on = false;
  FaultSpec spec;
  std::uint64_t calls = 0;
  std::string origin;
};

// Only the armed path takes the lock: a test's fault, never a production run's.
std::mutex armed_mutex;
std::array<Armed, kFaults.size()> armed;

Armed& armed_for(Fault kind) {
  return armed[static_cast<std::size_t>(kind)];
}

void update_any_armed() {
  bool any = false;
  for (const Armed& a : armed) any = any || a.on;
  any_fault_armed.store(any, std::memory_order_relaxed);
}

}  // namespace

const char* fault_name(Fault kind) {
  switch (kind) {
    case Fault::Allocation:
      return "alloc";
    case Fault::Submission:
      return "submit";
    case Fault::FenceWait:
      return "fence";
  }
  return "?";
}

VkResult fault_result(Fault kind) {
  switch (kind) {
    case Fault::Allocation:
      return VK_ERROR_OUT_OF_DEVICE_MEMORY;
    case Fault::Submission:
      return VK_ERROR_DEVICE_LOST;
    case Fault::FenceWait:
      return VK_TIMEOUT;
  }
  return VK_ERROR_UNKNOWN;
}

std::vector<FaultSpec> parse_fault_specs(std::string_view text) {
  const auto refuse = [&]() -> std::vector<FaultSpec> {
    throw_bad_input(
        "VKSPLINE_TEST_FAULT (a testing aid) must be KIND:N[+] or a comma-separated "
        "list of them, KIND alloc, submit or fence and N a call number from 1, got '" +
        std::string(text) + "'");
  };
  std::vector<FaultSpec> specs;
  std::string_view rest = text;
  while (true) {
    const std::size_t comma = rest.find(',');
    std::string_view item = rest.substr(0, comma);
    const std::size_t colon = item.find(':');
    if (colon == std::string_view::npos) return refuse();
    FaultSpec spec;
    const std::string_view kind = item.substr(0, colon);
    bool known = false;
    for (Fault f : kFaults) {
      if (kind == fault_name(f)) {
        spec.kind = f;
        known = true;
      }
    }
    std::string_view number = item.substr(colon + 1);
    if (!number.empty() && number.back() == '+') {
      spec.persistent = true;
      number.remove_suffix(1);
    }
    const char* end = number.data() + number.size();
    const auto [ptr, error] = std::from_chars(number.data(), end, spec.nth);
    if (!known || number.empty() || error != std::errc() || ptr != end || spec.nth == 0) {
      return refuse();
    }
    specs.push_back(spec);
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  return specs;
}

void arm_fault(const FaultSpec& spec, const std::string& origin) {
  std::lock_guard lock(armed_mutex);
  armed_for(spec.kind) = {.on = true, .spec = spec, .calls = 0, .origin = origin};
  update_any_armed();
}

void disarm_faults() {
  std::lock_guard lock(armed_mutex);
  for (Armed& a : armed) a = Armed{};
  update_any_armed();
}

std::uint64_t fault_calls(Fault kind) {
  std::lock_guard lock(armed_mutex);
  return armed_for(kind).calls;
}

void arm_faults_from_environment() {
  static std::once_flag once;
  std::call_once(once, [] {
    const char* text = std::getenv("VKSPLINE_TEST_FAULT");
    if (text == nullptr || *text == '\0') return;
    for (const FaultSpec& spec : parse_fault_specs(text)) {
      arm_fault(spec, "VKSPLINE_TEST_FAULT");
    }
  });
}

std::optional<InjectedFault> take_armed_fault(Fault kind) {
  std::lock_guard lock(armed_mutex);
  Armed& a = armed_for(kind);
  if (!a.on) return std::nullopt;
  if (a.calls < std::numeric_limits<std::uint64_t>::max()) ++a.calls;
  const bool fails = a.calls == a.spec.nth || (a.spec.persistent && a.calls > a.spec.nth);
  if (!fails) return std::nullopt;
  InjectedFault out{.result = fault_result(kind),
                    .note = "injected by " + a.origin + " at " + fault_name(kind) + " call " +
                            std::to_string(a.calls)};
  if (!a.spec.persistent) {
    // Fired: later calls of the kind are real again, and the count stays for fault_calls().
    a.spec.nth = std::numeric_limits<std::uint64_t>::max();
  }
  return out;
}

}  // namespace vks::gpu::detail

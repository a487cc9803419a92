// Injectable device faults, for the tests: the N-th allocation, submission or fence wait the
// engine makes returns a failure instead of reaching the driver, so that every pass's error
// path (the message, the exit status, the cleanup under the validation layer) can be run on
// a healthy device. Internal to engine/gpu; the tests and the tools reach it through
//   VKSPLINE_TEST_FAULT=KIND:N[+][,KIND:N[+]...]   (KIND: alloc, submit or fence)
// read at the first Context's creation, or arm_fault() in-process. N counts the calls of that
// kind from then on (1: the next one); a trailing + fails that call and every later one (a
// device that stays lost or hung). The calls, and what an injected one returns:
//   alloc   vkAllocateMemory (memory.cpp)          VK_ERROR_OUT_OF_DEVICE_MEMORY
//   submit  vkQueueSubmit (commands.cpp)           VK_ERROR_DEVICE_LOST
//   fence   vkWaitForFences (commands.cpp)         VK_TIMEOUT, at once (no real wait)
// With nothing armed a call costs one relaxed atomic load.
#pragma once

#include <vulkan/vulkan.h>

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace vks::gpu::detail {

enum class Fault { Allocation, Submission, FenceWait };

struct FaultSpec {
  Fault kind = Fault::Allocation;
  std::uint64_t nth = 1;    // the call that fails, counted from the arming (1: the next)
  bool persistent = false;  // and every later call of the kind
};

// What an injected call returns instead of the driver's result, and the words its error
// message adds ("injected by VKSPLINE_TEST_FAULT at submit call 2").
struct InjectedFault {
  VkResult result = VK_SUCCESS;
  std::string note;
};

// "alloc", "submit", "fence": the spelling of VKSPLINE_TEST_FAULT.
const char* fault_name(Fault kind);
// The result an injected call of `kind` returns.
VkResult fault_result(Fault kind);

// The specs of a VKSPLINE_TEST_FAULT value ("alloc:3", "submit:2+,fence:1"). Throws
// Error(BadInput) naming the syntax when `text` is not one.
std::vector<FaultSpec> parse_fault_specs(std::string_view text);

// Arms `spec` (replacing an earlier arming of its kind) and restarts its call count.
// `origin` names who armed it in the messages: "the test hook", "VKSPLINE_TEST_FAULT".
void arm_fault(const FaultSpec& spec, const std::string& origin = "the test hook");
// Disarms every kind.
void disarm_faults();
// The calls of `kind` the injection point saw since it was armed (0 when it is not): a test
// arms a fault beyond the last call (nth = UINT64_MAX) to count a pass's calls.
std::uint64_t fault_calls(Fault kind);

// Arms VKSPLINE_TEST_FAULT, once a process (Context's constructors call it). Throws
// Error(BadInput) when the variable is set but malformed.
void arm_faults_from_environment();

// Arms one fault for a scope, and disarms every fault at its end.
class ScopedFault {
 public:
  explicit ScopedFault(const FaultSpec& spec) { arm_fault(spec); }
  ~ScopedFault() { disarm_faults(); }
  ScopedFault(const ScopedFault&) = delete;
  ScopedFault& operator=(const ScopedFault&) = delete;
};

// Whether any kind is armed (the fast path's one load).
extern std::atomic<bool> any_fault_armed;
std::optional<InjectedFault> take_armed_fault(Fault kind);

// Called before each call of `kind`: nothing (make the call), or the fault to report instead.
inline std::optional<InjectedFault> injected_fault(Fault kind) {
  if (!any_fault_armed.load(std::memory_order_relaxed)) return std::nullopt;
  return take_armed_fault(kind);
}

}  // namespace vks::gpu::detail

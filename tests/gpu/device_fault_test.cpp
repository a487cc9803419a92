// Device faults, injected (gpu/detail/fault_injection.hpp): in each pass every allocation,
// every submission and every fence wait fails in turn, once and then for good (a device that
// stays lost or hung); each failure ends the call with its code and a message that names the
// stage, the same context then gives the pass's first result again, and destroying the context
// leaves the validation layer silent, its object tracker included (it reports at
// vkDestroyDevice whatever was not destroyed: leaked_objects_are_reported_at_destruction shows
// it does). Each pass runs on a context of its own for that last check. Nothing here may hang:
// ctest's TIMEOUT ends a test that does.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <regex>
#include <span>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "gpu/commands.hpp"
#include "gpu/detail/fault_injection.hpp"
#include "gpu_fixture.hpp"
#include "nurbs_cases.hpp"
#include "random_points.hpp"
#include "vkspline/gpu/buffer.hpp"
#include "vkspline/gpu/error.hpp"
#include "vkspline/gpu/evaluator.hpp"
#include "vkspline/gpu/resident_curve.hpp"
#include "vkspline/gpu/resident_pieces.hpp"
#include "vkspline/gpu/subdivider.hpp"
#include "vkspline/gpu/tessellator.hpp"

namespace vks::gpu_test {
namespace {

using gpu::detail::Fault;
using gpu::detail::FaultSpec;
using gpu::detail::ScopedFault;

// A pass's result as bytes, to compare a run after the faults with the first.
template <typename T>
std::string bytes_of(const std::vector<T>& values) {
  return std::string(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
}

// One call of a pass, made on `context` by make(): it returns the run, which returns the
// result's bytes. Whatever the run needs beyond the call is built by make(), before any fault.
struct Pass {
  const char* name;   // the test's suffix
  const char* stage;  // what its error messages open with
  const char* inner;  // a stage nested in it some submission or wait must name, or nullptr
  std::function<std::function<std::string()>(gpu::Context&)> make;
};

std::vector<Vec3> points() {
  return vks::testing::random_points(30, 5.0, 14);
}

const std::vector<Pass>& passes() {
  static const std::vector<Pass> kPasses = {
      {"sampling", "sampling", "chunk",
       [](gpu::Context& context) {
         // Staged, in chunks of 100 rows: two slots, each a device buffer and a readback
         // buffer; a Natural curve, so the tangent solve is part of the pass.
         auto curve = std::make_shared<gpu::ResidentCurve>(context, points());
         auto evaluator = std::make_shared<gpu::Evaluator>(
             context, gpu::EvaluatorOptions{.samples_per_invocation = 4,
                                            .max_chunk_bytes = 100 * sizeof(gpu::GpuSample),
                                            .force_staged_readback = true});
         return std::function<std::string()>([curve, evaluator] {
           curve->natural_cache() = {};  // solved in every run, so every run makes one call list
           return bytes_of(
               gpu::sample_all(*evaluator, {*curve, {BasisType::Natural, 0.5, false}}, 16));
         });
       }},
      {"subdividing", "subdividing", "chunk",
       [](gpu::Context& context) {
         auto curve = std::make_shared<gpu::ResidentCurve>(context, points());
         auto subdivider = std::make_shared<gpu::Subdivider>(
             context, gpu::SubdividerOptions{.max_chunk_bytes = 100 * sizeof(gpu::GpuVertex),
                                             .force_staged_readback = true});
         return std::function<std::string()>([curve, subdivider] {
           SubdivisionOptions options;
           options.mode = SubdivisionMode::MaxLength;
           options.length = 0.5;
           return bytes_of(gpu::subdivide_all(
               *subdivider, {*curve, {BasisType::CatmullRom, 0.5, false}}, options));
         });
       }},
      {"subdividing_recursive", "subdividing", nullptr,
       [](gpu::Context& context) {
         auto curve = std::make_shared<gpu::ResidentCurve>(context, points());
         auto subdivider = std::make_shared<gpu::Subdivider>(context);
         return std::function<std::string()>([curve, subdivider] {
           SubdivisionOptions options;
           options.mode = SubdivisionMode::Recursive;
           options.length = 0.5;
           return bytes_of(
               gpu::subdivide_all(*subdivider, {*curve, {BasisType::BSpline, 0.5, true}}, options));
         });
       }},
      {"subdividing_resident", "subdividing into a resident polyline", nullptr,
       [](gpu::Context& context) {
         auto curve = std::make_shared<gpu::ResidentCurve>(context, points());
         auto subdivider = std::make_shared<gpu::Subdivider>(context);
         return std::function<std::string()>([curve, subdivider] {
           SubdivisionOptions options;
           options.mode = SubdivisionMode::Flatness;
           options.tolerance = 1e-3;
           gpu::GpuSubdivisionSummary summary;
           subdivider->subdivide_resident({*curve, {BasisType::CatmullRom, 0.5, false}}, options,
                                          4096, &summary);
           return std::to_string(summary.vertex_count);
         });
       }},
      {"tessellator_render", "rendering the tessellation", nullptr,
       [](gpu::Context& context) {
         auto curve = std::make_shared<gpu::ResidentCurve>(context, points());
         auto tessellator = std::make_shared<gpu::Tessellator>(context);
         return std::function<std::string()>([curve, tessellator] {
           SubdivisionOptions options;
           options.mode = SubdivisionMode::MaxLength;
           options.length = 0.5;
           gpu::RenderOptions view;
           view.width = view.height = 32;
           view.view_projection = glm::dmat4(0.1);
           return bytes_of(
               tessellator->render({*curve, {BasisType::CatmullRom, 0.5, false}}, options, view)
                   .rgba);
         });
       }},
      {"tessellator_capture", "capturing the tessellated curve", nullptr,
       [](gpu::Context& context) {
         auto curve = std::make_shared<gpu::ResidentCurve>(context, points());
         auto tessellator = std::make_shared<gpu::Tessellator>(context);
         return std::function<std::string()>([curve, tessellator] {
           SubdivisionOptions options;
           options.mode = SubdivisionMode::Flatness;
           options.tolerance = 1e-3;
           return bytes_of(
               tessellator->capture_curve({*curve, {BasisType::CatmullRom, 0.5, false}}, options)
                   .vertices);
         });
       }},
      {"resident_curve_upload", "uploading control points", nullptr,
       [](gpu::Context& context) {
         return std::function<std::string()>([&context] {
           const gpu::ResidentCurve curve(context, points());
           return std::to_string(curve.uploaded_bytes());
         });
       }},
      {"nurbs_pieces", "building NURBS pieces", nullptr,
       [](gpu::Context& context) {
         return std::function<std::string()>([&context] {
           const NurbsCase c = make_case(3, Knots::NonUniform, Weights::Mild, 12, 99);
           return std::to_string(
               gpu::ResidentPieces::nurbs(context, c.curve, c.closed).uploaded_bytes());
         });
       }},
  };
  return kPasses;
}

// A validated context of its own, whose messages (those of its destruction included) the
// test reads after it is gone.
class OwnContext {
 public:
  OwnContext() {
    gpu::ContextOptions options;
    options.validation = true;
    options.on_validation_message = [this](const std::string& m) { messages_.push_back(m); };
    context_.emplace(options);
  }
  gpu::Context& get() { return *context_; }
  // Destroys the context, then says what the layer reported.
  std::string destroy_and_report() {
    context_.reset();
    std::string text;
    for (const auto& m : messages_) text += "\n  " + m;
    return messages_.empty() ? std::string()
                             : std::to_string(messages_.size()) + " message(s):" + text;
  }

 private:
  std::vector<std::string> messages_;
  std::optional<gpu::Context> context_;
};

ErrorCode expected_code(Fault kind) {
  return kind == Fault::Allocation ? ErrorCode::OutOfDeviceMemory : ErrorCode::DeviceLost;
}

class DeviceFaultTest : public GpuTest,
                        public ::testing::WithParamInterface<std::tuple<std::size_t, Fault>> {};

TEST_P(DeviceFaultTest, every_call_fails_in_turn_with_its_stage_and_releases_what_it_made) {
  const Pass& pass = passes()[std::get<0>(GetParam())];
  const Fault kind = std::get<1>(GetParam());
  const std::string result = gpu::result_name(gpu::detail::fault_result(kind));
  OwnContext own;
  {
    const std::function<std::string()> run = pass.make(own.get());

    // The second run's calls: the first may build what later runs reuse (pipelines).
    run();
    std::uint64_t calls = 0;
    std::string first;
    {
      const ScopedFault counting({kind, std::numeric_limits<std::uint64_t>::max()});
      first = run();
      calls = gpu::detail::fault_calls(kind);
    }
    ASSERT_GT(calls, 0u) << pass.name << " makes no " << gpu::detail::fault_name(kind) << " call";

    bool named_inner = pass.inner == nullptr || kind == Fault::Allocation;
    for (bool persistent : {false, true}) {
      for (std::uint64_t n = 1; n <= calls; ++n) {
        const std::string label = std::string(gpu::detail::fault_name(kind)) + ":" +
                                  std::to_string(n) + (persistent ? "+" : "");
        const auto start = std::chrono::steady_clock::now();
        const ScopedFault fault({kind, n, persistent});
        try {
          run();
          ADD_FAILURE() << label << ": the injected fault did not end the call";
        } catch (const gpu::VulkanError& error) {
          const std::string what = error.what();
          if (!persistent) std::cout << "[ fault    ] " << label << ": " << what << "\n";
          EXPECT_EQ(error.code(), expected_code(kind)) << label << ": " << what;
          EXPECT_EQ(error.result(), gpu::detail::fault_result(kind)) << label << ": " << what;
          EXPECT_TRUE(what.rfind(std::string(pass.stage) + ": ", 0) == 0 ||
                      what.rfind(std::string(pass.stage) + ", ", 0) == 0)
              << label << ": the message does not open with the stage '" << pass.stage
              << "': " << what;
          EXPECT_NE(what.find(result), std::string::npos) << label << ": " << what;
          EXPECT_NE(
              what.find("injected by the test hook at " +
                        std::string(gpu::detail::fault_name(kind)) + " call " + std::to_string(n)),
              std::string::npos)
              << label << ": " << what;
          if (kind == Fault::FenceWait) {
            EXPECT_NE(what.find("did not finish within"), std::string::npos) << what;
          }
          if (pass.inner != nullptr && what.find(pass.inner) != std::string::npos) {
            named_inner = true;
          }
        }
        // An injected fault returns at once: the call and its cleanup take no real wait.
        EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(20)) << label;
      }
    }
    EXPECT_TRUE(named_inner) << "no fault named '" << pass.inner << "'";
    EXPECT_EQ(run(), first) << "the context gives another result after the faults";
  }
  const std::string report = own.destroy_and_report();
  EXPECT_TRUE(report.empty()) << report;
}

std::string param_name(const ::testing::TestParamInfo<DeviceFaultTest::ParamType>& info) {
  return std::string(passes()[std::get<0>(info.param)].name) + "_" +
         gpu::detail::fault_name(std::get<1>(info.param));
}

INSTANTIATE_TEST_SUITE_P(Faults, DeviceFaultTest,
                         ::testing::Combine(::testing::Range<std::size_t>(0, passes().size()),
                                            ::testing::Values(Fault::Allocation, Fault::Submission,
                                                              Fault::FenceWait)),
                         param_name);

TEST(DeviceFaultSpec, parses_kind_call_and_persistence) {
  const auto specs = gpu::detail::parse_fault_specs("alloc:3,submit:2+,fence:1");
  ASSERT_EQ(specs.size(), 3u);
  EXPECT_EQ(specs[0].kind, Fault::Allocation);
  EXPECT_EQ(specs[0].nth, 3u);
  EXPECT_FALSE(specs[0].persistent);
  EXPECT_EQ(specs[1].kind, Fault::Submission);
  EXPECT_EQ(specs[1].nth, 2u);
  EXPECT_TRUE(specs[1].persistent);
  EXPECT_EQ(specs[2].kind, Fault::FenceWait);
  EXPECT_EQ(specs[2].nth, 1u);
  for (const char* bad :
       {"", "alloc", "alloc:", "alloc:0", "alloc:x", "alloc:-1", "alloc:1++", "oom:1", "alloc:1,",
        ",alloc:1", "alloc:1 ", "fence:99999999999999999999"}) {
    try {
      gpu::detail::parse_fault_specs(bad);
      ADD_FAILURE() << "'" << bad << "' was accepted";
    } catch (const Error& error) {
      EXPECT_EQ(error.code(), ErrorCode::BadInput);
      EXPECT_NE(std::string(error.what()).find("VKSPLINE_TEST_FAULT"), std::string::npos);
    }
  }
}

// docs/API.md ("Errors") names every stage a pass or the plumbing gives its errors.
TEST(DeviceFaultDocs, api_md_lists_every_stage) {
  const auto read = [](const std::filesystem::path& path) {
    std::ifstream in(path);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  // Its lines joined: a stage's name may wrap.
  const std::string api = std::regex_replace(
      read(std::filesystem::path(VKS_SOURCE_DIR) / "docs" / "API.md"), std::regex("\\s+"), " ");
  ASSERT_FALSE(api.empty());
  const std::regex stage(R"re(detail::Stage [a-z_]+\("([^"]+)")re");
  std::size_t stages = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(
           std::filesystem::path(VKS_SOURCE_DIR) / "engine" / "gpu")) {
    if (entry.path().extension() != ".cpp") continue;
    const std::string source = read(entry.path());
    for (std::sregex_iterator m(source.begin(), source.end(), stage), end; m != end; ++m) {
      ++stages;
      EXPECT_NE(api.find("`" + (*m)[1].str()), std::string::npos)
          << entry.path().filename() << ": stage '" << (*m)[1] << "' is not in docs/API.md";
    }
  }
  EXPECT_GE(stages, 10u);
}

class FenceTimeoutTest : public GpuTest {};

TEST_F(FenceTimeoutTest, the_environment_sets_it_and_a_bad_value_is_refused) {
  EXPECT_EQ(context().fence_timeout(), gpu::kDefaultFenceTimeout);
  const char* saved = std::getenv("VKSPLINE_FENCE_TIMEOUT_MS");
  ASSERT_EQ(saved, nullptr) << "the test sets VKSPLINE_FENCE_TIMEOUT_MS itself";
  for (const char* bad : {"0", "-5", "1.5", "ten", "1000000000000"}) {
    setenv("VKSPLINE_FENCE_TIMEOUT_MS", bad, 1);
    try {
      gpu::Context refused;
      ADD_FAILURE() << "VKSPLINE_FENCE_TIMEOUT_MS=" << bad << " was accepted";
    } catch (const Error& error) {
      EXPECT_EQ(error.code(), ErrorCode::BadInput) << error.what();
      EXPECT_NE(std::string(error.what()).find("VKSPLINE_FENCE_TIMEOUT_MS"), std::string::npos);
    }
  }
  setenv("VKSPLINE_FENCE_TIMEOUT_MS", "250", 1);
  {
    gpu::Context timed;
    EXPECT_EQ(timed.fence_timeout(), std::chrono::milliseconds(250));
  }
  unsetenv("VKSPLINE_FENCE_TIMEOUT_MS");
  EXPECT_THROW(context().set_fence_timeout(std::chrono::nanoseconds(0)), Error);
  EXPECT_THROW(context().set_fence_timeout(std::chrono::hours(24 * 365)), Error);
  EXPECT_EQ(context().fence_timeout(), gpu::kDefaultFenceTimeout);
}

// A real wait that passes the timeout (1 ns, a poll, right after the submission of 3.2
// million rows): DeviceLost naming the stage, and the cleanup waits for the work before it
// frees what the work uses.
TEST_F(FenceTimeoutTest, a_wait_past_the_timeout_is_device_lost_and_ends_cleanly) {
  OwnContext own;
  {
    const gpu::ResidentCurve curve(own.get(), vks::testing::random_points(200, 5.0, 3));
    gpu::Evaluator evaluator(own.get());
    own.get().set_fence_timeout(std::chrono::nanoseconds(1));
    try {
      evaluator.sample({curve, {BasisType::CatmullRom, 0.5, false}}, 1u << 14,
                       [](std::span<const gpu::GpuSample>, std::uint64_t) {});
      ADD_FAILURE() << "3.2 million rows were sampled within 1 ns";
    } catch (const gpu::VulkanError& error) {
      const std::string what = error.what();
      EXPECT_EQ(error.code(), ErrorCode::DeviceLost) << what;
      EXPECT_EQ(error.result(), VK_TIMEOUT) << what;
      EXPECT_EQ(what.rfind("sampling, reading back chunk 1 of ", 0), 0u) << what;
      EXPECT_NE(what.find("did not finish within the fence timeout of 1 ns"), std::string::npos)
          << what;
      EXPECT_EQ(what.find("injected"), std::string::npos) << what;
    }
    own.get().set_fence_timeout(gpu::kDefaultFenceTimeout);
    EXPECT_EQ(gpu::sample_all(evaluator, {curve, {BasisType::CatmullRom, 0.5, false}}, 4).size(),
              197u * 4 + 1);
  }
  const std::string report = own.destroy_and_report();
  EXPECT_TRUE(report.empty()) << report;
}

// The guarantee the passes' cleanup rests on, whatever order they declare their objects in:
// when a submission or a wait fails, the queue is idle before the error leaves, so a buffer an
// earlier submission used may go before that submission's command buffer.
TEST_F(FenceTimeoutTest, a_failed_submission_or_wait_first_waits_for_the_queue) {
  OwnContext own;
  for (Fault kind : {Fault::Submission, Fault::FenceWait}) {
    std::optional<gpu::Buffer> used(std::in_place, own.get(), VkDeviceSize{16} << 20,
                                    VK_BUFFER_USAGE_TRANSFER_DST_BIT, gpu::MemoryUse::DeviceLocal);
    gpu::CommandBuffer earlier(own.get());
    gpu::CommandBuffer failing(own.get());
    earlier.begin();
    vkCmdFillBuffer(earlier.get(), used->get(), 0, VK_WHOLE_SIZE, 0);
    earlier.submit();
    failing.begin();
    {
      const ScopedFault fault({kind, 1});
      if (kind == Fault::Submission) {
        EXPECT_THROW(failing.submit(), gpu::VulkanError);
      } else {
        failing.submit();
        EXPECT_THROW(failing.wait(), gpu::VulkanError);
      }
    }
    used.reset();  // before `earlier` waits for its fence
  }
  const std::string report = own.destroy_and_report();
  EXPECT_TRUE(report.empty()) << report;
}

// An error of the caller's own (here the consumer's, as a failed write is) while the next
// chunk computes: unwinding waits for that chunk before it frees its buffers, also when the
// wait itself times out (the device hung from then on: fence faults from the second wait).
TEST_F(FenceTimeoutTest, an_error_mid_stream_waits_for_the_chunk_in_flight) {
  OwnContext own;
  {
    const gpu::ResidentCurve curve(own.get(), points());
    gpu::Evaluator evaluator(own.get(), {.samples_per_invocation = 4,
                                         .max_chunk_bytes = 100 * sizeof(gpu::GpuSample),
                                         .force_staged_readback = false});
    for (bool hung : {false, true}) {
      std::optional<ScopedFault> fault;
      if (hung) fault.emplace(FaultSpec{Fault::FenceWait, 2, true});
      try {
        evaluator.sample({curve, {BasisType::CatmullRom, 0.5, false}}, 64,
                         [](std::span<const gpu::GpuSample>, std::uint64_t) {
                           throw std::runtime_error("the consumer's own failure");
                         });
        ADD_FAILURE() << "the consumer's error was lost";
      } catch (const std::runtime_error& error) {
        EXPECT_STREQ(error.what(), "the consumer's own failure");
      }
    }
  }
  const std::string report = own.destroy_and_report();
  EXPECT_TRUE(report.empty()) << report;
}

// What the fault tests rely on to see a leak: the layer names, at vkDestroyDevice, an object
// that was never destroyed.
TEST_F(FenceTimeoutTest, leaked_objects_are_reported_at_destruction) {
  std::vector<std::string> messages;
  {
    gpu::ContextOptions options;
    options.validation = true;
    options.print_validation_messages = false;
    options.on_validation_message = [&](const std::string& m) { messages.push_back(m); };
    gpu::Context own(options);
    VkBufferCreateInfo create{};
    create.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
    create.size = 256;
    create.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    VkBuffer leaked = VK_NULL_HANDLE;
    ASSERT_EQ(vkCreateBuffer(own.device(), &create, nullptr, &leaked), VK_SUCCESS);
  }
  ASSERT_FALSE(messages.empty()) << "a leaked VkBuffer went unreported";
  EXPECT_NE(messages.front().find("has not been destroyed"), std::string::npos) << messages.front();
}

}  // namespace
}  // namespace vks::gpu_test

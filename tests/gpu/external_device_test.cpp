// The engine on the application's device: a Context over an ExternalDevice (here the
// fixture's own handles, as an application would hand over its own), and
// Subdivider::record into a command buffer the caller submits, whose vertices and draw command
// are subdivide()'s, plus the closing vertex of a closed curve.
#include <gtest/gtest.h>

#include <cstring>
#include <optional>
#include <vector>

#include "expect_error.hpp"
#include "gpu/commands.hpp"
#include "gpu_fixture.hpp"
#include "random_points.hpp"
#include "screen_geometry.hpp"
#include "vkspline/core/error.hpp"
#include "vkspline/gpu/buffer.hpp"
#include "vkspline/gpu/error.hpp"
#include "vkspline/gpu/evaluator.hpp"
#include "vkspline/gpu/resident_curve.hpp"
#include "vkspline/gpu/subdivider.hpp"
#include "vkspline/gpu/tessellator.hpp"

namespace vks::gpu_test {
namespace {

using gpu::GpuVertex;
using vks::testing::perspective_camera;
using vks::testing::random_points;

gpu::ExternalDevice handles_of(const gpu::Context& own) {
  return {.instance = own.instance(),
          .physical_device = own.physical_device(),
          .device = own.device(),
          .queue_family = own.queue_family(),
          .queue = own.queue(),
          .instance_api_version = VK_API_VERSION_1_2,
          .enabled_features = own.enabled_features()};
}

// What record() wrote, read back after the caller's submission completed.
struct Recorded {
  gpu::layout::SubdivideHeader header{};
  std::vector<GpuVertex> vertices;  // header.vertex_count of them
};

Recorded record_and_run(gpu::Context& context, gpu::Subdivider& subdivider,
                        const gpu::CurveSource& source, const SubdivisionOptions& options,
                        std::uint64_t capacity, bool close_loop) {
  gpu::Buffer target(context, gpu::Subdivider::vertex_buffer_bytes(capacity),
                     VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_VERTEX_BUFFER_BIT,
                     gpu::MemoryUse::Readback);
  std::optional<gpu::RecordedPolyline> polyline;
  context.submit_and_wait([&](VkCommandBuffer cb) {
    polyline = subdivider.record(
        cb, source, options,
        {.vertices = target.get(), .capacity = capacity, .close_loop = close_loop});
    // The caller's own barrier for its host read (the engine's ends at the draw stages).
    gpu::memory_barrier(cb, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                        VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
  });
  Recorded out;
  out.header = polyline->read_header();
  target.invalidate_for_host_reads();
  out.vertices.resize(out.header.vertex_count);
  std::memcpy(out.vertices.data(), target.mapped(), out.vertices.size() * sizeof(GpuVertex));
  return out;
}

class ExternalDeviceTest : public GpuTest {};

TEST_F(ExternalDeviceTest, recorded_polyline_is_the_subdivided_one_with_its_closing_vertex) {
  gpu::Context wrapped(handles_of(context()));
  EXPECT_TRUE(wrapped.external());
  EXPECT_EQ(wrapped.device(), context().device());
  gpu::Subdivider subdivider(wrapped);
  const auto points = random_points(30, 4.0, 21);
  const gpu::ResidentCurve curve(wrapped, points);
  int compared = 0;
  for (const CurveSpec& spec :
       {CurveSpec{BasisType::CatmullRom, 0.5, false}, CurveSpec{BasisType::Natural, 0.5, true},
        CurveSpec{BasisType::BSpline, 0.5, true}}) {
    for (auto mode :
         {SubdivisionMode::MaxLength, SubdivisionMode::Flatness, SubdivisionMode::ScreenFlatness}) {
      SubdivisionOptions options;
      options.mode = mode;
      options.length = 0.25;
      options.tolerance = mode == SubdivisionMode::ScreenFlatness ? 0.5 : 1e-3;
      options.screen = perspective_camera(20.0, 800, 600);
      const gpu::CurveSource source(curve, spec);
      const std::vector<GpuVertex> streamed = gpu::subdivide_all(subdivider, source, options);
      ASSERT_GT(streamed.size(), 2u);
      for (bool close_loop : {true, false}) {
        const bool closing = spec.closed && close_loop;
        const Recorded recorded =
            record_and_run(wrapped, subdivider, source, options, streamed.size() + 64, close_loop);
        const std::size_t expected = streamed.size() + (closing ? 1 : 0);
        EXPECT_EQ(recorded.header.total, expected);
        EXPECT_EQ(recorded.header.vertex_count, expected);
        EXPECT_EQ(recorded.header.instance_count, 1u);
        EXPECT_EQ(recorded.header.first_vertex, 0u);
        ASSERT_EQ(recorded.vertices.size(), expected);
        EXPECT_EQ(0, std::memcmp(recorded.vertices.data(), streamed.data(),
                                 streamed.size() * sizeof(GpuVertex)))
            << "recorded vertices differ from subdivide()'s";
        if (closing) {
          // The closing vertex: the last segment at u = 1, the first vertex's point up to
          // float rounding of two evaluations (|p| <= ~10 here: 1e-5 is ~100 ulp).
          const GpuVertex& last = recorded.vertices.back();
          EXPECT_EQ(last.segment, source.segment_count() - 1);
          EXPECT_EQ(last.u, 1.0f);
          for (int i = 0; i < 3; ++i) {
            EXPECT_NEAR(last.position[i], streamed.front().position[i], 1e-5);
          }
        }
        ++compared;
      }
    }
  }
  EXPECT_EQ(compared, 18);
  // A target too small: the draw covers what fits and the header tells the whole count.
  SubdivisionOptions options;
  options.length = 0.25;
  const gpu::CurveSource open(curve, {BasisType::CatmullRom, 0.5, false});
  const std::size_t total = gpu::subdivide_all(subdivider, open, options).size();
  const Recorded cut = record_and_run(wrapped, subdivider, open, options, total / 2, true);
  EXPECT_EQ(cut.header.vertex_count, total / 2);
  EXPECT_EQ(cut.header.total, total);
}

TEST_F(ExternalDeviceTest, recorded_rows_are_the_sampled_ones) {
  gpu::Context wrapped(handles_of(context()));
  gpu::Evaluator evaluator(wrapped);
  const auto points = random_points(26, 3.0, 17);
  const gpu::ResidentCurve curve(wrapped, points);
  for (const CurveSpec& spec :
       {CurveSpec{BasisType::CatmullRom, 0.5, false}, CurveSpec{BasisType::Natural, 0.5, true},
        CurveSpec{BasisType::Hermite, 0.5, false}}) {
    const gpu::CurveSource source(curve, spec);
    for (std::uint32_t n : {1u, 7u, 64u}) {
      const std::vector<gpu::GpuSample> sampled = gpu::sample_all(evaluator, source, n);
      gpu::Buffer target(wrapped, gpu::Evaluator::sample_buffer_bytes(sampled.size()),
                         VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gpu::MemoryUse::Readback);
      std::optional<gpu::RecordedSamples> recorded;
      wrapped.submit_and_wait([&](VkCommandBuffer cb) {
        recorded =
            evaluator.record(cb, source, n, {.rows = target.get(), .capacity = sampled.size()});
        gpu::memory_barrier(cb, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                            VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
      });
      EXPECT_EQ(recorded->grid().row_count(), sampled.size());
      target.invalidate_for_host_reads();
      EXPECT_EQ(
          0, std::memcmp(target.mapped(), sampled.data(), sampled.size() * sizeof(gpu::GpuSample)))
          << "recorded rows differ from sample()'s (basis " << static_cast<int>(spec.basis)
          << ", N " << n << ")";
      gpu::CommandBuffer commands(wrapped);
      commands.begin();
      EXPECT_ERROR(evaluator.record(commands.get(), source, n, {target.get(), sampled.size() - 1}),
                   ErrorCode::LimitExceeded);
      EXPECT_ERROR(evaluator.record(commands.get(), source, n, {VK_NULL_HANDLE, sampled.size()}),
                   ErrorCode::BadInput);
      EXPECT_ERROR(evaluator.record(commands.get(), source, 0, {target.get(), sampled.size()}),
                   ErrorCode::BadInput);
      commands.submit();
      commands.wait();
    }
  }
}

TEST_F(ExternalDeviceTest, record_refuses_what_it_cannot_record) {
  gpu::Subdivider subdivider(context());
  const gpu::ResidentCurve curve(context(), random_points(10, 2.0, 3));
  const gpu::CurveSource source(curve, {});
  gpu::Buffer target(context(), gpu::Subdivider::vertex_buffer_bytes(64),
                     VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gpu::MemoryUse::DeviceLocal);
  SubdivisionOptions recursive;
  recursive.mode = SubdivisionMode::Recursive;
  gpu::CommandBuffer commands(context());
  commands.begin();
  EXPECT_ERROR(subdivider.record(commands.get(), source, recursive, {target.get(), 64}),
               ErrorCode::BadInput);
  EXPECT_ERROR(subdivider.record(commands.get(), source, {}, {target.get(), 0}),
               ErrorCode::BadInput);
  EXPECT_ERROR(subdivider.record(commands.get(), source, {}, {VK_NULL_HANDLE, 64}),
               ErrorCode::BadInput);
  EXPECT_ERROR(subdivider.record(VK_NULL_HANDLE, source, {}, {target.get(), 64}),
               ErrorCode::BadInput);
  commands.submit();
  commands.wait();
}

TEST_F(ExternalDeviceTest, wrapping_checks_the_application_objects_and_names_what_is_missing) {
  const gpu::ExternalDevice good = handles_of(context());
  auto refused = [](const gpu::ExternalDevice& external, const std::string& says) {
    try {
      gpu::Context wrapped(external);
      ADD_FAILURE() << "accepted an ExternalDevice that " << says;
    } catch (const gpu::NoDeviceError& error) {
      EXPECT_EQ(error.code(), ErrorCode::DeviceUnavailable);
      EXPECT_NE(std::string(error.what()).find(says), std::string::npos) << error.what();
    }
  };
  gpu::ExternalDevice no_device = good;
  no_device.device = VK_NULL_HANDLE;
  refused(no_device, "one is null");
  gpu::ExternalDevice old_instance = good;
  old_instance.instance_api_version = VK_API_VERSION_1_1;
  refused(old_instance, "needs 1.2");
  gpu::ExternalDevice no_family = good;
  no_family.queue_family = 1000;
  refused(no_family, "queue family 1000");

  // The tessellation path asks for the features the application enabled, not those the
  // device supports.
  gpu::ExternalDevice featureless = good;
  featureless.enabled_features = {};
  gpu::Context bare(featureless);
  try {
    gpu::Tessellator tessellator(bare);
    ADD_FAILURE() << "the tessellator accepted a device without tessellationShader enabled";
  } catch (const gpu::NoDeviceError& error) {
    EXPECT_NE(std::string(error.what()).find("application's device"), std::string::npos)
        << error.what();
  }
}

TEST_F(ExternalDeviceTest, a_wrap_leaves_the_application_device_working) {
  const gpu::ResidentCurve curve(context(), random_points(12, 2.0, 5));
  SubdivisionOptions options;
  options.length = 0.3;
  gpu::Subdivider own(context());
  const std::vector<GpuVertex> before = gpu::subdivide_all(own, {curve, {}}, options);
  {
    gpu::Context wrapped(handles_of(context()));
    gpu::Subdivider engine(wrapped);
    const gpu::ResidentCurve mine(wrapped, random_points(12, 2.0, 5));
    EXPECT_EQ(gpu::subdivide_all(engine, {mine, {}}, options).size(), before.size());
  }  // destroys only the wrap's command pool and what was made on it
  const std::vector<GpuVertex> after = gpu::subdivide_all(own, {curve, {}}, options);
  ASSERT_EQ(after.size(), before.size());
  EXPECT_EQ(0, std::memcmp(after.data(), before.data(), after.size() * sizeof(GpuVertex)));
}

}  // namespace
}  // namespace vks::gpu_test

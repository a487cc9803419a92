#include "gpu/evaluator.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include "core/error.hpp"
#include "gpu/buffer.hpp"
#include "gpu/commands.hpp"
#include "gpu/context.hpp"
#include "gpu/curve_constants.hpp"
#include "gpu/error.hpp"
#include "gpu/natural_solver.hpp"
#include "gpu/pipeline.hpp"
#include "gpu/resident_curve.hpp"
#include "gpu/resident_pieces.hpp"
#include "gpu/shader_binaries.hpp"
#include "spirv/evaluate_pieces_comp.h"

namespace vks::gpu {
namespace {

constexpr VkDeviceSize kDefaultChunkBytes = VkDeviceSize{64} << 20;
constexpr std::uint32_t kMaxSamplesPerSegment = 1u << 24;  // j must be exact in float32

// One dispatch's share of the evaluation: runs [run_begin, run_begin + run_count) of the
// global run list (segment-major), rows [row_begin, row_begin + row_count).
struct Chunk {
  std::uint64_t run_begin = 0;
  std::uint64_t run_count = 0;
  std::uint64_t row_begin = 0;
  std::uint64_t row_count = 0;
};

}  // namespace

struct Evaluator::Pipelines {
  ComputePipeline evaluate;
  ComputePipeline write_only;
  NaturalSolver natural;
  // evaluate_pieces.comp per degree, built on first use.
  std::array<std::unique_ptr<ComputePipeline>, VKS_MAX_PIECE_DEGREE + 1> pieces;

  const ComputePipeline& get(Kernel kernel) const {
    return kernel == Kernel::WriteOnly ? write_only : evaluate;
  }
};

struct Evaluator::Plan {
  SampleGrid grid;
  bool natural = false;
  layout::EvaluatePush push{};  // chunk fields are set per dispatch
  std::uint32_t run = 1;
  std::uint64_t runs_per_segment = 1;
  std::uint64_t total_runs = 0;
  std::uint64_t runs_per_chunk = 1;

  std::uint64_t chunk_count() const { return (total_runs + runs_per_chunk - 1) / runs_per_chunk; }
  std::uint64_t row_of_run(std::uint64_t g) const {
    if (g >= total_runs) return grid.row_count();
    return (g / runs_per_segment) * grid.samples_per_segment + (g % runs_per_segment) * run;
  }
  Chunk chunk(std::uint64_t c) const {
    Chunk out;
    out.run_begin = c * runs_per_chunk;
    out.run_count = std::min(runs_per_chunk, total_runs - out.run_begin);
    out.row_begin = row_of_run(out.run_begin);
    out.row_count = row_of_run(out.run_begin + out.run_count) - out.row_begin;
    return out;
  }
  // The most rows any chunk holds (its output buffer's size in rows).
  std::uint64_t max_chunk_rows() const {
    return std::min<std::uint64_t>(grid.row_count(), runs_per_chunk * run + 1);
  }
  layout::EvaluatePush push_for(const Chunk& chunk) const {
    layout::EvaluatePush p = push;
    p.first_segment = static_cast<std::uint32_t>(chunk.run_begin / runs_per_segment);
    p.first_run = static_cast<std::uint32_t>(chunk.run_begin % runs_per_segment);
    p.invocation_count = static_cast<std::uint32_t>(chunk.run_count);
    return p;
  }
  static std::uint32_t group_count(const Chunk& chunk) {
    return static_cast<std::uint32_t>((chunk.run_count + VKS_WORKGROUP_SIZE - 1) /
                                      VKS_WORKGROUP_SIZE);
  }
};

Evaluator::Evaluator(Context& context, const EvaluatorOptions& options)
    : context_(&context), run_(options.samples_per_invocation) {
  if (run_ == 0 || run_ > 1024) {
    throw std::invalid_argument("EvaluatorOptions::samples_per_invocation must be in 1..1024");
  }
  const VkPhysicalDeviceLimits& limits = context.limits();
  VkDeviceSize bytes = options.max_chunk_bytes;
  if (bytes == 0) {
    bytes = kDefaultChunkBytes;
    // Two chunks in flight, each with a device buffer and a readback buffer: stay well
    // inside the smallest heap (a small BAR or UMA heap included).
    const VkPhysicalDeviceMemoryProperties& memory = context.memory_properties();
    for (std::uint32_t h = 0; h < memory.memoryHeapCount; ++h) {
      bytes = std::min<VkDeviceSize>(bytes, memory.memoryHeaps[h].size / 8);
    }
  }
  bytes = std::min<VkDeviceSize>(bytes, limits.maxStorageBufferRange);
  // At least one run and the final row, so any limit can make progress.
  chunk_rows_ = std::max<std::uint64_t>(bytes / sizeof(GpuSample), run_ + 1);

  // Where device-local memory is also host-visible and cached (lavapipe, UMA GPUs), the
  // shader writes straight into the memory the host reads: the copy would only double the
  // memory traffic.
  const MemoryTypeChoice device_local =
      choose_memory_type(context.memory_properties(), ~0u, MemoryUse::DeviceLocal);
  constexpr VkMemoryPropertyFlags kDirect =
      VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_CACHED_BIT;
  direct_readback_ = !options.force_staged_readback && (device_local.flags & kDirect) == kDirect;

  const std::uint32_t specialization[] = {run_};
  pipelines_.reset(
      new Pipelines{ComputePipeline(context, evaluate_spirv(), VKS_EVALUATE_BINDING_COUNT,
                                    sizeof(layout::EvaluatePush), specialization),
                    ComputePipeline(context, write_only_spirv(), VKS_EVALUATE_BINDING_COUNT,
                                    sizeof(layout::EvaluatePush), specialization),
                    NaturalSolver(context),
                    {}});
}

Evaluator::~Evaluator() = default;

Evaluator::Plan Evaluator::plan(const ResidentCurve& curve, const CurveSpec& spec,
                                std::uint32_t samples_per_segment) const {
  if (&curve.context() != context_) {
    throw std::invalid_argument("the resident curve belongs to another gpu::Context");
  }
  const std::size_t n = curve.point_count();
  if (auto error = point_count_error(spec.basis, n, spec.closed)) throw SplineError(*error);
  if (!std::isfinite(spec.tension)) throw SplineError("the tension must be a finite number");

  Plan p = grid_plan(segment_count(spec.basis, n, spec.closed), samples_per_segment, spec.closed);
  p.natural = spec.basis == BasisType::Natural;
  write_curve_constants(p.push, curve_constants(spec, n));
  return p;
}

Evaluator::Plan Evaluator::grid_plan(std::uint64_t segments, std::uint32_t samples_per_segment,
                                     bool closed) const {
  if (samples_per_segment == 0 || samples_per_segment > kMaxSamplesPerSegment) {
    throw std::invalid_argument("samples per segment must be in 1.." +
                                std::to_string(kMaxSamplesPerSegment) + ", got " +
                                std::to_string(samples_per_segment));
  }
  Plan p;
  p.run = run_;
  p.grid.segments = segments;
  p.grid.samples_per_segment = samples_per_segment;
  p.grid.closed = closed;
  p.runs_per_segment = (samples_per_segment + run_ - 1) / run_;
  p.total_runs = p.grid.segments * p.runs_per_segment;
  const std::uint64_t max_groups = context_->limits().maxComputeWorkGroupCount[0];
  p.runs_per_chunk =
      std::min<std::uint64_t>((chunk_rows_ - 1) / run_, max_groups * VKS_WORKGROUP_SIZE);
  p.push.samples_per_segment = samples_per_segment;
  p.push.runs_per_segment = static_cast<std::uint32_t>(p.runs_per_segment);
  p.push.final_segment = closed ? std::numeric_limits<std::uint32_t>::max()
                                : static_cast<std::uint32_t>(p.grid.segments - 1);
  p.push.inv_samples = static_cast<float>(1.0 / samples_per_segment);
  return p;
}

Evaluator::Plan Evaluator::plan(const ResidentPieces& pieces,
                                std::uint32_t samples_per_segment) const {
  if (&pieces.context() != context_) {
    throw std::invalid_argument("the resident pieces belong to another gpu::Context");
  }
  if (pieces.piece_count() == 0) throw SplineError("the curve has no pieces to sample");
  Plan p = grid_plan(pieces.piece_count(), samples_per_segment, pieces.closed());
  p.push.gather_stride = static_cast<std::uint32_t>(pieces.degree() + 1);
  p.push.source_count = static_cast<std::uint32_t>(pieces.piece_count() * (pieces.degree() + 1));
  return p;
}

const ComputePipeline& Evaluator::pieces_pipeline(int degree) {
  if (degree < 1 || degree > VKS_MAX_PIECE_DEGREE) {
    throw SplineError("pieces of degree " + std::to_string(degree) + " are not supported (1.." +
                      std::to_string(VKS_MAX_PIECE_DEGREE) + ")");
  }
  std::unique_ptr<ComputePipeline>& slot = pipelines_->pieces[static_cast<std::size_t>(degree)];
  if (!slot) {
    const std::uint32_t specialization[] = {run_, static_cast<std::uint32_t>(degree)};
    slot = std::make_unique<ComputePipeline>(*context_, kEvaluatePiecesComp,
                                             VKS_EVALUATE_BINDING_COUNT,
                                             sizeof(layout::EvaluatePush), specialization);
  }
  return *slot;
}

SampleGrid Evaluator::sample(const ResidentCurve& curve, const CurveSpec& spec,
                             std::uint32_t samples_per_segment, const SampleCallback& consume) {
  const Plan p = plan(curve, spec, samples_per_segment);
  try {
    return stream(
        p, pipelines_->evaluate,
        [&](VkCommandBuffer commands, DescriptorPool& descriptors) {
          if (!p.natural) return curve.points_buffer();
          return pipelines_->natural.prepare(commands, curve, spec.closed, descriptors);
        },
        consume);
  } catch (...) {
    // The tangents may not have been computed; recompute next time.
    if (p.natural) curve.natural_cache().closed.reset();
    throw;
  }
}

SampleGrid Evaluator::sample(const ResidentPieces& pieces, std::uint32_t samples_per_segment,
                             const SampleCallback& consume) {
  const Plan p = plan(pieces, samples_per_segment);
  return stream(
      p, pieces_pipeline(pieces.degree()),
      [&](VkCommandBuffer, DescriptorPool&) { return pieces.pieces_buffer(); }, consume);
}

SampleGrid Evaluator::stream(const Plan& p, const ComputePipeline& pipeline,
                             const SourceFunction& prepare_source, const SampleCallback& consume) {
  const std::uint64_t chunks = p.chunk_count();
  const VkDeviceSize capacity = p.max_chunk_rows() * sizeof(GpuSample);

  // One slot per chunk in flight: the GPU fills one while the callback reads the other.
  struct Slot {
    Buffer output;           // the shader's storage buffer (the host reads it when direct)
    Buffer readback;         // host-cached copy target (staged path only)
    CommandBuffer commands;  // declared last: destroyed first, waiting for its work
    VkDescriptorSet set = VK_NULL_HANDLE;
    std::optional<Chunk> chunk;
    Slot(Context& context, VkDeviceSize bytes, bool direct)
        : output(
              context, bytes,
              VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | (direct ? 0 : VK_BUFFER_USAGE_TRANSFER_SRC_BIT),
              direct ? MemoryUse::Readback : MemoryUse::DeviceLocal),
          readback(direct ? Buffer()
                          : Buffer(context, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                   MemoryUse::Readback)),
          commands(context) {}
  };
  DescriptorPool descriptors(*context_, 3, 8);  // outlives the slots (declared before them)
  std::vector<std::unique_ptr<Slot>> slots;
  for (std::uint64_t s = 0; s < std::min<std::uint64_t>(chunks, 2); ++s) {
    slots.push_back(std::make_unique<Slot>(*context_, capacity, direct_readback_));
  }

  auto deliver = [&](Slot& slot) {
    slot.commands.wait();
    const Buffer& host = direct_readback_ ? slot.output : slot.readback;
    host.invalidate_for_host_reads();
    const auto* rows = reinterpret_cast<const GpuSample*>(host.mapped());
    consume(std::span<const GpuSample>(rows, slot.chunk->row_count), slot.chunk->row_begin);
    slot.chunk.reset();
  };

  {
    VkBuffer source = VK_NULL_HANDLE;
    for (std::uint64_t c = 0; c < chunks; ++c) {
      Slot& slot = *slots[c % 2];  // its previous chunk (c - 2) was delivered last round
      const Chunk chunk = p.chunk(c);
      slot.commands.begin();
      const VkCommandBuffer commands = slot.commands.get();
      if (c == 0) source = prepare_source(commands, descriptors);
      if (slot.set == VK_NULL_HANDLE) {
        slot.set = descriptors.allocate(pipeline, {source, slot.output.get()});
      }
      if (!direct_readback_) {
        // Write-after-read: this slot's previous copy must have read the buffer first.
        vkCmdPipelineBarrier(commands, VK_PIPELINE_STAGE_TRANSFER_BIT,
                             VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0, 0, nullptr, 0, nullptr, 0,
                             nullptr);
      }
      const layout::EvaluatePush push = p.push_for(chunk);
      pipeline.bind(commands, slot.set, &push);
      vkCmdDispatch(commands, Plan::group_count(chunk), 1, 1);
      const VkDeviceSize bytes = chunk.row_count * sizeof(GpuSample);
      if (direct_readback_) {
        memory_barrier(commands, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                       VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
      } else {
        memory_barrier(commands, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                       VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
        const VkBufferCopy copy{0, 0, bytes};
        vkCmdCopyBuffer(commands, slot.output.get(), slot.readback.get(), 1, &copy);
        memory_barrier(commands, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                       VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
      }
      slot.commands.submit();
      slot.chunk = chunk;
      // While the GPU computes chunk c, hand chunk c-1 to the caller.
      if (c > 0) deliver(*slots[(c - 1) % 2]);
    }
    if (chunks > 0) deliver(*slots[(chunks - 1) % 2]);
  }
  return p.grid;
}

std::vector<GpuSample> Evaluator::sample_all(const ResidentPieces& pieces,
                                             std::uint32_t samples_per_segment) {
  std::vector<GpuSample> out;
  sample(pieces, samples_per_segment,
         [&](std::span<const GpuSample> rows, std::uint64_t first_row) {
           if (first_row != out.size()) throw std::logic_error("chunks arrived out of order");
           out.insert(out.end(), rows.begin(), rows.end());
         });
  return out;
}

std::vector<GpuSample> Evaluator::sample_all(const ResidentCurve& curve, const CurveSpec& spec,
                                             std::uint32_t samples_per_segment) {
  std::vector<GpuSample> out;
  sample(curve, spec, samples_per_segment,
         [&](std::span<const GpuSample> rows, std::uint64_t first_row) {
           if (first_row != out.size()) throw std::logic_error("chunks arrived out of order");
           out.insert(out.end(), rows.begin(), rows.end());
         });
  return out;
}

DispatchTiming Evaluator::time_dispatch(const ResidentCurve& curve, const CurveSpec& spec,
                                        std::uint32_t samples_per_segment, Kernel kernel,
                                        int repetitions) {
  const Plan p = plan(curve, spec, samples_per_segment);
  DescriptorPool descriptors(*context_, 1, 3);
  VkBuffer source = curve.points_buffer();
  if (p.natural) {
    try {
      context_->submit_and_wait([&](VkCommandBuffer commands) {
        source = pipelines_->natural.prepare(commands, curve, spec.closed, descriptors);
      });
    } catch (...) {
      curve.natural_cache().closed.reset();  // the solve may not have run
      throw;
    }
  }
  return time_plan(p, pipelines_->get(kernel), source, repetitions);
}

DispatchTiming Evaluator::time_dispatch(const ResidentPieces& pieces,
                                        std::uint32_t samples_per_segment, Kernel kernel,
                                        int repetitions) {
  const Plan p = plan(pieces, samples_per_segment);
  const ComputePipeline& pipeline =
      kernel == Kernel::WriteOnly ? pipelines_->write_only : pieces_pipeline(pieces.degree());
  return time_plan(p, pipeline, pieces.pieces_buffer(), repetitions);
}

DispatchTiming Evaluator::time_plan(const Plan& p, const ComputePipeline& pipeline, VkBuffer source,
                                    int repetitions) {
  DescriptorPool descriptors(*context_, 1, 2);
  const Buffer output(*context_, p.max_chunk_rows() * sizeof(GpuSample),
                      VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUse::DeviceLocal);
  const VkDescriptorSet set = descriptors.allocate(pipeline, {source, output.get()});

  DispatchTiming best;
  best.samples = p.grid.row_count();
  best.dispatches = static_cast<std::uint32_t>(p.chunk_count());
  best.has_timestamps = context_->device_info().compute_timestamps;
  UniqueQueryPool queries;
  if (best.has_timestamps) {
    VkQueryPoolCreateInfo create{};
    create.sType = VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO;
    create.queryType = VK_QUERY_TYPE_TIMESTAMP;
    create.queryCount = 2;
    VkQueryPool pool = VK_NULL_HANDLE;
    VKS_CHECK(vkCreateQueryPool(context_->device(), &create, nullptr, &pool));
    queries = UniqueQueryPool(context_->device(), pool);
  }

  CommandBuffer commands(*context_);
  for (int rep = 0; rep < std::max(repetitions, 1); ++rep) {
    commands.begin();
    const VkCommandBuffer cb = commands.get();
    if (queries) {
      vkCmdResetQueryPool(cb, queries.get(), 0, 2);
      vkCmdWriteTimestamp(cb, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, queries.get(), 0);
    }
    for (std::uint64_t c = 0; c < p.chunk_count(); ++c) {
      const Chunk chunk = p.chunk(c);
      // Every chunk (and repetition) rewrites the one output buffer: order the writes.
      memory_barrier(cb, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                     VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT);
      const layout::EvaluatePush push = p.push_for(chunk);
      pipeline.bind(cb, set, &push);
      vkCmdDispatch(cb, Plan::group_count(chunk), 1, 1);
    }
    if (queries) vkCmdWriteTimestamp(cb, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, queries.get(), 1);
    const auto start = std::chrono::steady_clock::now();
    commands.submit();
    commands.wait();
    const double wall =
        std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count();
    double gpu = 0.0;
    if (queries) {
      std::uint64_t stamps[2] = {0, 0};
      VKS_CHECK(vkGetQueryPoolResults(context_->device(), queries.get(), 0, 2, sizeof(stamps),
                                      stamps, sizeof(std::uint64_t),
                                      VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
      gpu = static_cast<double>(stamps[1] - stamps[0]) * context_->device_info().timestamp_period;
    }
    if (rep == 0 || (best.has_timestamps ? gpu < best.gpu_ns : wall < best.wall_ns)) {
      best.gpu_ns = gpu;
      best.wall_ns = wall;
    }
  }
  return best;
}

}  // namespace vks::gpu

#include "gpu/subdivision/bounded_run.hpp"

#include <algorithm>
#include <cstddef>
#include <cstring>

#include "gpu/commands.hpp"
#include "gpu/context.hpp"
#include "gpu/detail/gather_source.hpp"
#include "gpu/subdivision/pipelines.hpp"

namespace vks::gpu {
namespace {

// The header (and the scan's total, which it holds) to the indirect dispatch, later compute
// passes and the host.
void header_barrier(VkCommandBuffer commands) {
  memory_barrier(commands, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                 VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT |
                     VK_PIPELINE_STAGE_HOST_BIT,
                 VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT |
                     VK_ACCESS_INDIRECT_COMMAND_READ_BIT | VK_ACCESS_HOST_READ_BIT);
}

Buffer uint_buffer(Context& context, std::uint64_t count) {
  return Buffer(context, std::max<VkDeviceSize>(count * sizeof(std::uint32_t), 16),
                VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUse::DeviceLocal);
}

Buffer params_buffer(Context& context, const SubdivisionPlan& plan, std::uint64_t capacity) {
  Buffer buffer(context, sizeof(layout::SubdivideParams), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                MemoryUse::Upload);
  layout::SubdivideParams params = plan.params;
  params.capacity = static_cast<std::uint32_t>(capacity);
  std::memcpy(buffer.mapped(), &params, sizeof(params));
  buffer.flush_host_writes();
  return buffer;
}

}  // namespace

BoundedRun::BoundedRun(Context& context, const SubdivisionPlan& plan,
                       SubdivisionPipelines& pipelines, std::uint64_t capacity)
    : plan_(&plan),
      pipelines_(&pipelines),
      params_(params_buffer(context, plan, capacity)),
      counts_(uint_buffer(context, plan.entries)),
      blocks_(uint_buffer(context, block_count())),
      header_(make_header(context)),
      tables_(pipelines.tables_for(plan)),
      // natural, count, finish, and emit sets for up to three outputs (two stream slots or
      // one resident / timing buffer)
      descriptors_(context, 8, 8 * VKS_EMIT_BINDING_COUNT) {}

std::uint64_t BoundedRun::block_count() const {
  const std::uint32_t run = pipelines_->items_per_invocation();
  return (plan_->entries + run - 1) / run;
}

void BoundedRun::record_counts(VkCommandBuffer commands, GatherSource& gather) {
  source_ = gather.record(commands, descriptors_);
  const ComputePipeline& count = pipelines_->count(*plan_);
  const VkDescriptorSet count_set =
      descriptors_.allocate(count, {{VKS_SUBDIVIDE_BINDING_PARAMS, params_.get()},
                                    {VKS_SUBDIVIDE_BINDING_SOURCE, source_},
                                    {VKS_COUNT_BINDING_COUNTS, counts_.get()},
                                    {VKS_COUNT_BINDING_HEADER, header_.get()},
                                    {VKS_COUNT_BINDING_TABLES, tables_},
                                    {VKS_COUNT_BINDING_BLOCKS, blocks_.get()}});
  layout::SubdividePush push{};
  push.count = static_cast<std::uint32_t>(plan_->entries);
  pipelines_->dispatch(commands, count, count_set, push, plan_->entries);
  compute_barrier(commands);
  // The count pass scanned each block of `run` entries; the blocks' totals remain.
  scan_ = pipelines_->scan().record(commands, blocks_.get(), block_count());
  const ComputePipeline& finish = pipelines_->finish();
  const VkDescriptorSet finish_set =
      descriptors_.allocate(finish, {{VKS_SUBDIVIDE_BINDING_PARAMS, params_.get()},
                                     {VKS_FINISH_BINDING_TOTAL, scan_->total_buffer()},
                                     {VKS_FINISH_BINDING_HEADER, header_.get()}});
  finish.bind(commands, finish_set, nullptr);
  vkCmdDispatch(commands, 1, 1, 1);
  header_barrier(commands);
}

VkDescriptorSet BoundedRun::emit_set(VkBuffer output) {
  for (const auto& [buffer, set] : emit_sets_) {
    if (buffer == output) return set;
  }
  const VkDescriptorSet set = descriptors_.allocate(pipelines_->emit(*plan_),
                                                    {{VKS_SUBDIVIDE_BINDING_PARAMS, params_.get()},
                                                     {VKS_SUBDIVIDE_BINDING_SOURCE, source_},
                                                     {VKS_EMIT_BINDING_OFFSETS, counts_.get()},
                                                     {VKS_EMIT_BINDING_HEADER, header_.get()},
                                                     {VKS_EMIT_BINDING_VERTICES, output},
                                                     {VKS_EMIT_BINDING_TABLES, tables_},
                                                     {VKS_EMIT_BINDING_BLOCKS, blocks_.get()}});
  emit_sets_.emplace_back(output, set);
  return set;
}

void BoundedRun::record_emit(VkCommandBuffer commands, VkBuffer output, std::uint64_t first,
                             std::uint64_t count) {
  layout::SubdividePush push{};
  push.chunk_first = static_cast<std::uint32_t>(first);
  push.chunk_count = static_cast<std::uint32_t>(count);
  push.count = push.chunk_count;
  pipelines_->dispatch(commands, pipelines_->emit(*plan_), emit_set(output), push, count);
}

void BoundedRun::record_indirect_emit(VkCommandBuffer commands, VkBuffer output,
                                      std::uint64_t capacity) {
  const ComputePipeline& emit = pipelines_->emit(*plan_);
  layout::SubdividePush push{};
  push.chunk_count = static_cast<std::uint32_t>(capacity);
  emit.bind(commands, emit_set(output), &push);
  vkCmdDispatchIndirect(commands, header_.get(), offsetof(layout::SubdivideHeader, dispatch_x));
}

}  // namespace vks::gpu

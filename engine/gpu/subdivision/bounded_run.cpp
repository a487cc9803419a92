#include "gpu/subdivision/bounded_run.hpp"

#include <algorithm>
#include <cstddef>
#include <cstring>

#include "gpu/commands.hpp"
#include "gpu/detail/gather_source.hpp"
#include "gpu/detail/vulkan_functions.hpp"
#include "gpu/subdivision/pipelines.hpp"
#include "vkspline/gpu/context.hpp"

namespace vks::gpu {
BoundedRun::BoundedRun(Context& context, const SubdivisionPlan& plan,
                       SubdivisionPipelines& pipelines, std::uint64_t capacity, bool own_tables)
    : plan_(&plan),
      pipelines_(&pipelines),
      params_(make_params(context, plan, capacity)),
      counts_(make_uint_buffer(context, plan.entries)),
      blocks_(make_uint_buffer(context, block_count())),
      header_(make_header(context)),
      own_tables_(own_tables ? make_tables(context, plan) : Buffer()),
      tables_(own_tables ? own_tables_.get() : pipelines.tables_for(plan)),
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
  pipelines_->record_finish(commands, descriptors_, params_.get(), scan_->total_buffer(),
                            header_.get());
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

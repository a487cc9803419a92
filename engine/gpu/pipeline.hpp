// A compute pipeline whose set 0 is `binding_count` storage buffers (bindings 0..count-1)
// and whose push constants are one block of `push_constant_bytes`; plus the descriptor sets
// that bind buffers to it.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <initializer_list>
#include <span>

#include "gpu/unique.hpp"

namespace vks::gpu {

class Context;

class ComputePipeline {
 public:
  // `specialization` gives the values of constant_id 0, 1, ... (32-bit each).
  ComputePipeline(Context& context, std::span<const std::uint32_t> spirv,
                  std::uint32_t binding_count, std::uint32_t push_constant_bytes,
                  std::span<const std::uint32_t> specialization = {});

  VkPipeline get() const { return pipeline_.get(); }
  VkPipelineLayout layout() const { return layout_.get(); }
  VkDescriptorSetLayout set_layout() const { return set_layout_.get(); }
  std::uint32_t binding_count() const { return binding_count_; }

  // Binds the pipeline and `set`, and pushes `push` (push_constant_bytes of it).
  void bind(VkCommandBuffer commands, VkDescriptorSet set, const void* push) const;

 private:
  UniqueDescriptorSetLayout set_layout_;
  UniquePipelineLayout layout_;
  UniquePipeline pipeline_;
  std::uint32_t binding_count_ = 0;
  std::uint32_t push_bytes_ = 0;
};

// A pool of storage-buffer descriptor sets; freed together when the pool goes.
class DescriptorPool {
 public:
  DescriptorPool(Context& context, std::uint32_t max_sets, std::uint32_t max_buffers);
  // A set of `pipeline`'s layout with buffers[i] (whole range) at binding i.
  VkDescriptorSet allocate(const ComputePipeline& pipeline,
                           std::initializer_list<VkBuffer> buffers);

 private:
  VkDevice device_;
  UniqueDescriptorPool pool_;
};

}  // namespace vks::gpu

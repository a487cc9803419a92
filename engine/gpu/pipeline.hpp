// A compute pipeline whose set 0 is `binding_count` storage buffers (bindings 0..count-1)
// and whose push constants are one block of `push_constant_bytes`; plus the descriptor sets
// that bind buffers to it, binding by binding, by the names spline_layout.h gives them.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <initializer_list>
#include <span>
#include <vector>

#include "vkspline/gpu/unique.hpp"

namespace vks::gpu {

class Context;

UniqueShaderModule make_shader_module(VkDevice device, std::span<const std::uint32_t> spirv);

// A descriptor set layout of `count` descriptors of `type`, one at each binding 0..count-1,
// that `stages` see.
UniqueDescriptorSetLayout make_set_layout(VkDevice device, VkDescriptorType type,
                                          std::uint32_t count, VkShaderStageFlags stages);

// A pipeline layout of the one set `set_layout` and, with push_bytes > 0, one push-constant
// block of that size that `push_stages` see.
UniquePipelineLayout make_pipeline_layout(VkDevice device, VkDescriptorSetLayout set_layout,
                                          VkShaderStageFlags push_stages = 0,
                                          std::uint32_t push_bytes = 0);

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

// One storage buffer of a descriptor set: which binding (a VKS_*_BINDING_* name), the buffer
// and the range of it the shader sees.
struct BufferBinding {
  std::uint32_t binding = 0;
  VkBuffer buffer = VK_NULL_HANDLE;
  VkDeviceSize offset = 0;
  VkDeviceSize range = VK_WHOLE_SIZE;
};

// A pool of descriptor sets; freed together when the pool goes.
class DescriptorPool {
 public:
  // Room for `max_sets` sets of `max_buffers` storage buffers in all.
  DescriptorPool(Context& context, std::uint32_t max_sets, std::uint32_t max_buffers);
  // Room for `max_sets` sets of any descriptor types (uniform buffers, images for a UI).
  DescriptorPool(Context& context, std::uint32_t max_sets,
                 std::span<const VkDescriptorPoolSize> sizes,
                 VkDescriptorPoolCreateFlags flags = 0);
  // Room for `sets` sets of each pipeline's layout.
  DescriptorPool(Context& context, std::initializer_list<const ComputePipeline*> pipelines,
                 std::uint32_t sets = 1);
  // A set of `pipeline`'s layout with every binding given exactly once (else Error(Internal):
  // a binding left out or written twice is a bug, never a default).
  VkDescriptorSet allocate(const ComputePipeline& pipeline,
                           std::initializer_list<BufferBinding> bindings);
  // The same for any set layout of `binding_count` buffer bindings of one `type`.
  VkDescriptorSet allocate(VkDescriptorSetLayout layout, std::uint32_t binding_count,
                           std::span<const BufferBinding> bindings,
                           VkDescriptorType type = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
  VkDescriptorPool get() const { return pool_.get(); }

 private:
  VkDevice device_;
  UniqueDescriptorPool pool_;
  // What allocate() may still take: sets, and descriptors of each type.
  std::uint32_t sets_left_ = 0;
  std::vector<VkDescriptorPoolSize> sizes_left_;
};

}  // namespace vks::gpu

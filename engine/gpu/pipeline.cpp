#include "gpu/pipeline.hpp"

#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "gpu/context.hpp"
#include "gpu/error.hpp"

namespace vks::gpu {

ComputePipeline::ComputePipeline(Context& context, std::span<const std::uint32_t> spirv,
                                 std::uint32_t binding_count, std::uint32_t push_constant_bytes,
                                 std::span<const std::uint32_t> specialization)
    : binding_count_(binding_count), push_bytes_(push_constant_bytes) {
  const VkDevice device = context.device();

  std::vector<VkDescriptorSetLayoutBinding> bindings(binding_count);
  for (std::uint32_t i = 0; i < binding_count; ++i) {
    bindings[i].binding = i;
    bindings[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    bindings[i].descriptorCount = 1;
    bindings[i].stageFlags = VK_SHADER_STAGE_COMPUTE_BIT;
  }
  VkDescriptorSetLayoutCreateInfo set{};
  set.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO;
  set.bindingCount = binding_count;
  set.pBindings = bindings.data();
  VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
  VKS_CHECK(vkCreateDescriptorSetLayout(device, &set, nullptr, &set_layout));
  set_layout_ = UniqueDescriptorSetLayout(device, set_layout);

  const VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, push_constant_bytes};
  VkPipelineLayoutCreateInfo layout{};
  layout.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO;
  layout.setLayoutCount = 1;
  layout.pSetLayouts = &set_layout;
  layout.pushConstantRangeCount = push_constant_bytes > 0 ? 1 : 0;
  layout.pPushConstantRanges = &range;
  VkPipelineLayout pipeline_layout = VK_NULL_HANDLE;
  VKS_CHECK(vkCreatePipelineLayout(device, &layout, nullptr, &pipeline_layout));
  layout_ = UniquePipelineLayout(device, pipeline_layout);

  VkShaderModuleCreateInfo module{};
  module.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO;
  module.codeSize = spirv.size_bytes();
  module.pCode = spirv.data();
  VkShaderModule shader = VK_NULL_HANDLE;
  VKS_CHECK(vkCreateShaderModule(device, &module, nullptr, &shader));
  const UniqueShaderModule shader_owner(device, shader);  // only needed until the pipeline exists

  std::vector<VkSpecializationMapEntry> entries(specialization.size());
  for (std::uint32_t i = 0; i < entries.size(); ++i) {
    entries[i] = {i, i * static_cast<std::uint32_t>(sizeof(std::uint32_t)), sizeof(std::uint32_t)};
  }
  VkSpecializationInfo spec{};
  spec.mapEntryCount = static_cast<std::uint32_t>(entries.size());
  spec.pMapEntries = entries.data();
  spec.dataSize = specialization.size_bytes();
  spec.pData = specialization.data();

  VkComputePipelineCreateInfo create{};
  create.sType = VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO;
  create.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
  create.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  create.stage.module = shader;
  create.stage.pName = "main";
  create.stage.pSpecializationInfo = specialization.empty() ? nullptr : &spec;
  create.layout = pipeline_layout;
  VkPipeline pipeline = VK_NULL_HANDLE;
  VKS_CHECK(vkCreateComputePipelines(device, VK_NULL_HANDLE, 1, &create, nullptr, &pipeline));
  pipeline_ = UniquePipeline(device, pipeline);
}

void ComputePipeline::bind(VkCommandBuffer commands, VkDescriptorSet set, const void* push) const {
  vkCmdBindPipeline(commands, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_.get());
  vkCmdBindDescriptorSets(commands, VK_PIPELINE_BIND_POINT_COMPUTE, layout_.get(), 0, 1, &set, 0,
                          nullptr);
  if (push_bytes_ > 0) {
    vkCmdPushConstants(commands, layout_.get(), VK_SHADER_STAGE_COMPUTE_BIT, 0, push_bytes_, push);
  }
}

DescriptorPool::DescriptorPool(Context& context, std::uint32_t max_sets, std::uint32_t max_buffers)
    : DescriptorPool(context, max_sets,
                     std::array{VkDescriptorPoolSize{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                                                     std::max(max_buffers, 1u)}}) {}

DescriptorPool::DescriptorPool(Context& context, std::uint32_t max_sets,
                               std::span<const VkDescriptorPoolSize> sizes,
                               VkDescriptorPoolCreateFlags flags)
    : device_(context.device()) {
  VkDescriptorPoolCreateInfo create{};
  create.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
  create.flags = flags;
  create.maxSets = max_sets;
  create.poolSizeCount = static_cast<std::uint32_t>(sizes.size());
  create.pPoolSizes = sizes.data();
  VkDescriptorPool pool = VK_NULL_HANDLE;
  VKS_CHECK(vkCreateDescriptorPool(device_, &create, nullptr, &pool));
  pool_ = UniqueDescriptorPool(device_, pool);
}

namespace {

std::uint32_t bindings_of(std::initializer_list<const ComputePipeline*> pipelines) {
  std::uint32_t buffers = 0;
  for (const ComputePipeline* pipeline : pipelines) buffers += pipeline->binding_count();
  return buffers;
}

}  // namespace

DescriptorPool::DescriptorPool(Context& context,
                               std::initializer_list<const ComputePipeline*> pipelines,
                               std::uint32_t sets)
    : DescriptorPool(context, sets * static_cast<std::uint32_t>(pipelines.size()),
                     sets * bindings_of(pipelines)) {}

VkDescriptorSet DescriptorPool::allocate(const ComputePipeline& pipeline,
                                         std::initializer_list<BufferBinding> bindings) {
  return allocate(pipeline.set_layout(), pipeline.binding_count(),
                  std::span<const BufferBinding>(bindings.begin(), bindings.size()));
}

VkDescriptorSet DescriptorPool::allocate(VkDescriptorSetLayout layout, std::uint32_t binding_count,
                                         std::span<const BufferBinding> bindings,
                                         VkDescriptorType type) {
  std::vector<VkDescriptorBufferInfo> infos(binding_count);
  std::vector<bool> seen(binding_count, false);
  for (const BufferBinding& b : bindings) {
    if (b.binding >= binding_count || seen[b.binding]) {
      throw Error(ErrorCode::Internal, "descriptor binding " + std::to_string(b.binding) +
                                           (b.binding >= binding_count ? " is outside the layout"
                                                                       : " is written twice"));
    }
    seen[b.binding] = true;
    infos[b.binding] = {b.buffer, b.offset, b.range};
  }
  if (bindings.size() != binding_count) {
    throw Error(ErrorCode::Internal, "a descriptor set of " + std::to_string(binding_count) +
                                         " bindings was given " + std::to_string(bindings.size()));
  }
  VkDescriptorSetAllocateInfo allocate{};
  allocate.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
  allocate.descriptorPool = pool_.get();
  allocate.descriptorSetCount = 1;
  allocate.pSetLayouts = &layout;
  VkDescriptorSet set = VK_NULL_HANDLE;
  VKS_CHECK(vkAllocateDescriptorSets(device_, &allocate, &set));

  std::vector<VkWriteDescriptorSet> writes(binding_count);
  for (std::uint32_t i = 0; i < binding_count; ++i) {
    writes[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
    writes[i].dstSet = set;
    writes[i].dstBinding = i;
    writes[i].descriptorCount = 1;
    writes[i].descriptorType = type;
    writes[i].pBufferInfo = &infos[i];
  }
  vkUpdateDescriptorSets(device_, binding_count, writes.data(), 0, nullptr);
  return set;
}

}  // namespace vks::gpu

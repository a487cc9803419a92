#include "gpu/pipeline.hpp"

#include <stdexcept>
#include <vector>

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
    : device_(context.device()) {
  const VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, max_buffers};
  VkDescriptorPoolCreateInfo create{};
  create.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
  create.maxSets = max_sets;
  create.poolSizeCount = 1;
  create.pPoolSizes = &size;
  VkDescriptorPool pool = VK_NULL_HANDLE;
  VKS_CHECK(vkCreateDescriptorPool(device_, &create, nullptr, &pool));
  pool_ = UniqueDescriptorPool(device_, pool);
}

VkDescriptorSet DescriptorPool::allocate(const ComputePipeline& pipeline,
                                         std::initializer_list<VkBuffer> buffers) {
  if (buffers.size() != pipeline.binding_count()) {
    throw std::logic_error("DescriptorPool::allocate: buffer count differs from the layout's");
  }
  VkDescriptorSetLayout layout = pipeline.set_layout();
  VkDescriptorSetAllocateInfo allocate{};
  allocate.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
  allocate.descriptorPool = pool_.get();
  allocate.descriptorSetCount = 1;
  allocate.pSetLayouts = &layout;
  VkDescriptorSet set = VK_NULL_HANDLE;
  VKS_CHECK(vkAllocateDescriptorSets(device_, &allocate, &set));

  std::vector<VkDescriptorBufferInfo> infos;
  for (VkBuffer buffer : buffers) infos.push_back({buffer, 0, VK_WHOLE_SIZE});
  std::vector<VkWriteDescriptorSet> writes(infos.size());
  for (std::uint32_t i = 0; i < writes.size(); ++i) {
    writes[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
    writes[i].dstSet = set;
    writes[i].dstBinding = i;
    writes[i].descriptorCount = 1;
    writes[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    writes[i].pBufferInfo = &infos[i];
  }
  vkUpdateDescriptorSets(device_, static_cast<std::uint32_t>(writes.size()), writes.data(), 0,
                         nullptr);
  return set;
}

}  // namespace vks::gpu

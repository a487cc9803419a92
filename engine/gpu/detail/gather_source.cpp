#include "gpu/detail/gather_source.hpp"

#include "gpu/natural_solver.hpp"
#include "vkspline/gpu/resident_curve.hpp"
#include "vkspline/gpu/resident_pieces.hpp"

namespace vks::gpu {

GatherSource::~GatherSource() {
  if (!kept_ && source_->natural()) source_->curve().natural_cache().closed.reset();
}

VkBuffer GatherSource::record(VkCommandBuffer commands, DescriptorPool& descriptors) {
  if (buffer_ != VK_NULL_HANDLE) return buffer_;
  if (source_->is_pieces()) {
    buffer_ = source_->pieces().pieces_buffer();
  } else if (source_->natural()) {
    buffer_ = natural_->prepare(commands, source_->curve(), source_->closed(), descriptors);
  } else {
    buffer_ = source_->curve().points_buffer();
  }
  return buffer_;
}

}  // namespace vks::gpu

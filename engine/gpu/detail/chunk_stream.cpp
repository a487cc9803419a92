#include "gpu/detail/chunk_stream.hpp"

#include <algorithm>

#include "gpu/commands.hpp"
#include "gpu/detail/stage.hpp"
#include "gpu/detail/vulkan_functions.hpp"
#include "vkspline/gpu/buffer.hpp"
#include "vkspline/gpu/context.hpp"
#include "vkspline/gpu/memory.hpp"

namespace vks::gpu {

namespace {
constexpr VkDeviceSize kDefaultChunkBytes = VkDeviceSize{64} << 20;
}  // namespace

VkDeviceSize stream_chunk_bytes(const Context& context, VkDeviceSize requested) {
  VkDeviceSize bytes = requested;
  if (bytes == 0) {
    bytes = kDefaultChunkBytes;
    const VkPhysicalDeviceMemoryProperties& memory = context.memory_properties();
    for (std::uint32_t h = 0; h < memory.memoryHeapCount; ++h) {
      bytes = std::min<VkDeviceSize>(bytes, memory.memoryHeaps[h].size / 8);
    }
  }
  return std::min<VkDeviceSize>(bytes, context.limits().maxStorageBufferRange);
}

bool direct_readback(const Context& context, bool force_staged) {
  const MemoryTypeChoice device_local =
      choose_memory_type(context.memory_properties(), ~0u, MemoryUse::DeviceLocal);
  constexpr VkMemoryPropertyFlags kDirect =
      VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_CACHED_BIT;
  return !force_staged && (device_local.flags & kDirect) == kDirect;
}

struct ChunkStream::Slot {
  Buffer output;           // what the pass writes (the host reads it when direct)
  Buffer readback;         // host-cached copy target (staged only)
  CommandBuffer commands;  // declared last: destroyed first, waiting for its work
  std::uint64_t chunk = 0;
  VkDeviceSize bytes = 0;

  Slot(Context& context, VkDeviceSize size, bool direct)
      : output(context, size,
               VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | (direct ? 0 : VK_BUFFER_USAGE_TRANSFER_SRC_BIT),
               direct ? MemoryUse::Readback : MemoryUse::DeviceLocal),
        readback(
            direct ? Buffer()
                   : Buffer(context, size, VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUse::Readback)),
        commands(context) {}
};

ChunkStream::ChunkStream(Context& context, VkDeviceSize slot_bytes, std::uint64_t chunks,
                         bool direct)
    : chunks_(chunks), direct_(direct) {
  for (std::uint64_t s = 0; s < std::min<std::uint64_t>(chunks, 2); ++s) {
    slots_.push_back(std::make_unique<Slot>(context, slot_bytes, direct));
  }
}

ChunkStream::~ChunkStream() = default;

void ChunkStream::deliver(Slot& slot, const Deliver& to) {
  const detail::Stage stage("reading back chunk", slot.chunk, chunks_);
  slot.commands.wait();
  const Buffer& host = direct_ ? slot.output : slot.readback;
  host.invalidate_for_host_reads();
  to(host.mapped(), slot.bytes, slot.chunk);
}

void ChunkStream::run(const Record& record, const Deliver& deliver_to) {
  for (std::uint64_t c = 0; c < chunks_; ++c) {
    Slot& slot = *slots_[c % 2];  // its previous chunk (c - 2) was delivered last round
    record_and_submit(slot, record, c);
    if (c > 0) deliver(*slots_[(c - 1) % 2], deliver_to);
  }
  if (chunks_ > 0) deliver(*slots_[(chunks_ - 1) % 2], deliver_to);
}

void ChunkStream::record_and_submit(Slot& slot, const Record& record, std::uint64_t c) {
  const detail::Stage stage("chunk", c, chunks_);
  slot.commands.begin();
  const VkCommandBuffer cb = slot.commands.get();
  // Write-after-read: this slot's previous copy (or host read, which the fence ordered)
  // is done before the pass writes again.
  vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0,
                       0, nullptr, 0, nullptr, 0, nullptr);
  slot.chunk = c;
  slot.bytes = record(cb, slot.output.get(), c % 2, c);
  if (direct_) {
    memory_barrier(cb, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                   VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
  } else {
    memory_barrier(cb, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                   VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
    if (slot.bytes > 0) {
      const VkBufferCopy copy{0, 0, slot.bytes};
      vkCmdCopyBuffer(cb, slot.output.get(), slot.readback.get(), 1, &copy);
    }
    memory_barrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                   VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
  }
  slot.commands.submit();
}

}  // namespace vks::gpu

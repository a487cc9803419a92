// The double-buffered chunk readback that the streaming passes share (gpu::Evaluator's
// samples, gpu::Subdivider's vertices): the GPU fills one slot while the caller reads the
// other, so host memory stays within two chunks whatever the output's size. Internal to
// engine/gpu.
#pragma once

#include <vulkan/vulkan.h>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

namespace vks::gpu {

class Context;

// The largest output chunk of a streaming pass: `requested` bytes, or where that is 0,
// min(64 MiB, 1/8 of the smallest memory heap: two chunks in flight, each a device buffer and
// a readback buffer, stay well inside a small BAR or UMA heap); never more than
// maxStorageBufferRange.
VkDeviceSize stream_chunk_bytes(const Context& context, VkDeviceSize requested);

// Whether a pass may write straight into the memory the host reads: where device-local memory
// is also host-visible and cached (lavapipe, UMA GPUs) a copy would only double the memory
// traffic. `force_staged` always copies (tests exercise both paths).
bool direct_readback(const Context& context, bool force_staged);

class ChunkStream {
 public:
  // Records chunk `chunk` into `commands`: work that writes its output into `output` from
  // offset 0 (after an execution barrier that orders it after the slot's previous use).
  // Returns the bytes of that output the host reads. `slot` (0 or 1) lets the caller keep
  // per-slot state such as descriptor sets.
  using Record = std::function<VkDeviceSize(VkCommandBuffer commands, VkBuffer output,
                                            std::size_t slot, std::uint64_t chunk)>;
  // Hands chunk `chunk`'s bytes to the caller; they are valid only during the call.
  using Deliver =
      std::function<void(const std::byte* data, VkDeviceSize bytes, std::uint64_t chunk)>;

  // Up to two slots of `slot_bytes` each (one when there is a single chunk). Staged slots
  // compute into device-local memory and copy to a host-cached buffer.
  ChunkStream(Context& context, VkDeviceSize slot_bytes, std::uint64_t chunks, bool direct);
  ~ChunkStream();
  ChunkStream(const ChunkStream&) = delete;
  ChunkStream& operator=(const ChunkStream&) = delete;

  // Every chunk in order: chunk c is recorded and submitted, then chunk c - 1 delivered while
  // the GPU computes c. Errors name the chunk ("chunk 2 of 3", "reading back chunk 2 of 3")
  // inside the caller's stage (detail/stage.hpp).
  void run(const Record& record, const Deliver& deliver);

 private:
  struct Slot;
  void record_and_submit(Slot& slot, const Record& record, std::uint64_t chunk);
  void deliver(Slot& slot, const Deliver& to);
  std::uint64_t chunks_ = 0;
  bool direct_ = false;
  std::vector<std::unique_ptr<Slot>> slots_;
};

}  // namespace vks::gpu

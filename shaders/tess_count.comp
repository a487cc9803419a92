#version 460
// The tessellator's count pass: one workgroup per batch of VKS_TESS_BATCH_SEGMENTS segments.
//
// Reads:  source[], params
// Writes: segments[k] = (n_k, first capture slot of k inside its batch)
//         batches[b]  = the batch's indirect draw (4 vertices a segment; as many instances as
//                       its longest segment needs pieces), its slot count and largest n_k
//
// The control shaders compute n_k again with the same code; this pass exists for what a
// control shader cannot know: where each segment's vertices go in the capture buffer (a scan
// over segments) and how many instances (pieces) a draw needs, so that any level is honoured
// without a host round trip.
#extension GL_GOOGLE_include_directive : require
#include "tess_common.glsl"

layout(local_size_x = VKS_TESS_BATCH_SEGMENTS) in;

layout(std430, set = 0, binding = VKS_TESS_BINDING_SEGMENTS) writeonly buffer Segments {
  TessSegment segments[];
};
layout(std430, set = 0, binding = VKS_TESS_BINDING_BATCHES) writeonly buffer Batches {
  TessBatch batches[];
};

shared uint slots[VKS_TESS_BATCH_SEGMENTS];
shared uint pieces[VKS_TESS_BATCH_SEGMENTS];
shared uint counts[VKS_TESS_BATCH_SEGMENTS];

void main() {
  const uint k = gl_GlobalInvocationID.x;
  const uint lane = gl_LocalInvocationID.x;
  uint n = 0u;
  if (k < params.segment_count) {
    vec3 g[4];
    gather(k, g);
    float speed[VKS_SPEED_BOUND_PIECES];
    n = segment_count(g, speed);
  }
  slots[lane] = k < params.segment_count ? n + 1u : 0u;  // vertices i = 0..n
  pieces[lane] = k < params.segment_count ? segment_pieces(n) : 0u;
  counts[lane] = n;
  barrier();

  // 64 entries: a serial scan by one lane is as fast as a parallel one here, and plainly
  // deterministic.
  if (lane == 0u) {
    uint offset = 0u;
    uint most_pieces = 0u;
    uint most_lines = 0u;
    for (uint i = 0u; i < VKS_TESS_BATCH_SEGMENTS; ++i) {
      const uint slot_count = slots[i];
      slots[i] = offset;
      offset += slot_count;
      most_pieces = max(most_pieces, pieces[i]);
      most_lines = max(most_lines, counts[i]);
    }
    const uint first = gl_WorkGroupID.x * VKS_TESS_BATCH_SEGMENTS;
    const uint in_batch = min(VKS_TESS_BATCH_SEGMENTS, params.segment_count - first);
    TessBatch batch;
    batch.vertex_count = 4u * in_batch;
    batch.instance_count = most_pieces;
    batch.first_vertex = 4u * first;
    batch.first_instance = 0u;
    batch.slot_count = offset;
    batch.max_count = most_lines;
    batch.errors = known_mode(params.mode) ? 0u : VKS_SUBDIVIDE_ERROR_UNKNOWN_MODE;
    batch.pad1 = 0u;
    batches[gl_WorkGroupID.x] = batch;
  }
  barrier();
  if (k < params.segment_count) segments[k] = TessSegment(n, slots[lane]);
}

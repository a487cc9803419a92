#version 460
// The ceiling of evaluate.comp: the same dispatch shape, run length, push constants and
// output layout, but no gather and no cubic, only the stores. Timing both in one process
// (Evaluator::time_dispatch) shows how far the evaluation is from the cost of writing.
#extension GL_GOOGLE_include_directive : require
#include "spline_layout.h"

layout(local_size_x = VKS_WORKGROUP_SIZE) in;
layout(constant_id = VKS_SPEC_SAMPLES_PER_INVOCATION) const uint kRun = VKS_SAMPLES_PER_INVOCATION;

// Bound like evaluate.comp's so both share one pipeline layout and descriptor set; unread.
layout(std430, set = 0, binding = VKS_EVALUATE_BINDING_SOURCE) readonly buffer Source {
  vec4 source[];
};
layout(std430, set = 0, binding = VKS_EVALUATE_BINDING_SAMPLES) writeonly buffer Samples {
  GpuSample samples[];
};
layout(push_constant) uniform Push { EvaluatePush pc; };

void main() {
  const uint local_run = pc.first_run + gl_GlobalInvocationID.x;
  if (gl_GlobalInvocationID.x >= pc.invocation_count) return;
  const uint local_segment = local_run / pc.runs_per_segment;
  const uint run = local_run - local_segment * pc.runs_per_segment;
  const uint segment = pc.first_segment + local_segment;

  const uint n_samples = pc.samples_per_segment;
  const uint j_begin = run * kRun;
  uint j_end = min(j_begin + kRun, n_samples);
  if (segment == pc.final_segment && j_end == n_samples) j_end += 1;

  uint row = local_segment * n_samples + j_begin - pc.first_run * kRun;
  const float s = float(segment);
  for (uint j = j_begin; j < j_end; ++j, ++row) {
    const float u = float(j) * pc.inv_samples;
    samples[row].position[0] = u;
    samples[row].position[1] = u;
    samples[row].position[2] = u;
    samples[row].derivative[0] = s;
    samples[row].derivative[1] = s;
    samples[row].derivative[2] = s;
  }
}

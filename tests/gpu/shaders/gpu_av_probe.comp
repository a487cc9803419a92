// The probe of tests/gpu/gpu_assisted_validation_test.cpp: writes values[index], an index the
// test puts past the end of the buffer it binds. Only ever dispatched under GPU-assisted
// validation, whose instrumentation skips the write and reports it.
#version 450
layout(local_size_x = 1) in;
layout(std430, set = 0, binding = 0) buffer Values {
  uint values[];
};
layout(push_constant) uniform Push {
  uint index;
};
void main() {
  values[index] = 1u;
}

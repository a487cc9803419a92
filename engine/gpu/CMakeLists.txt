# engine_gpu: the Vulkan backend (devices, memory, pipelines and the spline passes).
find_package(Vulkan REQUIRED)

add_library(engine_gpu STATIC
  buffer.cpp
  commands.cpp
  context.cpp
  curve_source.cpp
  error.cpp
  evaluator.cpp
  graphics.cpp
  memory.cpp
  natural_solver.cpp
  pipeline.cpp
  resident_curve.cpp
  resident_pieces.cpp
  scan.cpp
  shader_binaries.cpp
  subdivider.cpp
  tessellator.cpp
  # internal plumbing the passes share (not part of the public API)
  detail/chunk_stream.cpp
  detail/float_params.cpp
  detail/gather_source.cpp
  detail/subdivision_modes.cpp
  detail/timestamps.cpp
  # gpu::Subdivider by role: planning, the pipeline cache, the bounded and recursive runs
  subdivision/bounded_run.cpp
  subdivision/pipelines.cpp
  subdivision/plan.cpp
  subdivision/recursive_run.cpp
  # gpu::Tessellator's planning
  tessellation/plan.cpp
)
target_include_directories(engine_gpu PUBLIC ${PROJECT_SOURCE_DIR}/engine)
target_link_libraries(engine_gpu
  PUBLIC engine_core Vulkan::Vulkan vkspline_shaders
  PRIVATE vkspline_warnings)

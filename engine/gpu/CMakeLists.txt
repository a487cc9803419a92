# engine_gpu: the Vulkan backend (devices, memory, pipelines and the spline passes).
find_package(Vulkan REQUIRED)

add_library(engine_gpu STATIC
  buffer.cpp
  commands.cpp
  context.cpp
  error.cpp
  evaluator.cpp
  graphics.cpp
  memory.cpp
  natural_solver.cpp
  pipeline.cpp
  resident_curve.cpp
  resident_pieces.cpp
  scan.cpp
  subdivider.cpp
  shader_binaries.cpp
  tessellator.cpp
)
target_include_directories(engine_gpu PUBLIC ${PROJECT_SOURCE_DIR}/engine)
target_link_libraries(engine_gpu
  PUBLIC engine_core Vulkan::Vulkan vkspline_shaders
  PRIVATE vkspline_warnings)

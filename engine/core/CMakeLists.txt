# engine_core: the mathematics and the reference. GLM and the standard library only: never
# Vulkan (tests/core/core_has_no_vulkan checks the sources).
add_library(engine_core STATIC
  basis.cpp
  catmull_rom_param.cpp
  continuity.cpp
  conversion.cpp
  error.cpp
  fast_eval.cpp
  json_lines.cpp
  lagrange.cpp
  nurbs.cpp
  rational_subdivision.cpp
  reference.cpp
  repeated_points.cpp
  ride.cpp
  spline.cpp
  subdivision.cpp
  track.cpp
  track_classic.cpp
  track_json_reader.cpp
  track_json_writer.cpp
  track_schema.cpp
  track_text.cpp
  tridiagonal.cpp
)
target_include_directories(engine_core PUBLIC ${PROJECT_SOURCE_DIR}/engine)
target_include_directories(engine_core PRIVATE ${PROJECT_SOURCE_DIR}/shaders/shared)
target_link_libraries(engine_core PUBLIC glm::glm PRIVATE nlohmann_json::nlohmann_json
                      vkspline_warnings)

# engine_core: the mathematics and the reference. GLM and the standard library only: never
# Vulkan (tests/core/core_has_no_vulkan checks the sources).
add_library(engine_core STATIC
  basis.cpp
  catmull_rom_param.cpp
  continuity.cpp
  conversion.cpp
  error.cpp
  fast_eval.cpp
  lagrange.cpp
  nurbs.cpp
  rational_subdivision.cpp
  reference.cpp
  ride.cpp
  spline.cpp
  subdivision.cpp
  track_io.cpp
  tridiagonal.cpp
)
target_include_directories(engine_core PUBLIC ${PROJECT_SOURCE_DIR}/engine)
target_include_directories(engine_core PRIVATE ${PROJECT_SOURCE_DIR}/shaders/shared)
target_link_libraries(engine_core PUBLIC glm::glm PRIVATE nlohmann_json::nlohmann_json
                      vkspline_warnings)

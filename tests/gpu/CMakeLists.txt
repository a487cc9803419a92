# gpu_tests: the Vulkan backend against the double reference, under the validation layer
# with synchronization validation (any validation message fails the test). Without a Vulkan
# device the tests skip, except when CI=true, where they fail.
file(GLOB VKSPLINE_GPU_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(gpu_tests ${VKSPLINE_GPU_TEST_SOURCES})
target_link_libraries(gpu_tests PRIVATE vkspline::gpu vkspline_internal vkspline_shaders Vulkan::Vulkan GTest::gtest_main vkspline_warnings ${CMAKE_DL_LIBS})
target_include_directories(gpu_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(gpu_tests PRIVATE
  VKS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  VKS_USC_TRACKS="${VKSPLINE_USC_TRACKS}")
gtest_discover_tests(gpu_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# The shaders only the tests dispatch (a probe that GPU-assisted validation is on).
include(${PROJECT_SOURCE_DIR}/cmake/VksEmbedShaders.cmake)
vks_embed_shaders(gpu_test_shaders SOURCES shaders/gpu_av_probe.comp)
target_link_libraries(gpu_tests PRIVATE gpu_test_shaders)

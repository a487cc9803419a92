# The examples: programs that use vkspline the way another project does, through the public
# headers and the vkspline::core / vkspline::gpu targets only. This folder builds both inside
# the vkspline tree (VKSPLINE_BUILD_EXAMPLES) and on its own against an installed package:
#
#   cmake -S examples -B build/examples -DCMAKE_PREFIX_PATH=/where/vkspline/is/installed
cmake_minimum_required(VERSION 3.25)
project(vkspline_examples LANGUAGES CXX)

if(NOT TARGET vkspline::core)
  find_package(vkspline 0.2 CONFIG REQUIRED)
endif()

# core_only: the CPU reference and track I/O, no Vulkan anywhere.
add_executable(core_only core_only/main.cpp)
target_link_libraries(core_only PRIVATE vkspline::core)

if(TARGET vkspline::gpu)
  # sample_curve: a track evaluated on the GPU, rows printed.
  add_executable(sample_curve sample_curve/main.cpp)
  target_link_libraries(sample_curve PRIVATE vkspline::gpu)

  # render_curve: the application's own Vulkan device and graphics pipeline; the engine
  # subdivides into the application's vertex buffer and writes the indirect draw. The
  # application links the Vulkan loader itself (vkspline loads it at run time either way) and
  # compiles its own two shaders.
  find_package(Vulkan REQUIRED)
  find_program(VKSPLINE_EXAMPLES_GLSLANG glslangValidator REQUIRED
               DOC "glslangValidator (Debian package glslang-tools)")
  set(render_shader_dir ${CMAKE_CURRENT_BINARY_DIR}/render_curve_shaders)
  file(MAKE_DIRECTORY ${render_shader_dir})
  set(render_shader_headers)
  foreach(stage vert frag)
    set(source ${CMAKE_CURRENT_SOURCE_DIR}/render_curve/line.${stage})
    set(header ${render_shader_dir}/line_${stage}.h)
    add_custom_command(OUTPUT ${header}
      COMMAND ${VKSPLINE_EXAMPLES_GLSLANG} --target-env vulkan1.2 --vn kLine_${stage}
              -o ${header} ${source}
      MAIN_DEPENDENCY ${source} VERBATIM)
    list(APPEND render_shader_headers ${header})
  endforeach()
  add_executable(render_curve render_curve/main.cpp render_curve/png.cpp
                              ${render_shader_headers})
  target_include_directories(render_curve PRIVATE ${render_shader_dir})
  target_link_libraries(render_curve PRIVATE vkspline::gpu Vulkan::Vulkan)
endif()

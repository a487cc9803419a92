# vks_embed_shaders(<target> SOURCES <shader>... INCLUDE_DIRS <dir>...)
#
# Compiles each GLSL shader to SPIR-V at build time and embeds it as a C header, so the
# binaries need no shader files at run time. For shader `evaluate.comp` the header is
# <build>/shaders/spirv/evaluate_comp.h, holding `const uint32_t kEvaluateComp[]`. Each
# compile also runs the SPIRV-Tools validator (glslang's --spirv-val), and writes a depfile,
# so editing an included header rebuilds the shaders that include it. Outputs live only in
# the build tree. <target> is an INTERFACE library exposing the generated include folder.
find_program(VKSPLINE_GLSLANG glslangValidator REQUIRED
             DOC "glslangValidator (Debian package glslang-tools)")

function(vks_embed_shaders target)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "" "SOURCES;INCLUDE_DIRS")
  set(include_root ${CMAKE_CURRENT_BINARY_DIR}/include)
  set(out_dir ${include_root}/spirv)
  file(MAKE_DIRECTORY ${out_dir})

  set(include_flags)
  foreach(dir IN LISTS ARG_INCLUDE_DIRS)
    list(APPEND include_flags -I${dir})
  endforeach()

  set(headers)
  foreach(source IN LISTS ARG_SOURCES)
    get_filename_component(source_abs ${source} ABSOLUTE)
    get_filename_component(file_name ${source} NAME)
    string(REPLACE "." "_" stem ${file_name})  # evaluate.comp -> evaluate_comp
    # kEvaluateComp: the project's constant style.
    string(REGEX MATCHALL "[A-Za-z0-9]+" words ${stem})
    set(symbol k)
    foreach(word IN LISTS words)
      string(SUBSTRING ${word} 0 1 head)
      string(SUBSTRING ${word} 1 -1 tail)
      string(TOUPPER ${head} head)
      string(APPEND symbol ${head}${tail})
    endforeach()

    set(header ${out_dir}/${stem}.h)
    add_custom_command(
      OUTPUT ${header}
      COMMAND ${VKSPLINE_GLSLANG} --target-env vulkan1.2 --spirv-val ${include_flags}
              --depfile ${header}.d --vn ${symbol} -o ${header} ${source_abs}
      MAIN_DEPENDENCY ${source_abs}
      DEPFILE ${header}.d
      COMMENT "SPIR-V ${file_name} (glslang + spirv-val)"
      VERBATIM)
    list(APPEND headers ${header})
  endforeach()

  add_custom_target(${target}_spirv DEPENDS ${headers})
  add_library(${target} INTERFACE)
  target_include_directories(${target} INTERFACE ${include_root})
  add_dependencies(${target} ${target}_spirv)
endfunction()

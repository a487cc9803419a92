cmake_minimum_required(VERSION 3.25)
project(vkspline VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(VKSPLINE_BUILD_GPU "Build the Vulkan backend (engine_gpu)" ON)
option(VKSPLINE_BUILD_TESTS "Build the test suite" ON)
option(VKSPLINE_BUILD_BENCH "Build the benchmarks" ON)
option(VKSPLINE_WERROR "Treat warnings in our own code as errors" ON)

# Warnings for our own targets only (third-party headers come in as SYSTEM).
add_library(vkspline_warnings INTERFACE)
target_compile_options(vkspline_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wnon-virtual-dtor -Wconversion -Wno-sign-conversion
                       # Aggregates are built with designated initializers; the members left
                       # out take their default member initializers, by design.
                       -Wno-missing-field-initializers
                       $<$<BOOL:${VKSPLINE_WERROR}>:-Werror>
                       # GCC 12 at -O3 reports std::string concatenation as overlapping
                       # memcpy (GCC bug 105329), a false positive.
                       $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)

find_package(glm REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

enable_testing()

add_subdirectory(engine/core)
if(VKSPLINE_BUILD_GPU AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/engine/gpu/CMakeLists.txt)
  add_subdirectory(shaders)
  add_subdirectory(engine/gpu)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/apps/cli/CMakeLists.txt)
  add_subdirectory(apps/cli)
endif()
if(TARGET engine_gpu AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/apps/coaster/CMakeLists.txt)
  add_subdirectory(apps/coaster)
endif()
if(VKSPLINE_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(VKSPLINE_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

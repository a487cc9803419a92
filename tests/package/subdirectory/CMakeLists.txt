# A consumer that adds vkspline with add_subdirectory (as a git submodule would), then builds
# the examples against the in-tree targets. No C++ standard is set here: vkspline::core must
# bring C++20 itself.
cmake_minimum_required(VERSION 3.25)
project(vkspline_subdirectory_consumer LANGUAGES CXX)
set(VKSPLINE_SOURCE_DIR "" CACHE PATH "The vkspline source tree")
add_subdirectory(${VKSPLINE_SOURCE_DIR} vkspline)
add_subdirectory(${VKSPLINE_SOURCE_DIR}/examples examples)

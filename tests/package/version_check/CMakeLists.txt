# find_package(vkspline VERSION) against an installed package: VKSPLINE_REQUEST is the version
# asked for; configuring fails when the package refuses it.
cmake_minimum_required(VERSION 3.25)
project(vkspline_version_check LANGUAGES CXX)
find_package(vkspline ${VKSPLINE_REQUEST} CONFIG REQUIRED)
message(STATUS "vkspline ${vkspline_VERSION} found for request ${VKSPLINE_REQUEST}")

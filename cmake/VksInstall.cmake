# Install rules, the CMake package (find_package(vkspline CONFIG)) and the Debian packages.
#
#   cmake --install build/release --prefix /usr/local
#   find_package(vkspline 0.2 CONFIG REQUIRED)   # vkspline::core, vkspline::gpu
#
# Two components, packed by `cpack -G DEB` into two .deb files (cmake/VksInstall.cmake's
# CPACK_* below):
#   dev    -> libvkspline-dev: the static libraries, the public headers, the CMake package.
#   tools  -> vkspline-tools: the vkspline tool and the vkspline_coaster demo.
# Split because they serve different people: a program that embeds the engine needs headers
# and libraries but not the demo's GLFW and X11; a user of the tools needs no headers.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(VKSPLINE_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/vkspline
    CACHE STRING "Where the CMake package files are installed (relative to the prefix)")

set(vkspline_install_targets vkspline_core)
if(TARGET vkspline_gpu)
  list(APPEND vkspline_install_targets vkspline_gpu)
endif()
install(TARGETS ${vkspline_install_targets} EXPORT vksplineTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# The public headers: include/vkspline/core always; gpu/ and the std430 layouts (shaders/)
# with the GPU library; the generated version header.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/vkspline/core
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/vkspline COMPONENT dev)
install(FILES ${PROJECT_SOURCE_DIR}/include/vkspline/core.hpp
              ${PROJECT_BINARY_DIR}/include/vkspline/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/vkspline COMPONENT dev)
if(TARGET vkspline_gpu)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/vkspline/gpu
                    ${PROJECT_SOURCE_DIR}/include/vkspline/shaders
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/vkspline COMPONENT dev)
  install(FILES ${PROJECT_SOURCE_DIR}/include/vkspline/gpu.hpp
                ${PROJECT_SOURCE_DIR}/include/vkspline/vkspline.hpp
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/vkspline COMPONENT dev)
endif()

install(EXPORT vksplineTargets NAMESPACE vkspline:: FILE vksplineTargets.cmake
        DESTINATION ${VKSPLINE_INSTALL_CMAKEDIR} COMPONENT dev)
if(TARGET vkspline_gpu)
  set(VKSPLINE_PACKAGE_HAS_GPU ON)
else()
  set(VKSPLINE_PACKAGE_HAS_GPU OFF)
endif()
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/vksplineConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/vksplineConfig.cmake
                              INSTALL_DESTINATION ${VKSPLINE_INSTALL_CMAKEDIR})
# 0.2 accepts find_package(vkspline 0.1) and (0.2); a request for 1.x is refused.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/vksplineConfigVersion.cmake
                                 COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/vksplineConfig.cmake
              ${PROJECT_BINARY_DIR}/vksplineConfigVersion.cmake
        DESTINATION ${VKSPLINE_INSTALL_CMAKEDIR} COMPONENT dev)

foreach(tool vkspline vkspline_coaster)
  if(TARGET ${tool})
    install(TARGETS ${tool} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT tools)
  endif()
endforeach()

# cpack -G DEB (from the build folder): one .deb per component.
set(CPACK_PACKAGE_NAME vkspline)
set(CPACK_PACKAGE_VENDOR "vkspline")
set(CPACK_PACKAGE_CONTACT "vkspline maintainers <vkspline@example.org>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL dev)
if(TARGET vkspline OR TARGET vkspline_coaster)
  list(APPEND CPACK_COMPONENTS_ALL tools)
endif()
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_DEV_PACKAGE_NAME libvkspline-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
# What the public headers include: GLM, and the Vulkan headers for vkspline::gpu (the loader
# itself only at run time, and only for the GPU calls).
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS "libglm-dev, libvulkan-dev")
set(CPACK_DEBIAN_DEV_PACKAGE_RECOMMENDS "libvulkan1, mesa-vulkan-drivers")
set(CPACK_DEBIAN_TOOLS_PACKAGE_NAME vkspline-tools)
set(CPACK_DEBIAN_TOOLS_PACKAGE_SECTION graphics)
# vkspline runs without libvulkan1 (CPU commands); vkspline_coaster links it and GLFW.
set(CPACK_DEBIAN_TOOLS_PACKAGE_DEPENDS "libc6, libstdc++6, libvulkan1, libglfw3")
set(CPACK_DEBIAN_TOOLS_PACKAGE_RECOMMENDS "mesa-vulkan-drivers")
include(CPack)

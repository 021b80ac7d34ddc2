cmake_minimum_required(VERSION 3.20)
project(lrc VERSION 0.1.0 LANGUAGES C CXX)

# A parent project that only wants the runtime turns the rest off.
set(lrc_is_top_level OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(lrc_is_top_level ON)
endif()
option(LRC_BUILD_OFFLINE "Build lrc::offline and lrc-bake (needs Eigen)" ${lrc_is_top_level})
option(LRC_BUILD_TOOLS "Build lrc-pose" ${lrc_is_top_level})
option(LRC_BUILD_DEMO "Build the Vulkan demo (needs Vulkan, GLFW, glslang)" ${lrc_is_top_level})
option(LRC_BUILD_TESTS "Build the doctest suite" ${lrc_is_top_level})
option(LRC_BUILD_BENCH "Build the benchmarks" ${lrc_is_top_level})
option(LRC_BUILD_FUZZ "Build libFuzzer targets (clang only)" OFF)
option(LRC_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(LRC_INSTALL "Generate the install rules and the exported package" ${lrc_is_top_level})

if(lrc_is_top_level AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

add_library(lrc_warnings INTERFACE)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(lrc_warnings INTERFACE -Wall -Wextra -Wpedantic)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(lrc_warnings INTERFACE -Wshadow=local)
  endif()
  if(LRC_WARNINGS_AS_ERRORS)
    target_compile_options(lrc_warnings INTERFACE -Werror)
  endif()
endif()

include(GNUInstallDirs)  # before runtime/: its install interface uses CMAKE_INSTALL_INCLUDEDIR
add_subdirectory(runtime)
if(LRC_BUILD_TOOLS OR LRC_BUILD_OFFLINE OR LRC_BUILD_DEMO)
  add_subdirectory(tools)
endif()
if(LRC_BUILD_OFFLINE)
  add_subdirectory(offline)
endif()
if(LRC_BUILD_DEMO)
  add_subdirectory(demo)
endif()
if(LRC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LRC_BUILD_BENCH AND LRC_BUILD_OFFLINE)
  add_subdirectory(bench)
endif()
if(LRC_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

if(LRC_INSTALL)
  include(CMakePackageConfigHelpers)
  install(TARGETS lrc_runtime EXPORT lrcTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(DIRECTORY runtime/include/lrc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT lrcTargets NAMESPACE lrc:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lrc)
  configure_package_config_file(cmake/lrcConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/lrcConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lrc)
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/lrcConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/lrcConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/lrcConfigVersion.cmake
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lrc)
  # The asset-pipeline tools and the demo, whichever were built (LRC_BUILD_OFFLINE,
  # LRC_BUILD_TOOLS, LRC_BUILD_DEMO; the demo's samples: demo/CMakeLists.txt).
  foreach(tool lrc-bake lrc-pose lrc-pose-gltf lrc-morph lrc-demo)
    if(TARGET ${tool})
      install(TARGETS ${tool} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
    endif()
  endforeach()
endif()

# An engine that vendors the repository and builds only the runtime:
#   -DLRC_SOURCE_DIR=<repository root>   (default: ../../.. from here)
cmake_minimum_required(VERSION 3.20)
project(lrc_consumer_add_subdirectory LANGUAGES C CXX)

set(LRC_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../../.." CACHE PATH "lrc repository root")

# Everything but the runtime off: no Eigen, Vulkan, doctest or JSON is looked for.
# (These are also the defaults when lrc is not the top-level project.)
set(LRC_BUILD_OFFLINE OFF CACHE BOOL "" FORCE)
set(LRC_BUILD_TOOLS OFF CACHE BOOL "" FORCE)
set(LRC_BUILD_DEMO OFF CACHE BOOL "" FORCE)
set(LRC_BUILD_TESTS OFF CACHE BOOL "" FORCE)
set(LRC_BUILD_BENCH OFF CACHE BOOL "" FORCE)
set(LRC_BUILD_FUZZ OFF CACHE BOOL "" FORCE)
set(LRC_INSTALL OFF CACHE BOOL "" FORCE)
# Any find_package() while lrc configures fails this project: the runtime path
# must work on a machine without Eigen, Vulkan, GLFW, doctest or JSON.
macro(find_package)
  message(FATAL_ERROR "add_subdirectory(lrc) with only the runtime called find_package(${ARGV})")
endmacro()
add_subdirectory(${LRC_SOURCE_DIR} lrc EXCLUDE_FROM_ALL)

# Prove that only the runtime was configured.
foreach(t lrc_offline lrc-bake lrc-morph lrc-pose lrc_tests lrc_test_support lrc_demo)
  if(TARGET ${t})
    message(FATAL_ERROR "add_subdirectory(lrc) with everything OFF still configured target ${t}")
  endif()
endforeach()
if(NOT TARGET lrc::runtime)
  message(FATAL_ERROR "lrc::runtime missing")
endif()

add_executable(app ../main.cpp)
target_compile_features(app PRIVATE cxx_std_17)
target_link_libraries(app PRIVATE lrc::runtime)

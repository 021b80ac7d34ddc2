# lrc::runtime: no third-party dependency, no exceptions, no RTTI.
# LRC_NO_SIMD: every kernel's scalar form (src/simd.hpp), no AVX build; the same
# output bits as the SIMD build (scripts/no-simd.sh compares them).
option(LRC_NO_SIMD "Build the runtime's kernels in their scalar forms only" OFF)
file(GLOB lrc_runtime_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# The float substitution's AVX build (src/solve_dispatch.hpp): x86-64 with GCC or
# Clang only; load_asset() picks it where the CPU runs AVX. Elsewhere (ARM, MSVC,
# 32-bit x86) the baseline kernel is the only one.
list(REMOVE_ITEM lrc_runtime_sources ${CMAKE_CURRENT_SOURCE_DIR}/src/solve_avx.cpp)
set(lrc_solve_avx OFF)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$" AND CMAKE_SIZEOF_VOID_P EQUAL 8
   AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang" AND NOT LRC_NO_SIMD)
  set(lrc_solve_avx ON)
  list(APPEND lrc_runtime_sources ${CMAKE_CURRENT_SOURCE_DIR}/src/solve_avx.cpp)
  set_source_files_properties(src/solve_avx.cpp PROPERTIES COMPILE_OPTIONS "-mavx")
endif()
add_library(lrc_runtime ${lrc_runtime_sources})
if(lrc_solve_avx)
  target_compile_definitions(lrc_runtime PRIVATE LRC_SOLVE_AVX=1)
endif()
if(LRC_NO_SIMD)  # also for the tests and benches that include src/ headers
  target_compile_definitions(lrc_runtime PUBLIC $<BUILD_INTERFACE:LRC_NO_SIMD=1>)
endif()
add_library(lrc::runtime ALIAS lrc_runtime)
set_target_properties(lrc_runtime PROPERTIES EXPORT_NAME runtime OUTPUT_NAME lrc_runtime
  POSITION_INDEPENDENT_CODE ON)
target_compile_features(lrc_runtime PUBLIC cxx_std_17)
# lrc::version() reports the project version; only version.cpp sees it.
set_source_files_properties(src/version.cpp PROPERTIES COMPILE_DEFINITIONS
  "LRC_VERSION_MAJOR=${PROJECT_VERSION_MAJOR};LRC_VERSION_MINOR=${PROJECT_VERSION_MINOR};LRC_VERSION_PATCH=${PROJECT_VERSION_PATCH}")
target_include_directories(lrc_runtime PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(lrc_runtime PRIVATE $<BUILD_INTERFACE:lrc_warnings>)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(lrc_runtime PRIVATE -fno-exceptions -fno-rtti)
endif()

if(LRC_BUILD_TOOLS)
  # lrc-pose uses only the runtime (the way an engine would) and the tool support library (tools/).
  add_executable(lrc-pose tools/lrc_pose.cpp)
  target_link_libraries(lrc-pose PRIVATE lrc::runtime lrc_tool_support lrc_warnings)
endif()

# lrc::runtime: no third-party dependency, no exceptions, no RTTI.
file(GLOB lrc_runtime_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(lrc_runtime ${lrc_runtime_sources})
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

# What every command-line tool shares (the atomic file writer); not installed, and
# not linked by lrc_runtime. offline/ (its tools and lrc_offline), the demo and the
# tests link it too; an engine that builds only the runtime does not configure it.
if(LRC_BUILD_TOOLS OR LRC_BUILD_OFFLINE OR LRC_BUILD_DEMO)
  add_library(lrc_tool_support STATIC tools/atomic_file.cpp tools/ply_write.cpp)
  target_compile_features(lrc_tool_support PUBLIC cxx_std_17)
  target_include_directories(lrc_tool_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/tools)
  target_link_libraries(lrc_tool_support PRIVATE lrc_warnings)
endif()

if(LRC_BUILD_TOOLS)
  add_executable(lrc-pose tools/lrc_pose.cpp tools/pose_crowd.cpp)
  find_package(Threads REQUIRED)
  target_link_libraries(lrc-pose PRIVATE lrc::runtime lrc_tool_support lrc_warnings Threads::Threads)
endif()

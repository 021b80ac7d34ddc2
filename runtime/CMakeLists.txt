# lrc::runtime: no third-party dependency, no exceptions, no RTTI.
file(GLOB lrc_runtime_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(lrc_runtime ${lrc_runtime_sources})
add_library(lrc::runtime ALIAS lrc_runtime)
set_target_properties(lrc_runtime PROPERTIES EXPORT_NAME runtime OUTPUT_NAME lrc_runtime
  POSITION_INDEPENDENT_CODE ON)
target_compile_features(lrc_runtime PUBLIC cxx_std_17)
target_include_directories(lrc_runtime PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(lrc_runtime PRIVATE $<BUILD_INTERFACE:lrc_warnings>)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(lrc_runtime PRIVATE -fno-exceptions -fno-rtti)
endif()

if(LRC_BUILD_TOOLS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tools/lrc_pose.cpp)
  add_executable(lrc-pose tools/lrc_pose.cpp)
  target_link_libraries(lrc-pose PRIVATE lrc::runtime lrc_warnings)
  endif()
endif()

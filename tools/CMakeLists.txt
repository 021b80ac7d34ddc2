# lrc_tool_support: what every command-line tool shares (the atomic file writer, the
# PLY and glTF writers, the command-line helpers, the joint edit, the crowd). The
# runtime/ and offline/ tools, the demo, the benchmarks and the tests link it; the
# libraries lrc_runtime and lrc_offline never do. Not installed: an engine that builds
# only the runtime does not configure it.
find_package(Threads REQUIRED)
add_library(lrc_tool_support STATIC atomic_file.cpp ply_write.cpp gltf_write.cpp pose_crowd.cpp pose_cli.cpp joint_rotation.cpp)
target_compile_features(lrc_tool_support PUBLIC cxx_std_17)
target_include_directories(lrc_tool_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The headers name the runtime's types and version (tool_cli.hpp, pose_crowd.hpp).
# joint_rotation.cpp uses the runtime's quaternion product (runtime/src/rotation.hpp).
target_include_directories(lrc_tool_support PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)
target_link_libraries(lrc_tool_support PUBLIC lrc::runtime Threads::Threads PRIVATE lrc_warnings)

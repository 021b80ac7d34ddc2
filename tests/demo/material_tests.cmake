# The demo's material loader (demo/material.cpp) on crafted glTFs, without Vulkan:
# the hardened importer path, only the drawn image decoded, PNG/JPEG by signature,
# the texture size cap, and every refusal a warning or a clear error.
if(TARGET lrc_demo_material AND TARGET lrc_offline)
  find_package(doctest REQUIRED)
  add_executable(lrc_material_tests ${CMAKE_CURRENT_LIST_DIR}/material_tests.cpp)
  target_compile_features(lrc_material_tests PRIVATE cxx_std_17)
  target_compile_definitions(lrc_material_tests PRIVATE LRC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(lrc_material_tests PRIVATE lrc_demo_material lrc::offline doctest::doctest ${LRC_STB_LIBRARY}
    lrc_warnings)
  add_test(NAME lrc_material_tests COMMAND lrc_material_tests --no-intro=true --force-colors=false)
  # Also writes the three-mesh character for the demo's --source test (demo_tests.cmake).
  set_tests_properties(lrc_material_tests PROPERTIES
    ENVIRONMENT "LRC_THREE_MESH_GLB=${CMAKE_CURRENT_BINARY_DIR}/demo_three_meshes.glb"
    FIXTURES_SETUP demo_three_meshes_glb)
endif()

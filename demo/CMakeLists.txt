# lrc-demo (Vulkan 1.2 + GLFW) and its samples (made by offline/'s lrc-make-samples, baked by lrc-bake).
find_package(Vulkan REQUIRED)
find_package(glfw3 3.3 REQUIRED)
find_package(PNG REQUIRED)
find_program(LRC_GLSLANG_VALIDATOR NAMES glslangValidator HINTS ${Vulkan_GLSLANG_VALIDATOR_EXECUTABLE} REQUIRED)

# Shaders: shaders/NAME.STAGE.glsl -> SPIR-V headers (embedded in the binary), one target.
set(lrc_shader_dir ${PROJECT_SOURCE_DIR}/shaders)
set(lrc_shader_out ${CMAKE_CURRENT_BINARY_DIR}/shaders)
file(MAKE_DIRECTORY ${lrc_shader_out})
set(lrc_shader_headers)
foreach(shader mesh.vert mesh.frag)
  string(REPLACE "." "_" var ${shader})
  set(out ${lrc_shader_out}/${shader}.spv.h)
  add_custom_command(OUTPUT ${out}
    COMMAND ${LRC_GLSLANG_VALIDATOR} -V --target-env vulkan1.2 -I${lrc_shader_dir} --vn ${var}_spv
            -o ${out} ${lrc_shader_dir}/${shader}.glsl
    DEPENDS ${lrc_shader_dir}/${shader}.glsl ${lrc_shader_dir}/shared_layout.h
    COMMENT "glslangValidator ${shader}.glsl"
    VERBATIM)
  list(APPEND lrc_shader_headers ${out})
endforeach()
add_custom_target(lrc_shaders DEPENDS ${lrc_shader_headers})

# Samples: OBJ + spec JSON at build time, baked to .lrc when lrc-bake exists. The
# tools are offline/'s: without LRC_BUILD_OFFLINE the demo is built without samples.
set(LRC_SAMPLES_DIR ${CMAKE_BINARY_DIR}/samples)
if(TARGET lrc-make-samples)
set(lrc_sample_names creature cactus figure)
set(lrc_sample_sources)
foreach(name ${lrc_sample_names})
  list(APPEND lrc_sample_sources ${LRC_SAMPLES_DIR}/${name}.obj ${LRC_SAMPLES_DIR}/${name}.json)
endforeach()
# The morph pose pair (OBJ only): a straight bar and the same bar bent + twisted.
set(lrc_morph_poses ${LRC_SAMPLES_DIR}/bar_straight.obj ${LRC_SAMPLES_DIR}/bar_bent.obj)
list(APPEND lrc_sample_sources ${lrc_morph_poses})
# The skinned arm: lrc-make-samples bakes it itself (its rig is not OBJ + JSON).
list(APPEND lrc_sample_sources ${LRC_SAMPLES_DIR}/arm.obj ${LRC_SAMPLES_DIR}/arm.lrc)
add_custom_command(OUTPUT ${lrc_sample_sources}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${LRC_SAMPLES_DIR}
  COMMAND lrc-make-samples ${LRC_SAMPLES_DIR}
  DEPENDS lrc-make-samples
  COMMENT "lrc-make-samples ${LRC_SAMPLES_DIR}"
  VERBATIM)
set(lrc_sample_outputs ${lrc_sample_sources})
if(TARGET lrc-bake)
  foreach(name ${lrc_sample_names})
    add_custom_command(OUTPUT ${LRC_SAMPLES_DIR}/${name}.lrc
      COMMAND lrc-bake ${LRC_SAMPLES_DIR}/${name}.obj --spec ${LRC_SAMPLES_DIR}/${name}.json -o ${LRC_SAMPLES_DIR}/${name}.lrc
      DEPENDS lrc-bake ${LRC_SAMPLES_DIR}/${name}.obj ${LRC_SAMPLES_DIR}/${name}.json
      COMMENT "lrc-bake ${name}"
      VERBATIM)
    list(APPEND lrc_sample_outputs ${LRC_SAMPLES_DIR}/${name}.lrc)
  endforeach()
endif()
# The "morph" scene: lrc-morph in-betweens of the pose pair, rotation-aware
# (samples/morph/rotation_NNN.obj) and linear for comparison (linear_NNN.obj).
set(LRC_MORPH_STEPS 24)
if(TARGET lrc-morph)
  set(lrc_morph_dir ${LRC_SAMPLES_DIR}/morph)
  foreach(kind rotation linear)
    set(outputs)
    math(EXPR last "${LRC_MORPH_STEPS} - 1")
    foreach(k RANGE ${last})
      string(LENGTH "${k}" digits)
      set(number "${k}")
      while(digits LESS 3)
        set(number "0${number}")
        math(EXPR digits "${digits} + 1")
      endwhile()
      list(APPEND outputs ${lrc_morph_dir}/${kind}_${number}.obj)
    endforeach()
    set(flags)
    if(kind STREQUAL "linear")
      set(flags --linear)
    endif()
    add_custom_command(OUTPUT ${outputs}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${lrc_morph_dir}
      COMMAND lrc-morph ${lrc_morph_poses} --steps ${LRC_MORPH_STEPS} ${flags} -o ${lrc_morph_dir}/${kind}_%d.obj
      DEPENDS lrc-morph ${lrc_morph_poses}
      COMMENT "lrc-morph ${kind} in-betweens (${LRC_MORPH_STEPS} steps)"
      VERBATIM)
    list(APPEND lrc_sample_outputs ${outputs})
  endforeach()
endif()
add_custom_target(lrc_samples ALL DEPENDS ${lrc_sample_outputs})
if(LRC_INSTALL)  # beside an installed lrc-demo: PREFIX/share/lrc/samples (demo/main.cpp finds it there)
  install(DIRECTORY ${LRC_SAMPLES_DIR}/ DESTINATION ${CMAKE_INSTALL_DATADIR}/lrc/samples
    FILES_MATCHING PATTERN "*.lrc" PATTERN "*.obj")
endif()
endif()  # TARGET lrc-make-samples

# The engine-side material load of --source CHAR.glb (material.cpp), a library of
# its own so tests/demo/material_tests.cpp runs it without Vulkan: lrc::offline's
# hardened glTF loader (offline/src/gltf_model.hpp) and stb_image (Debian's libstb,
# the library tinygltf decodes with). Without lrc::offline, --source is refused.
add_library(lrc_demo_material STATIC material.cpp)
target_compile_features(lrc_demo_material PUBLIC cxx_std_17)
target_include_directories(lrc_demo_material PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lrc_demo_material PRIVATE lrc_warnings)
if(TARGET lrc_offline)
  find_package(TinyGLTF REQUIRED)
  find_package(nlohmann_json REQUIRED)
  find_library(LRC_STB_LIBRARY stb REQUIRED)
  target_include_directories(lrc_demo_material PRIVATE ${PROJECT_SOURCE_DIR}/offline/src)
  target_compile_definitions(lrc_demo_material PRIVATE LRC_DEMO_HAVE_OFFLINE=1)
  target_link_libraries(lrc_demo_material PRIVATE lrc::offline TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json ${LRC_STB_LIBRARY})
endif()
add_executable(lrc-demo main.cpp vulkan_context.cpp renderer.cpp swapchain.cpp scenes.cpp morph_scene.cpp camera.cpp drag.cpp
  png_write.cpp)
add_dependencies(lrc-demo lrc_shaders)
target_compile_features(lrc-demo PRIVATE cxx_std_17)
target_include_directories(lrc-demo PRIVATE ${lrc_shader_out} ${lrc_shader_dir})
target_compile_definitions(lrc-demo PRIVATE GLM_FORCE_DEPTH_ZERO_TO_ONE GLM_FORCE_RADIANS
  LRC_SAMPLES_DIR="${LRC_SAMPLES_DIR}")
target_link_libraries(lrc-demo PRIVATE lrc::runtime lrc_tool_support Vulkan::Vulkan glfw PNG::PNG lrc_demo_material
  lrc_warnings)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  # Vulkan structs are initialised niagara-style: {VK_STRUCTURE_TYPE_...} zero-fills the rest.
  target_compile_options(lrc-demo PRIVATE -Wno-missing-field-initializers)
endif()

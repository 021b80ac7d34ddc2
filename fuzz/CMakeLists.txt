# libFuzzer targets (clang only). Configure the whole tree with the sanitizers,
# e.g. scripts/run-fuzzers.sh:
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DLRC_BUILD_FUZZ=ON \
#     -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=undefined" ...
# The libraries get the sanitizers and libFuzzer's coverage instrumentation
# (fuzzer-no-link: without it libFuzzer sees no coverage inside lrc_runtime /
# lrc_offline) from CMAKE_CXX_FLAGS; only the fuzz executables below add
# -fsanitize=fuzzer (libFuzzer's main).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "LRC_BUILD_FUZZ needs clang (libFuzzer): configure with CC=clang CXX=clang++")
endif()

function(lrc_fuzz_target name source)
  add_executable(${name} ${source})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE lrc_warnings ${ARGN})
endfunction()

lrc_fuzz_target(fuzz_asset_load fuzz_asset_load.cpp lrc::runtime)

if(LRC_BUILD_OFFLINE)
  foreach(format obj off ply gltf)
    lrc_fuzz_target(fuzz_import_${format} fuzz_import.cpp lrc::offline)
    target_compile_definitions(fuzz_import_${format} PRIVATE LRC_FUZZ_FORMAT_${format})
  endforeach()
  # The glTF target's structure-aware mutator edits the JSON (fuzz_import.cpp).
  find_package(nlohmann_json 3 REQUIRED)
  target_link_libraries(fuzz_import_gltf PRIVATE nlohmann_json::nlohmann_json)
  target_include_directories(fuzz_import_gltf PRIVATE ${PROJECT_SOURCE_DIR}/offline/src)  # json_nesting.hpp
  # The demo's material loader (compiled here: run-fuzzers.sh builds without the demo)
  # with the glTF target's mutator; needs GLM (a header) and Debian's libstb.
  find_package(TinyGLTF REQUIRED)
  find_library(LRC_STB_LIBRARY stb REQUIRED)
  lrc_fuzz_target(fuzz_gltf_material fuzz_gltf_material.cpp lrc::offline TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json
    ${LRC_STB_LIBRARY})
  target_sources(fuzz_gltf_material PRIVATE fuzz_import.cpp ${PROJECT_SOURCE_DIR}/demo/material.cpp)
  target_compile_definitions(fuzz_gltf_material PRIVATE LRC_FUZZ_FORMAT_gltf LRC_FUZZ_MATERIAL LRC_DEMO_HAVE_OFFLINE=1)
  target_include_directories(fuzz_gltf_material PRIVATE ${PROJECT_SOURCE_DIR}/offline/src ${PROJECT_SOURCE_DIR}/demo)
  lrc_fuzz_target(fuzz_roi_spec fuzz_roi_spec.cpp lrc::offline)
  # Writes the asset seeds (a tiny float and double bake) for fuzz_asset_load's corpus.
  add_executable(lrc_fuzz_make_asset_seeds make_asset_seeds.cpp)
  target_link_libraries(lrc_fuzz_make_asset_seeds PRIVATE lrc::offline lrc_tool_support lrc_warnings)
endif()

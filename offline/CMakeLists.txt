# lrc::offline: import, validation, encoding, reference solver, baking. Uses Eigen.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(tinyobjloader REQUIRED)
# METIS (Debian: libmetis-dev), optional: BakeOptions::ordering = nested_dissection,
# measured against the default AMD (docs/benchmarks.md). Debian ships no CMake package for it.
find_path(METIS_INCLUDE_DIR metis.h)
find_library(METIS_LIBRARY metis)
if(METIS_INCLUDE_DIR AND METIS_LIBRARY)
  set(lrc_have_metis 1)
else()
  set(lrc_have_metis 0)
  message(STATUS "METIS not found (Debian: libmetis-dev): lrc-bake is built without the nested dissection ordering")
endif()

file(GLOB lrc_offline_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(lrc_offline ${lrc_offline_sources})
add_library(lrc::offline ALIAS lrc_offline)
target_compile_features(lrc_offline PUBLIC cxx_std_17)
target_include_directories(lrc_offline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_definitions(lrc_offline PRIVATE LRC_HAVE_METIS=${lrc_have_metis})
if(lrc_have_metis)
  target_include_directories(lrc_offline PRIVATE ${METIS_INCLUDE_DIR})
  target_link_libraries(lrc_offline PRIVATE ${METIS_LIBRARY})
endif()
target_link_libraries(lrc_offline PUBLIC lrc::runtime Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json tinyobjloader::tinyobjloader TinyGLTF::TinyGLTF lrc_warnings)

# lrc-make-samples: the project's procedural sample characters (demo/ bakes them at build time).
# lrc-pose-gltf: lrc-pose's pose written as a copy of the source glTF (lrc::offline's gltf_copy).
foreach(tool lrc-bake lrc-morph lrc-make-samples lrc-pose-gltf)
  string(REPLACE "-" "_" source ${tool})
  add_executable(${tool} tools/${source}.cpp)
  target_link_libraries(${tool} PRIVATE lrc::offline lrc_tool_support lrc_warnings)
endforeach()

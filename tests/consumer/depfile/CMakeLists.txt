# A project that bakes an asset the way a game's build does: add_custom_command with
# lrc-bake -MD and DEPFILE, so the build tool learns every file the bake read (here
# the .gltf's external buffer, named nowhere else) and rebakes exactly when one
# changes. tests/consumer/run.sh builds it, touches only the buffer, builds again.
cmake_minimum_required(VERSION 3.20)
project(lrc_consumer_depfile NONE)
set(LRC_BAKE "" CACHE FILEPATH "the lrc-bake to run")
set(LRC_ASSET_SOURCES "" CACHE PATH "folder of bar.gltf (buffer bar.bin) and spec.json")
set(asset ${CMAKE_CURRENT_BINARY_DIR}/bar.lrc)
add_custom_command(OUTPUT ${asset}
  COMMAND ${LRC_BAKE} ${LRC_ASSET_SOURCES}/bar.gltf --spec ${LRC_ASSET_SOURCES}/spec.json --quiet -o ${asset} -MD ${asset}.d
  DEPFILE ${asset}.d
  COMMENT "lrc-bake bar.gltf -> bar.lrc"
  VERBATIM)
add_custom_target(assets ALL DEPENDS ${asset})

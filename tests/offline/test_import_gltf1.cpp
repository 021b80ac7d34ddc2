// glTF 1.0 files (assimp's test models have several) are refused as
// glTF 1.0, not as "glTF file has no meshes": their collections are JSON objects where
// glTF 2.0 has arrays, so the 2.0 reader sees an empty model.
#include "lrc/offline/import.hpp"

#include <doctest/doctest.h>

#include <string>

TEST_CASE("glTF import: a glTF 1.0 file is refused naming its version") {
  const std::string v1 = R"({"asset": {"version": "1.0", "generator": "collada2gltf"},
    "meshes": {"box": {"primitives": [{"attributes": {"POSITION": "accessor_p"}, "indices": "accessor_i", "mode": 4}]}},
    "accessors": {"accessor_p": {"bufferView": "view_p", "byteOffset": 0, "componentType": 5126, "count": 3, "type": "VEC3"}},
    "scene": "defaultScene", "scenes": {"defaultScene": {"nodes": []}}})";
  std::string message;
  try {
    lrc::offline::import_mesh_memory(v1.data(), v1.size(), lrc::offline::MeshFormat::gltf, "box.gltf");
  } catch (const lrc::offline::Error& e) {
    message = e.what();
  }
  CHECK(message.find("box.gltf: glTF 1.0 is not supported (lrc reads glTF 2.0") != std::string::npos);
  CHECK(message.find("no meshes") == std::string::npos);
}

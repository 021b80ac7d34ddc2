// The glTF 2.0 container, once for the offline code: the GLB framing (a 12-byte
// header, the JSON chunk padded with spaces, the BIN chunk), the base64 of a .gltf's
// data: URI, the folder a file's relative URIs resolve in, and a whole file's bytes.
// export_gltf.cpp (lrc-morph's glTF), gltf_copy.cpp (the posed copy) and import.cpp
// (import_mesh_file) use it. Errors throw Error.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace lrc::offline::detail {

// A GLB: the header ("glTF", version 2, total length), the JSON chunk (`json` padded
// with spaces to a multiple of 4) and the BIN chunk (`bin`, which the caller has
// padded to a multiple of 4). Throws Error(`too_big`) when the file would exceed
// GLB's 4 GiB.
std::vector<uint8_t> glb_container(std::string json, const std::vector<uint8_t>& bin,
                                   const std::string& too_big);

// RFC 4648 base64 with '=' padding (the data: URIs of .gltf files).
std::string base64(const uint8_t* data, size_t size);

// The folder of `path` ("." for a bare file name): where a glTF's relative URIs resolve.
std::string directory_of(const std::string& path);

// Every byte of the file at `path`. Throws Error "PATH: cannot open (reason)" or "PATH: read error".
std::string read_file(const std::string& path);

}  // namespace lrc::offline::detail

// Bounds-checked reading of glTF accessors: the element views every other part of
// the glTF import reads its numbers through, and the decoders of float and
// normalized-integer accessors. Every failure throws Error naming the file.
#pragma once

#include "lrc/offline/mesh.hpp"

#include <tiny_gltf.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace lrc::offline::detail {

// A view of an accessor's elements: element i starts at data + i * stride.
struct AccessorData {
  const unsigned char* data = nullptr;
  size_t stride = 0;
  size_t count = 0;
};

// The model's accessors as the import reads them; the file's `name` prefixes every
// error. Both must outlive the reader.
class GltfReader {
 public:
  GltfReader(const tinygltf::Model& model, const std::string& name) : model_(model), name_(name) {}

  // Bounds-checked view of an accessor's elements, each `element_size` bytes.
  AccessorData view(int accessor_index, size_t element_size, const std::string& what) const;

  const tinygltf::Accessor& accessor(int index, const std::string& what) const {
    if (index < 0 || static_cast<size_t>(index) >= model_.accessors.size())
      fail(what + ": accessor " + std::to_string(index) + " does not exist");
    return model_.accessors[index];
  }

  [[noreturn]] void fail(const std::string& what) const { throw Error(name_ + ": " + what); }

 private:
  const tinygltf::Model& model_;
  const std::string& name_;
};

// One unsigned integer component (UNSIGNED_BYTE, UNSIGNED_SHORT, else UNSIGNED_INT).
inline uint32_t load_index(const unsigned char* p, int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return *p;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    default: {
      uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
  }
}

// Values of a float (or, where `normalized_ok`, normalized integer) accessor of
// `width` components, as doubles.
std::vector<double> read_values(const GltfReader& reader, int index, int type, size_t width,
                                bool normalized_ok, const std::string& what);

// `components` floats per element of accessor `index`: FLOAT, or (for texture
// coordinates, as glTF allows) normalized UNSIGNED_BYTE / UNSIGNED_SHORT.
std::vector<float> read_floats(const GltfReader& reader, int index, int type, int components,
                               bool allow_normalized, size_t count, const std::string& what);

}  // namespace lrc::offline::detail

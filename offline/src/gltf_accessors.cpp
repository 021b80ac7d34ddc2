#include "gltf_accessors.hpp"

#include <algorithm>
#include <cmath>

namespace lrc::offline::detail {

AccessorData GltfReader::view(int accessor_index, size_t element_size, const std::string& what) const {
  const tinygltf::Accessor& accessor = this->accessor(accessor_index, what);
  if (accessor.sparse.isSparse) fail(what + ": sparse accessors are not supported");
  if (accessor.bufferView < 0 || static_cast<size_t>(accessor.bufferView) >= model_.bufferViews.size())
    fail(what + ": accessor " + std::to_string(accessor_index) + " has no buffer view");
  const tinygltf::BufferView& buffer_view = model_.bufferViews[accessor.bufferView];
  if (buffer_view.buffer < 0 || static_cast<size_t>(buffer_view.buffer) >= model_.buffers.size())
    fail(what + ": buffer view " + std::to_string(accessor.bufferView) + " has no buffer");
  const std::vector<unsigned char>& buffer = model_.buffers[buffer_view.buffer].data;
  // Every bound is checked by subtraction from a size already known to fit, so no
  // sum or product can wrap (byteOffset 2^64-4096, count 2^60+1 and the like).
  const std::string view_name = "buffer view " + std::to_string(accessor.bufferView);
  if (buffer_view.byteOffset > buffer.size() ||
      buffer_view.byteLength > buffer.size() - buffer_view.byteOffset)
    fail(what + ": " + view_name + " (byteOffset " + std::to_string(buffer_view.byteOffset) +
         ", byteLength " + std::to_string(buffer_view.byteLength) + ") runs past the end of buffer " +
         std::to_string(buffer_view.buffer) + " (" + std::to_string(buffer.size()) +
         " bytes; truncated file?)");
  AccessorData result;
  result.count = accessor.count;
  result.stride = buffer_view.byteStride ? buffer_view.byteStride : element_size;
  if (result.stride < element_size)
    fail(what + ": " + view_name + " byteStride " + std::to_string(result.stride) + " is smaller than the " +
         std::to_string(element_size) + "-byte elements of accessor " + std::to_string(accessor_index));
  const size_t available = buffer_view.byteLength;
  const bool fits =
      accessor.byteOffset <= available &&
      (accessor.count == 0 ||
       (element_size <= available - accessor.byteOffset &&
        accessor.count - 1 <= (available - accessor.byteOffset - element_size) / result.stride));
  if (!fits)
    fail(what + ": accessor " + std::to_string(accessor_index) + " (" + std::to_string(accessor.count) +
         " elements, byteOffset " + std::to_string(accessor.byteOffset) + ", stride " +
         std::to_string(result.stride) + ") runs past the end of its " + view_name + " (byteLength " +
         std::to_string(buffer_view.byteLength) + "; truncated file?)");
  const size_t start = buffer_view.byteOffset + accessor.byteOffset;  // both fit: no wrap
  result.data = buffer.data() + start;
  return result;
}

std::vector<double> read_values(const GltfReader& reader, int index, int type, size_t width,
                                bool normalized_ok, const std::string& what) {
  const tinygltf::Accessor& a = reader.accessor(index, what);
  size_t size = 0;
  double scale = 1;
  bool is_signed = false;
  switch (a.componentType) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      size = 4;
      break;
    case TINYGLTF_COMPONENT_TYPE_BYTE:
      size = 1, scale = 127, is_signed = true;
      break;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      size = 1, scale = 255;
      break;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
      size = 2, scale = 32767, is_signed = true;
      break;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      size = 2, scale = 65535;
      break;
    default:
      break;
  }
  if (a.type != type || size == 0 || (size != 4 && !(normalized_ok && a.normalized)))
    reader.fail(what + ": accessor " + std::to_string(index) + " has the wrong type (expected " +
                std::to_string(width) + " FLOAT components" +
                (normalized_ok ? ", or normalized integers" : "") + ")");
  const AccessorData data = reader.view(index, width * size, what);
  std::vector<double> out(data.count * width);
  for (size_t e = 0; e < data.count; ++e)
    for (size_t c = 0; c < width; ++c) {
      const unsigned char* p = data.data + e * data.stride + c * size;
      double v = 0;
      if (size == 4) {
        float f;
        std::memcpy(&f, p, 4);
        v = double(f);
      } else if (is_signed) {
        const int32_t raw = size == 1
                                ? int32_t(int8_t(*p))
                                : int32_t(int16_t(load_index(p, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT)));
        v = std::max(double(raw) / scale, -1.0);
      } else {
        v = double(load_index(p, a.componentType)) / scale;
      }
      if (!std::isfinite(v)) reader.fail(what + ": element " + std::to_string(e) + " has a non-finite value");
      out[e * width + c] = v;
    }
  return out;
}

std::vector<float> read_floats(const GltfReader& reader, int index, int type, int components,
                               bool allow_normalized, size_t count, const std::string& what) {
  const tinygltf::Accessor& accessor = reader.accessor(index, what);
  if (accessor.type != type)
    reader.fail(what + ": accessor " + std::to_string(index) + " has the wrong type (VEC" +
                std::to_string(components) + " expected)");
  size_t size = 4;
  if (accessor.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && allow_normalized &&
      accessor.normalized)
    size = 1;
  else if (accessor.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT && allow_normalized &&
           accessor.normalized)
    size = 2;
  else if (accessor.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT)
    reader.fail(what + ": component type " + std::to_string(accessor.componentType) +
                " is not supported (FLOAT" +
                (allow_normalized ? ", or normalized UNSIGNED_BYTE/UNSIGNED_SHORT)" : ")"));
  const AccessorData data = reader.view(index, size * size_t(components), what);
  if (data.count != count)
    reader.fail(what + ": " + std::to_string(data.count) + " elements, but POSITION has " +
                std::to_string(count));
  std::vector<float> out(count * size_t(components));
  for (size_t v = 0; v < count; ++v)
    for (int c = 0; c < components; ++c) {
      const unsigned char* p = data.data + v * data.stride + size_t(c) * size;
      float value = 0;
      if (size == 4)
        std::memcpy(&value, p, 4);
      else if (size == 2) {
        uint16_t u;
        std::memcpy(&u, p, 2);
        value = float(u) / 65535.0f;
      } else
        value = float(*p) / 255.0f;
      if (!std::isfinite(value))
        reader.fail(what + ": vertex " + std::to_string(v) + " has a non-finite value");
      out[v * size_t(components) + size_t(c)] = value;
    }
  return out;
}

}  // namespace lrc::offline::detail

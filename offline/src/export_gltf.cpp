// gltf_morph_bytes / gltf_morph_text (export_gltf.hpp). The file is written by
// hand (JSON with nlohmann, then the GLB container) rather than with tinygltf's
// writer so the bytes are deterministic and every accessor gets exactly the fields
// the glTF 2.0 spec requires (min/max on POSITION and on animation input).
#include "lrc/offline/export_gltf.hpp"

#include "lrc/offline/bake.hpp"
#include "lrc/offline/encoding.hpp"

#include "gltf_container.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace lrc::offline {

namespace {

using nlohmann::json;

constexpr int kFloat = 5126, kUnsignedInt = 5125;                 // accessor componentType
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;  // bufferView target

// The binary chunk and the JSON arrays that describe it: one bufferView per accessor.
struct Builder {
  std::vector<uint8_t> bin;
  json views = json::array(), accessors = json::array();

  int add(const void* data, size_t bytes, int target) {
    while (bin.size() % 4) bin.push_back(0);  // every component type here is 4 bytes
    json view = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes}};
    if (target) view["target"] = target;
    const auto* p = static_cast<const uint8_t*>(data);
    bin.insert(bin.end(), p, p + bytes);
    views.push_back(view);
    return int(views.size()) - 1;
  }

  // VEC3 floats; with_bounds adds min/max (required for POSITION).
  int vec3(const std::vector<float>& xyz, bool with_bounds) {
    json acc = {{"bufferView", add(xyz.data(), xyz.size() * sizeof(float), kArrayBuffer)},
                {"componentType", kFloat},
                {"count", xyz.size() / 3},
                {"type", "VEC3"}};
    if (with_bounds) {
      float lo[3], hi[3];
      for (int k = 0; k < 3; ++k) lo[k] = std::numeric_limits<float>::infinity(), hi[k] = -lo[k];
      for (size_t i = 0; i < xyz.size(); ++i)
        lo[i % 3] = std::min(lo[i % 3], xyz[i]), hi[i % 3] = std::max(hi[i % 3], xyz[i]);
      acc["min"] = {lo[0], lo[1], lo[2]};
      acc["max"] = {hi[0], hi[1], hi[2]};
    }
    accessors.push_back(acc);
    return int(accessors.size()) - 1;
  }

  int scalars(const std::vector<float>& v, bool with_bounds) {
    json acc = {{"bufferView", add(v.data(), v.size() * sizeof(float), 0)},
                {"componentType", kFloat},
                {"count", v.size()},
                {"type", "SCALAR"}};
    if (with_bounds && !v.empty()) {
      acc["min"] = {*std::min_element(v.begin(), v.end())};
      acc["max"] = {*std::max_element(v.begin(), v.end())};
    }
    accessors.push_back(acc);
    return int(accessors.size()) - 1;
  }

  int indices(const std::vector<Face>& faces) {
    std::vector<uint32_t> idx;
    idx.reserve(3 * faces.size());
    for (const Face& f : faces) idx.insert(idx.end(), f.begin(), f.end());
    accessors.push_back({{"bufferView", add(idx.data(), idx.size() * sizeof(uint32_t), kElementArrayBuffer)},
                         {"componentType", kUnsignedInt},
                         {"count", idx.size()},
                         {"type", "SCALAR"}});
    return int(accessors.size()) - 1;
  }
};

std::vector<float> floats(const std::vector<Eigen::Vector3d>& v) {
  std::vector<float> out(3 * v.size());
  for (size_t i = 0; i < v.size(); ++i)
    for (int k = 0; k < 3; ++k) out[3 * i + k] = float(v[i][k]);
  return out;
}

// Unit area-weighted normals; (0, 0, 1) where a vertex has none (glTF wants unit normals).
std::vector<float> unit_normals(const std::vector<Eigen::Vector3d>& x, const std::vector<Face>& faces) {
  std::vector<Eigen::Vector3d> n = area_weighted_normals(x, faces);
  for (auto& v : n)
    if (v.squaredNorm() == 0) v = Eigen::Vector3d::UnitZ();
  return floats(n);
}

std::vector<float> minus(const std::vector<float>& a, const std::vector<float>& b) {
  std::vector<float> d(a.size());
  for (size_t i = 0; i < a.size(); ++i) d[i] = a[i] - b[i];
  return d;
}

}  // namespace

uint64_t gltf_morph_size_lower_bound(uint64_t vertices, uint64_t faces, uint64_t poses) {
  // Binary chunk: indices (12 per face), base positions and normals (24 per vertex),
  // per target position and normal deltas (24 per vertex), key times (4 per pose) and
  // weights (4 per pose and target); plus the 12-byte header and two chunk headers.
  const long double targets = poses ? (long double)(poses - 1) : 0.0L;
  const long double bytes =
      12.0L * faces + 24.0L * vertices * (1.0L + targets) + 4.0L * poses * (1.0L + targets) + 28.0L;
  return bytes >= 18446744073709551615.0L ? UINT64_MAX : uint64_t(bytes);
}

std::vector<uint8_t> gltf_morph_bytes(const std::vector<std::vector<Eigen::Vector3d>>& poses,
                                      const std::vector<Face>& faces, const GltfMorphOptions& options) {
  if (poses.empty()) throw Error("glTF export: no pose to write");
  if (!(options.seconds > 0) || !std::isfinite(options.seconds))
    throw Error("glTF export: the animation length must be a positive number of seconds");
  const size_t n = poses[0].size();
  for (size_t k = 0; k < poses.size(); ++k) {
    if (poses[k].size() != n)
      throw Error("glTF export: pose " + std::to_string(k) + " has " + std::to_string(poses[k].size()) +
                  " vertices, pose 0 has " + std::to_string(n));
    for (size_t v = 0; v < n; ++v)
      if (!poses[k][v].allFinite())
        throw Error("glTF export: pose " + std::to_string(k) + " vertex " + std::to_string(v) +
                    " has a non-finite coordinate");
  }
  for (size_t f = 0; f < faces.size(); ++f)
    for (uint32_t v : faces[f])
      if (v >= n)
        throw Error("glTF export: face " + std::to_string(f) + " index " + std::to_string(v) +
                    " out of range (" + std::to_string(n) + " vertices)");

  Builder b;
  const int index_accessor = b.indices(faces);
  const std::vector<float> base = floats(poses[0]), base_normals = unit_normals(poses[0], faces);
  json primitive = {
      {"attributes", {{"POSITION", b.vec3(base, true)}, {"NORMAL", b.vec3(base_normals, false)}}},
      {"indices", index_accessor},
      {"mode", 4}};
  json mesh = {{"name", "lrc-morph"}};
  const size_t targets = poses.size() - 1;
  if (targets > 0) {
    json list = json::array(), names = json::array();
    for (size_t k = 1; k < poses.size(); ++k) {
      const std::vector<float> delta = minus(floats(poses[k]), base);
      const std::vector<float> normal_delta = minus(unit_normals(poses[k], faces), base_normals);
      list.push_back({{"POSITION", b.vec3(delta, true)}, {"NORMAL", b.vec3(normal_delta, false)}});
      names.push_back(k < options.names.size() ? options.names[k] : "pose " + std::to_string(k));
    }
    primitive["targets"] = list;
    mesh["weights"] = std::vector<float>(targets, 0.0f);
    mesh["extras"] = {{"targetNames", names}};
  }
  mesh["primitives"] = json::array({primitive});

  json doc = {{"asset",
               {{"version", "2.0"}, {"generator", "lrc-morph (lrc, Linear Rotation-invariant Coordinates)"}}},
              {"scene", 0},
              {"scenes", json::array({{{"nodes", {0}}}})},
              {"nodes", json::array({{{"mesh", 0}, {"name", "lrc-morph"}}})},
              {"meshes", json::array({mesh})}};
  if (targets > 0) {
    // Key k: pose k, i.e. weight 1 on target k - 1 and 0 elsewhere (key 0: the base).
    std::vector<float> times(poses.size()), weights(poses.size() * targets, 0.0f);
    for (size_t k = 0; k < poses.size(); ++k) {
      times[k] = float(options.seconds * double(k) / double(targets));
      if (k > 0) weights[k * targets + (k - 1)] = 1.0f;
    }
    const int input = b.scalars(times, true), output = b.scalars(weights, false);
    doc["animations"] = json::array(
        {{{"name", "morph"},
          {"samplers", json::array({{{"input", input}, {"output", output}, {"interpolation", "LINEAR"}}})},
          {"channels", json::array({{{"sampler", 0}, {"target", {{"node", 0}, {"path", "weights"}}}}})}}});
  }
  while (b.bin.size() % 4) b.bin.push_back(0);
  doc["buffers"] = json::array({{{"byteLength", b.bin.size()}}});
  doc["bufferViews"] = b.views;
  doc["accessors"] = b.accessors;

  return detail::glb_container(doc.dump(), b.bin, "glTF export: the file would exceed 4 GiB (GLB's limit)");
}

namespace {

uint32_t read_u32(const std::vector<uint8_t>& bytes, size_t at) {
  return uint32_t(bytes[at]) | uint32_t(bytes[at + 1]) << 8 | uint32_t(bytes[at + 2]) << 16 |
         uint32_t(bytes[at + 3]) << 24;
}

}  // namespace

std::string gltf_morph_text(const std::vector<std::vector<Eigen::Vector3d>>& poses,
                            const std::vector<Face>& faces, const GltfMorphOptions& options) {
  // Unpacks the GLB written just above (its layout is ours: header, JSON chunk, BIN chunk).
  const std::vector<uint8_t> glb = gltf_morph_bytes(poses, faces, options);
  const size_t json_size = read_u32(glb, 12);
  const size_t bin_at = 20 + json_size;
  const size_t bin_size = read_u32(glb, bin_at);
  json doc = json::parse(glb.begin() + 20, glb.begin() + std::ptrdiff_t(bin_at));
  doc["buffers"][0]["uri"] =
      "data:application/octet-stream;base64," + detail::base64(glb.data() + bin_at + 8, bin_size);
  return doc.dump(1, ' ') + "\n";
}

}  // namespace lrc::offline

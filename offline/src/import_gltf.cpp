// glTF 2.0 (.gltf, .glb) import through tinygltf. Debian's libtinygltf ships the
// implementation as a shared library (TinyGLTF::TinyGLTF), so this file only
// includes the header; no TINYGLTF_IMPLEMENTATION is compiled here.
//
// Every triangle primitive (TRIANGLES, TRIANGLE_STRIP, TRIANGLE_FAN) of the chosen
// mesh is imported, placed as a viewer displays it (docs/skins.md): once per scene
// node instancing it, in that node's world transform; a skinned mesh once, as its
// skin evaluated at the joints' rest transforms (and its skeleton, weights and
// clips fill ImportedMesh::rig), and with no mesh picked every other mesh bound to
// its skin likewise, as one character. Morph targets are not applied. Render
// vertices are the glTF vertices concatenated over the primitives, instance after
// instance, mesh after mesh.
// The welded Mesh merges render vertices of one instance whose float POSITION
// values (as stored) are bitwise equal (so 0.0 and -0.0 stay apart; exporters split
// seams by copying the vertex, which keeps the bits), numbered in the order they
// first appear in the render vertex list.
#include "gltf_model.hpp"
#include "import_common.hpp"
#include "import_formats.hpp"
#include "json_nesting.hpp"
#include "lrc/format.hpp"
#include "lrc/offline/animation.hpp"

#include <tiny_gltf.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstring>
#include <exception>
#include <filesystem>
#include <map>
#include <new>
#include <unordered_map>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace lrc::offline::detail {
namespace {

// Textures are irrelevant to deformation: accept every image without decoding it.
bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int,
                void*) {
  return true;
}

// tinygltf's own decoding of file URIs (dlib::urldecode in tiny_gltf.h: '+' is a
// space, %XX a byte, a bad hex digit counts as 0), so that the URIs collected from
// the document match the paths tinygltf later asks the file callbacks for.
unsigned char hex_digit(unsigned char c) {
  if (c >= '0' && c <= '9') return static_cast<unsigned char>(c - '0');
  if (c >= 'a' && c <= 'f') return static_cast<unsigned char>(c - 'a' + 10);
  if (c >= 'A' && c <= 'F') return static_cast<unsigned char>(c - 'A' + 10);
  return 0;
}

std::string url_decode(const std::string& s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '+') {
      out += ' ';
    } else if (s[i] == '%' && s.size() > i + 2) {
      out += static_cast<char>((hex_digit(static_cast<unsigned char>(s[i + 1])) << 4) |
                               hex_digit(static_cast<unsigned char>(s[i + 2])));
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

bool within(const std::filesystem::path& path, const std::filesystem::path& root) {
  const std::filesystem::path relative = path.lexically_relative(root);
  return !relative.empty() && *relative.begin() != "..";
}

// The file system as tinygltf sees it (its FsCallbacks). tinygltf asks for every
// external URI, buffers and images alike (it reads image files even with a custom
// image loader), so the buffer URIs are collected from the document first and
// nothing else is ever opened. A buffer URI must resolve, relative to the glTF's
// folder, to a regular file inside the resource root; symbolic links are followed
// one component at a time and must stay inside it. Refusals name the URI only:
// never the size of a file, nor whether one exists outside the root.
class GltfFiles {
 public:
  // base, root empty: a memory import, nothing is read.
  GltfFiles(std::string_view bytes, bool binary, const std::string& name, const std::string& base,
            const std::string& root) {
    collect_buffer_uris(bytes, binary);
    if (root.empty()) return;
    std::error_code ec;
    root_ = std::filesystem::canonical(root, ec);
    if (ec || !std::filesystem::is_directory(root_))
      throw Error(name + ": resource root '" + root + "' is not an existing folder");
    base_ = std::filesystem::canonical(base, ec);
    if (ec) throw Error(name + ": cannot resolve the glTF file's folder '" + base + "'");
    tinygltf_base_ = base_.string();
    prefix_ = tinygltf_base_.back() == '/' ? tinygltf_base_ : tinygltf_base_ + "/";
  }

  tinygltf::FsCallbacks callbacks() { return {file_exists, expand_path, read_file, no_write, this}; }
  // The base folder to hand to tinygltf (empty for a memory import).
  const std::string& tinygltf_base() const { return tinygltf_base_; }
  // The first refusal, naming the buffer and its URI; empty when none.
  const std::string& error() const { return error_; }
  // The buffer files read, in the order read.
  const std::vector<InputFile>& read() const { return read_; }

 private:
  struct Buffer {
    size_t index = 0;                  // the first buffer with this URI
    std::string written;               // its URI as written (before percent-decoding)
    std::vector<size_t> byte_lengths;  // of every buffer with this URI
  };
  struct Resolved {
    std::string uri;
    dev_t device = 0;
    ino_t inode = 0;
  };

  void collect_buffer_uris(std::string_view bytes, bool binary) {
    std::string_view text = bytes;
    if (binary) {  // GLB: the JSON chunk follows the 12-byte header and its 8-byte chunk header
      uint32_t length = 0;
      if (bytes.size() < 20) return;
      std::memcpy(&length, bytes.data() + 12, 4);
      if (length > bytes.size() - 20) return;
      text = bytes.substr(20, length);
    }
    const nlohmann::json doc = nlohmann::json::parse(text.begin(), text.end(), nullptr, false);
    if (!doc.is_object() || !doc.contains("buffers") || !doc["buffers"].is_array()) return;
    const nlohmann::json& buffers = doc["buffers"];
    for (size_t i = 0; i < buffers.size(); ++i) {
      const nlohmann::json& b = buffers[i];
      if (!b.is_object() || !b.contains("uri") || !b["uri"].is_string()) continue;
      const auto [it, added] = buffers_.emplace(url_decode(b["uri"].get<std::string>()), Buffer{});
      if (added) it->second = {i, b["uri"].get<std::string>(), {}};
      if (b.contains("byteLength") && b["byteLength"].is_number_unsigned())
        it->second.byte_lengths.push_back(b["byteLength"].get<size_t>());
    }
  }

  std::string refuse(const std::string& uri, const std::string& why) {
    const Buffer& buffer = buffers_.at(uri);
    if (error_.empty())
      error_ = "buffer " + std::to_string(buffer.index) + " URI '" + buffer.written + "': " + why;
    return std::string();
  }

  // The resolved path of a buffer URI, or empty (and error_ set).
  std::string resolve(const std::string& uri) {
    namespace fs = std::filesystem;
    if (uri.empty()) return refuse(uri, "is empty");
    if (uri.find('\0') != std::string::npos) return refuse(uri, "contains a NUL byte");
    if (uri.find("://") != std::string::npos || uri.rfind("file:", 0) == 0)
      return refuse(uri, "is not a relative file path (only files inside the resource root are read)");
    if (uri[0] == '/')
      return refuse(uri, "absolute paths are refused (name the file relative to the glTF file)");
    const fs::path full = (base_ / uri).lexically_normal();
    if (!within(full, root_)) return refuse(uri, "leads outside the resource root '" + root_.string() + "'");
    const std::string not_regular = "is not a regular file (a folder, FIFO, socket or device is never read)";
    if (!full.has_filename()) return refuse(uri, not_regular);
    fs::path current = root_;
    for (const fs::path& part : full.lexically_relative(root_)) {
      if (part.empty() || part == ".") continue;
      const fs::path next = current / part;
      struct stat st;
      if (::lstat(next.c_str(), &st) != 0)
        return refuse(uri, "not found (or not accessible) in the resource root");
      if (S_ISLNK(st.st_mode)) {
        std::error_code ec;
        const fs::path target = fs::canonical(next, ec);
        if (ec || !within(target, root_))
          return refuse(uri, "is a symbolic link that does not lead to a file inside the resource root");
        current = target;
      } else {
        current = next;
      }
    }
    struct stat st;
    if (::lstat(current.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return refuse(uri, not_regular);
    const std::string path = current.string();
    resolved_[path] = {uri, st.st_dev, st.st_ino};
    return path;
  }

  static std::string expand_path(const std::string& path, void* user) {
    GltfFiles& self = *static_cast<GltfFiles*>(user);
    if (self.root_.empty()) {  // memory: tinygltf's first candidate is the URI itself
      if (self.buffers_.count(path))
        self.refuse(path,
                    "cannot be read when importing from memory (only data: URIs and a GLB's binary chunk can "
                    "be read)");
      return std::string();
    }
    // tinygltf tries BASE/URI, then ./URI (the working directory: never).
    if (path.compare(0, self.prefix_.size(), self.prefix_) != 0) return std::string();
    const std::string uri = path.substr(self.prefix_.size());
    if (!self.buffers_.count(uri)) return std::string();  // an image: never read
    return self.resolve(uri);
  }

  static bool file_exists(const std::string& path, void* user) {
    return static_cast<GltfFiles*>(user)->resolved_.count(path) != 0;
  }

  static bool read_file(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                        void* user) {
    GltfFiles& self = *static_cast<GltfFiles*>(user);
    const auto found = self.resolved_.find(path);
    if (found == self.resolved_.end()) return false;
    const std::string& uri = found->second.uri;
    const auto failed = [&](const std::string& why) {
      self.refuse(uri, why);
      if (err) *err += "refused\n";
      return false;
    };
    // O_NONBLOCK: a FIFO swapped in after the check cannot block the open.
    const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0) return failed("cannot be opened");
    struct stat st;
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) || st.st_dev != found->second.device ||
        st.st_ino != found->second.inode) {
      ::close(fd);
      return failed("changed while it was being opened");
    }
    const std::vector<size_t>& lengths = self.buffers_.at(uri).byte_lengths;
    const size_t size = static_cast<size_t>(st.st_size);
    // (Several buffers may share a file only with one byteLength: tinygltf would name
    // the file's size in its mismatch message.)
    if (lengths.empty() || std::find_if(lengths.begin(), lengths.end(),
                                        [&](size_t length) { return length != size; }) != lengths.end()) {
      ::close(fd);
      return failed("the file's size does not match the buffer's byteLength");
    }
    out->resize(size);
    size_t done = 0;
    while (done < size) {
      const ssize_t n = ::read(fd, out->data() + done, size - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      done += static_cast<size_t>(n);
    }
    ::close(fd);
    if (done != size) return failed("read error");
    self.read_.push_back({path, uint32_t(lrc::format::InputRole::buffer), uint64_t(size),
                          lrc::format::fnv1a64(out->data(), size)});
    return true;
  }

  static bool no_write(std::string*, const std::string&, const std::vector<unsigned char>&, void*) {
    return false;
  }

  std::map<std::string, Buffer> buffers_;     // by decoded URI
  std::map<std::string, Resolved> resolved_;  // by resolved path
  std::vector<InputFile> read_;
  std::filesystem::path root_, base_;
  std::string tinygltf_base_, prefix_, error_;
};

// tinygltf's warnings about the image files it was not given (images are unused).
std::string without_image_warnings(const std::string& warn) {
  std::string out;
  size_t begin = 0;
  while (begin < warn.size()) {
    size_t end = warn.find('\n', begin);
    if (end == std::string::npos) end = warn.size();
    const std::string line = warn.substr(begin, end - begin);
    if (line.rfind("File not found : ", 0) != 0 &&
        line.rfind("Failed to load external 'uri' for image[", 0) != 0)
      out += line + "\n";
    begin = end + 1;
  }
  return out;
}

struct AccessorData {
  const unsigned char* data = nullptr;
  size_t stride = 0;
  size_t count = 0;
};

class GltfReader {
 public:
  GltfReader(const tinygltf::Model& model, const std::string& name) : model_(model), name_(name) {}

  // Bounds-checked view of an accessor's elements, each `element_size` bytes.
  AccessorData view(int accessor_index, size_t element_size, const std::string& what) const {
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
      fail(what + ": " + view_name + " byteStride " + std::to_string(result.stride) +
           " is smaller than the " + std::to_string(element_size) + "-byte elements of accessor " +
           std::to_string(accessor_index));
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

uint32_t load_index(const unsigned char* p, int component_type) {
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

// Corner list of a primitive's triangles in primitive-local vertex indices.
std::vector<uint32_t> primitive_indices(const GltfReader& reader, const tinygltf::Primitive& primitive,
                                        size_t vertex_count, const std::string& what) {
  std::vector<uint32_t> indices;
  if (primitive.indices < 0) {  // non-indexed: vertex i is the i-th corner
    indices.resize(vertex_count);
    for (size_t i = 0; i < vertex_count; ++i) indices[i] = static_cast<uint32_t>(i);
    return indices;
  }
  const tinygltf::Accessor& accessor = reader.accessor(primitive.indices, what + " indices");
  size_t size = 0;
  switch (accessor.componentType) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      size = 1;
      break;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      size = 2;
      break;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      size = 4;
      break;
    default:
      reader.fail(what + ": index component type " + std::to_string(accessor.componentType) +
                  " is not an unsigned integer type");
  }
  if (accessor.type != TINYGLTF_TYPE_SCALAR) reader.fail(what + ": index accessor is not SCALAR");
  const AccessorData data = reader.view(primitive.indices, size, what + " indices");
  indices.resize(data.count);
  for (size_t i = 0; i < data.count; ++i) {
    indices[i] = load_index(data.data + i * data.stride, accessor.componentType);
    if (indices[i] >= vertex_count)
      reader.fail(what + ": index " + std::to_string(indices[i]) + " (element " + std::to_string(i) +
                  ") out of range (primitive has " + std::to_string(vertex_count) + " vertices)");
  }
  return indices;
}

// Triangles from the corner list, by primitive mode. Strip and fan triangles that
// repeat a vertex are the usual strip-restart padding and are dropped.
std::vector<Face> primitive_triangles(const std::vector<uint32_t>& corners, int mode,
                                      const GltfReader& reader, const std::string& what) {
  std::vector<Face> triangles;
  if (mode == TINYGLTF_MODE_TRIANGLES) {
    if (corners.size() % 3 != 0)
      reader.fail(what + ": " + std::to_string(corners.size()) +
                  " indices is not a multiple of 3 (truncated triangle list)");
    for (size_t i = 0; i + 2 < corners.size(); i += 3)
      triangles.push_back({corners[i], corners[i + 1], corners[i + 2]});
    return triangles;
  }
  for (size_t i = 0; i + 2 < corners.size(); ++i) {
    Face face = mode == TINYGLTF_MODE_TRIANGLE_FAN ? Face{corners[0], corners[i + 1], corners[i + 2]}
                : i % 2 == 0                       ? Face{corners[i], corners[i + 1], corners[i + 2]}
                             : Face{corners[i + 1], corners[i], corners[i + 2]};  // keep the strip's winding
    if (face[0] != face[1] && face[1] != face[2] && face[0] != face[2]) triangles.push_back(face);
  }
  return triangles;
}

// A render vertex's POSITION bits and its instance (bits[3]): the welding key.
struct PositionBits {
  uint32_t bits[4];
  bool operator==(const PositionBits& o) const { return std::memcmp(bits, o.bits, sizeof bits) == 0; }
};

struct PositionBitsHash {
  size_t operator()(const PositionBits& p) const {
    uint64_t h = 1469598103934665603ull;
    for (uint32_t b : p.bits) h = (h ^ b) * 1099511628211ull;
    return static_cast<size_t>(h);
  }
};

// tinygltf converts its JSON recursively: extras nested 20,000 deep overflow the
// stack inside it. glTF's own structure nests about 6 levels; this leaves room for
// deep extras while staying far below what a 1 MB stack survives (~10,000, less
// under ASan).
constexpr size_t kMaxGltfJsonDepth = 256;

// The JSON text of a .gltf, or of a .glb's JSON chunk (clipped to the file; a bad
// chunk length is left to tinygltf), scanned before any parser sees it.
void check_gltf_nesting(std::string_view bytes, bool binary, const std::string& name) {
  std::string_view text = bytes;
  size_t base = 0;
  if (binary) {
    if (bytes.size() < 20) return;  // tinygltf refuses it
    uint32_t json_length = 0;
    std::memcpy(&json_length, bytes.data() + 12, 4);
    base = 20;
    text = bytes.substr(base, std::min<size_t>(json_length, bytes.size() - base));
  }
  const size_t at = json_nesting_overflow(text, kMaxGltfJsonDepth);
  if (at != std::string_view::npos)
    throw Error(name + ": cannot read glTF: " + json_nesting_message(kMaxGltfJsonDepth, base + at));
}

// tinygltf 2.7 checks a GLB's BIN chunk as `json end + chunk length <= file length`,
// forgetting the chunk's own 8-byte header, and then copies buffers out of it: up to
// 8 bytes past the end of the input (found by fuzz_import_gltf's number mutator).
void check_glb_bin_chunk(std::string_view bytes, const std::string& name) {
  if (bytes.size() < 20) return;  // tinygltf refuses it
  uint32_t length = 0, json_length = 0, bin_length = 0;
  std::memcpy(&length, bytes.data() + 8, 4);
  std::memcpy(&json_length, bytes.data() + 12, 4);
  const uint64_t end = std::min<uint64_t>(length, bytes.size());
  const uint64_t bin_header = 20ull + json_length;
  if (bin_header + 8 > end) return;  // no BIN chunk, or one tinygltf refuses
  std::memcpy(&bin_length, bytes.data() + bin_header, 4);
  if (bin_header + 8 + bin_length > end)
    throw Error(name + ": cannot read glTF: the GLB binary chunk (" + std::to_string(bin_length) +
                " bytes at byte " + std::to_string(bin_header + 8) + ") runs past the end of the file (" +
                std::to_string(end) + " bytes)");
}

// ---- Node hierarchy, skins and animations (docs/skins.md) -----------------------

// A node's local transform: its matrix, or T * R * S.
JointTransform node_trs(const tinygltf::Node& node, size_t index, const GltfReader& reader);

Eigen::Matrix4d node_matrix(const tinygltf::Node& node, size_t index, const GltfReader& reader) {
  const std::string what = "node " + std::to_string(index);
  if (node.matrix.empty()) return node_trs(node, index, reader).matrix();
  if (node.matrix.size() != 16)
    reader.fail(what + ": matrix has " + std::to_string(node.matrix.size()) + " values (expected 16)");
  Eigen::Matrix4d m;
  for (int i = 0; i < 16; ++i) m(i % 4, i / 4) = node.matrix[size_t(i)];  // column-major
  if (!m.allFinite()) reader.fail(what + ": matrix has a non-finite value");
  return m;
}

JointTransform node_trs(const tinygltf::Node& node, size_t index, const GltfReader& reader) {
  const std::string what = "node " + std::to_string(index);
  JointTransform t;
  if (!node.matrix.empty()) {
    // A TRS node written as a matrix: decomposed (scale signs folded into x when det < 0).
    const Eigen::Matrix4d m = node_matrix(node, index, reader);
    Eigen::Matrix3d linear = m.topLeftCorner<3, 3>();
    t.translation = m.topRightCorner<3, 1>();
    for (int c = 0; c < 3; ++c) t.scale[c] = linear.col(c).norm();
    if (linear.determinant() < 0) t.scale[0] = -t.scale[0];
    if (!(t.scale.cwiseAbs().minCoeff() > 0)) reader.fail(what + ": matrix is singular (a zero scale)");
    const Eigen::Matrix3d rotation = linear * t.scale.cwiseInverse().asDiagonal();
    if (!(rotation.transpose() * rotation).isApprox(Eigen::Matrix3d::Identity(), 1e-5))
      reader.fail(what +
                  ": matrix is not a translation * rotation * scale (it shears); joints need TRS transforms");
    t.rotation = Eigen::Quaterniond(rotation).normalized();
    return t;
  }
  if (!node.translation.empty()) {
    if (node.translation.size() != 3) reader.fail(what + ": translation needs 3 values");
    t.translation = Eigen::Vector3d(node.translation[0], node.translation[1], node.translation[2]);
  }
  if (!node.rotation.empty()) {
    if (node.rotation.size() != 4) reader.fail(what + ": rotation needs 4 values (x, y, z, w)");
    t.rotation = Eigen::Quaterniond(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
    if (!t.rotation.coeffs().allFinite() || !(t.rotation.norm() > 0))
      reader.fail(what + ": rotation is not a unit quaternion");
    t.rotation.normalize();
  }
  if (!node.scale.empty()) {
    if (node.scale.size() != 3) reader.fail(what + ": scale needs 3 values");
    t.scale = Eigen::Vector3d(node.scale[0], node.scale[1], node.scale[2]);
  }
  if (!t.translation.allFinite() || !t.scale.allFinite())
    reader.fail(what + ": non-finite translation or scale");
  return t;
}

// Every node's parent and world matrix (nodes outside the scene included), and the
// scene's nodes in depth-first order.
struct NodeGraph {
  std::vector<int> parent;  // -1: a root
  std::vector<Eigen::Matrix4d> world;
  std::vector<int> scene_order;  // the scene's nodes, depth first, children in file order
};

NodeGraph node_graph(const tinygltf::Model& model, const GltfReader& reader) {
  const size_t n = model.nodes.size();
  NodeGraph g;
  g.parent.assign(n, -1);
  for (size_t i = 0; i < n; ++i)
    for (int c : model.nodes[i].children) {
      if (c < 0 || size_t(c) >= n)
        reader.fail("node " + std::to_string(i) + ": child " + std::to_string(c) + " does not exist");
      if (g.parent[size_t(c)] >= 0)
        reader.fail("node " + std::to_string(c) + " has two parents (nodes " +
                    std::to_string(g.parent[size_t(c)]) + " and " + std::to_string(i) + ")");
      g.parent[size_t(c)] = int(i);
    }
  // Parents before children (a breadth-first walk from the roots); a node never
  // reached sits on a cycle.
  std::vector<int> order;
  for (size_t i = 0; i < n; ++i)
    if (g.parent[i] < 0) order.push_back(int(i));
  for (size_t k = 0; k < order.size(); ++k)
    for (int c : model.nodes[size_t(order[k])].children) order.push_back(c);
  if (order.size() != n) {
    std::vector<uint8_t> reached(n, 0);
    for (int v : order) reached[size_t(v)] = 1;
    const size_t first = size_t(std::find(reached.begin(), reached.end(), 0) - reached.begin());
    reader.fail("the node hierarchy has a cycle through node " + std::to_string(first));
  }
  g.world.assign(n, Eigen::Matrix4d::Identity());
  for (int v : order) {
    const Eigen::Matrix4d local = node_matrix(model.nodes[size_t(v)], size_t(v), reader);
    g.world[size_t(v)] =
        g.parent[size_t(v)] < 0 ? local : Eigen::Matrix4d(g.world[size_t(g.parent[size_t(v)])] * local);
  }
  // The scene: the default one, else scene 0, else every root node.
  std::vector<int> roots;
  if (!model.scenes.empty()) {
    const size_t s = model.defaultScene >= 0 && size_t(model.defaultScene) < model.scenes.size()
                         ? size_t(model.defaultScene)
                         : 0;
    for (int r : model.scenes[s].nodes) {
      if (r < 0 || size_t(r) >= n)
        reader.fail("scene " + std::to_string(s) + ": node " + std::to_string(r) + " does not exist");
      if (g.parent[size_t(r)] >= 0)
        reader.fail("scene " + std::to_string(s) + ": node " + std::to_string(r) + " is not a root node");
      roots.push_back(r);
    }
  } else {
    for (size_t i = 0; i < n; ++i)
      if (g.parent[i] < 0) roots.push_back(int(i));
  }
  std::vector<uint8_t> seen(n, 0);
  std::vector<int> stack(roots.rbegin(), roots.rend());
  while (!stack.empty()) {
    const int v = stack.back();
    stack.pop_back();
    if (seen[size_t(v)]) reader.fail("scene lists node " + std::to_string(v) + " twice");
    seen[size_t(v)] = 1;
    g.scene_order.push_back(v);
    const std::vector<int>& children = model.nodes[size_t(v)].children;
    for (auto it = children.rbegin(); it != children.rend(); ++it) stack.push_back(*it);
  }
  return g;
}

// Where the chosen mesh is placed: every scene node instancing it, in scene order.
// A skinned instance is imported alone (the first one); a mesh no node instances is
// imported as stored.
struct MeshInstance {
  int node = -1;
  int skin = -1;
  int mesh = 0;  // the glTF mesh it places
  Eigen::Matrix4d world = Eigen::Matrix4d::Identity();
};

std::vector<MeshInstance> mesh_instances(const tinygltf::Model& model, const NodeGraph& graph, int mesh_index,
                                         const std::string& name, std::vector<std::string>& warnings) {
  std::vector<MeshInstance> all;
  for (int v : graph.scene_order) {
    const tinygltf::Node& node = model.nodes[size_t(v)];
    if (node.mesh != mesh_index) continue;
    MeshInstance instance{v, node.skin, mesh_index, graph.world[size_t(v)]};
    if (instance.skin >= 0 && size_t(instance.skin) >= model.skins.size())
      throw Error(name + ": node " + std::to_string(v) + ": skin " + std::to_string(instance.skin) +
                  " does not exist");
    all.push_back(instance);
  }
  if (all.empty()) {
    if (!model.nodes.empty())
      warnings.push_back(name + ": no node of the scene instances mesh " + std::to_string(mesh_index) +
                         ": imported as stored (no node transform)");
    MeshInstance stored;
    stored.mesh = mesh_index;
    return {stored};
  }
  const auto skinned =
      std::find_if(all.begin(), all.end(), [](const MeshInstance& i) { return i.skin >= 0; });
  if (skinned == all.end()) return all;
  if (all.size() > 1)
    warnings.push_back(name + ": mesh " + std::to_string(mesh_index) + " is instanced by " +
                       std::to_string(all.size()) + " nodes; only the skinned node " +
                       std::to_string(skinned->node) + " is imported");
  return {*skinned};
}

// `--mesh NAME`: the one mesh of that name; an error lists the names when none or several have it.
int mesh_by_name(const tinygltf::Model& model, const std::string& wanted, const std::string& name) {
  std::vector<int> found;
  std::string names;
  for (size_t m = 0; m < model.meshes.size(); ++m) {
    if (model.meshes[m].name == wanted) found.push_back(int(m));
    if (m < 8) names += (m ? ", " : "") + std::to_string(m) + " \"" + model.meshes[m].name + "\"";
  }
  if (model.meshes.size() > 8) names += ", ...";
  if (found.size() == 1) return found[0];
  if (found.empty()) throw Error(name + ": no glTF mesh is named \"" + wanted + "\" (meshes: " + names + ")");
  throw Error(name + ": glTF meshes " + std::to_string(found[0]) + " and " + std::to_string(found[1]) +
              " are both named \"" + wanted + "\": choose one by index");
}

std::vector<GltfRenderSource::MeshInfo> mesh_infos(const tinygltf::Model& model, const NodeGraph& graph) {
  std::vector<GltfRenderSource::MeshInfo> out(model.meshes.size());
  for (size_t m = 0; m < model.meshes.size(); ++m)
    out[m].name = model.meshes[m].name, out[m].primitives = uint32_t(model.meshes[m].primitives.size());
  for (int v : graph.scene_order) {
    const tinygltf::Node& node = model.nodes[size_t(v)];
    if (node.mesh < 0 || size_t(node.mesh) >= out.size()) continue;
    GltfRenderSource::MeshInfo& info = out[size_t(node.mesh)];
    ++info.nodes;
    if (info.skin < 0 && node.skin >= 0) info.skin = node.skin;
  }
  return out;
}

// Only one mesh is imported: a character split over several meshes on one skin
// (body, eyes, clothes) loses the others, so they are named.
void warn_other_meshes_on_skin(const std::vector<GltfRenderSource::MeshInfo>& meshes, int imported, int skin,
                               const std::string& name, std::vector<std::string>& warnings) {
  std::string others;
  size_t count = 0;
  for (size_t m = 0; m < meshes.size(); ++m)
    if (int(m) != imported && meshes[m].skin == skin && count++ < 8)
      others += (others.empty() ? "" : ", ") + std::to_string(m) + " \"" + meshes[m].name + "\"";
  if (count)
    warnings.push_back(name + ": " + std::to_string(count) + " other mesh(es) bound to skin " +
                       std::to_string(skin) + " are not imported (" + others + (count > 8 ? ", ..." : "") +
                       "): only mesh " + std::to_string(imported) + " \"" + meshes[size_t(imported)].name +
                       "\" is; lrc-bake --mesh NAME|INDEX picks another");
}

std::string node_name(const tinygltf::Model& model, int node) {
  const std::string& n = model.nodes[size_t(node)].name;
  return n.empty() ? "joint" + std::to_string(node) : n;
}

// The skin's skeleton: its joints, plus any node on the path between two of them
// (so every joint's parent is a joint), plus, when the roots sit under different
// transforms, every ancestor of the roots. Parents before children, otherwise in
// the skin's order. skin_to_joint maps the skin's joint indices (JOINTS_n values).
struct SkinSkeleton {
  Skeleton skeleton;
  std::vector<uint32_t> skin_to_joint;
  std::vector<int> node_to_joint;  // per node, -1: not in the skeleton
};

SkinSkeleton read_skeleton(const tinygltf::Model& model, const NodeGraph& graph, int skin_index,
                           const GltfReader& reader) {
  const tinygltf::Skin& skin = model.skins[size_t(skin_index)];
  const std::string what = "skin " + std::to_string(skin_index);
  const size_t n = model.nodes.size();
  if (skin.joints.empty()) reader.fail(what + " has no joints");
  std::vector<uint8_t> member(n, 0);  // 1: a joint of the skin, 2: added
  for (size_t k = 0; k < skin.joints.size(); ++k) {
    const int node = skin.joints[k];
    if (node < 0 || size_t(node) >= n)
      reader.fail(what + ": joint " + std::to_string(k) + " names node " + std::to_string(node) +
                  ", which does not exist");
    if (member[size_t(node)])
      reader.fail(what + ": node " + std::to_string(node) + " is listed twice in joints");
    member[size_t(node)] = 1;
  }
  // Nodes between two joints. Each walk up from a joint stops at a member or at a
  // node an earlier walk found to have no member above it (no_member_above), so
  // every node is walked once: linear, where a walk to the root per joint was
  // quadratic (60,000 joints under a 60,000-node chain took 17.5 s).
  std::vector<uint8_t> no_member_above(n, 0);
  std::vector<int> path;
  for (int node : skin.joints) {
    path.clear();
    int a = graph.parent[size_t(node)];
    while (a >= 0 && !member[size_t(a)] && !no_member_above[size_t(a)]) {
      path.push_back(a);
      a = graph.parent[size_t(a)];
    }
    const bool joins = a >= 0 && member[size_t(a)];
    for (int p : path) (joins ? member : no_member_above)[size_t(p)] = joins ? 2 : 1;
  }
  const auto roots_of = [&] {
    std::vector<int> roots;
    for (size_t v = 0; v < n; ++v)
      if (member[v] && (graph.parent[v] < 0 || !member[size_t(graph.parent[v])])) roots.push_back(int(v));
    return roots;
  };
  const auto above = [&](int root) -> Eigen::Matrix4d {
    return graph.parent[size_t(root)] < 0 ? Eigen::Matrix4d::Identity()
                                          : graph.world[size_t(graph.parent[size_t(root)])];
  };
  std::vector<int> roots = roots_of();
  Eigen::Matrix4d above_roots = above(roots[0]);
  const bool shared = std::all_of(roots.begin(), roots.end(), [&](int r) {
    return (above(r) - above_roots).cwiseAbs().maxCoeff() <=
           1e-12 * std::max(1.0, above_roots.cwiseAbs().maxCoeff());
  });
  if (!shared) {  // a root's ancestors are no members; one marked by an earlier root has its own ancestors
                  // marked
    for (int r : roots)
      for (int a = graph.parent[size_t(r)]; a >= 0 && member[size_t(a)] != 2; a = graph.parent[size_t(a)])
        member[size_t(a)] = 2;
    above_roots = Eigen::Matrix4d::Identity();
  }
  // Emission order: the skin's joints in order, each after its not yet emitted
  // ancestors; then (only when every skin joint is emitted) nothing is left.
  SkinSkeleton out;
  out.node_to_joint.assign(n, -1);
  std::vector<int> order;
  for (int node : skin.joints) {
    std::vector<int> chain;
    for (int a = node; a >= 0 && member[size_t(a)] && out.node_to_joint[size_t(a)] < 0;
         a = graph.parent[size_t(a)])
      chain.push_back(a);
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
      out.node_to_joint[size_t(*it)] = int(order.size());
      order.push_back(*it);
    }
  }
  // Inverse bind matrices: MAT4 of FLOAT, one per joint; identity when absent.
  std::vector<Eigen::Matrix4d> inverse_bind(skin.joints.size(), Eigen::Matrix4d::Identity());
  if (skin.inverseBindMatrices >= 0) {
    const std::string ibm = what + " inverseBindMatrices";
    const tinygltf::Accessor& accessor = reader.accessor(skin.inverseBindMatrices, ibm);
    if (accessor.type != TINYGLTF_TYPE_MAT4 || accessor.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT)
      reader.fail(ibm + ": must be MAT4 of FLOAT");
    const AccessorData data = reader.view(skin.inverseBindMatrices, 16 * sizeof(float), ibm);
    if (data.count < skin.joints.size())
      reader.fail(ibm + ": " + std::to_string(data.count) + " matrices for " +
                  std::to_string(skin.joints.size()) + " joints");
    for (size_t k = 0; k < skin.joints.size(); ++k) {
      float m[16];
      std::memcpy(m, data.data + k * data.stride, sizeof m);
      for (int i = 0; i < 16; ++i) inverse_bind[k](i % 4, i / 4) = double(m[i]);
      if (!inverse_bind[k].allFinite())
        reader.fail(ibm + ": matrix " + std::to_string(k) + " has a non-finite value");
      // As the asset loader checks it: a singular or mirrored inverse bind cannot skin.
      const Eigen::Matrix3d linear = inverse_bind[k].topLeftCorner<3, 3>();
      const double norm = linear.norm();
      if (!(norm > 1e-6 && linear.determinant() > 1e-9 * norm * norm * norm &&
            inverse_bind[k].cwiseAbs().maxCoeff() <= 1e7))
        reader.fail(ibm + ": matrix " + std::to_string(k) + " (joint '" + node_name(model, skin.joints[k]) +
                    "', node " + std::to_string(skin.joints[k]) +
                    ") is singular, mirrored or beyond 1e7 (determinant " +
                    std::to_string(linear.determinant()) + ")");
    }
  }
  out.skin_to_joint.resize(skin.joints.size());
  for (size_t k = 0; k < skin.joints.size(); ++k)
    out.skin_to_joint[k] = uint32_t(out.node_to_joint[size_t(skin.joints[k])]);
  Skeleton& skeleton = out.skeleton;
  skeleton.above_roots = above_roots;
  for (int node : order) {
    Joint joint;
    joint.name = node_name(model, node);
    const int p = graph.parent[size_t(node)];
    joint.parent = p >= 0 ? out.node_to_joint[size_t(p)] : -1;
    joint.rest = node_trs(model.nodes[size_t(node)], size_t(node), reader);
    for (int c = 0; c < 3; ++c)  // the asset's range for rest scales (a zero scale collapses the joint)
      if (!(joint.rest.scale[c] > 1e-6 && joint.rest.scale[c] <= 1e4))
        reader.fail(what + ": joint '" + joint.name + "' (node " + std::to_string(node) + ") has scale " +
                    std::to_string(joint.rest.scale[c]) + " (a joint's scale must lie in (1e-6, 1e4])");
    skeleton.joints.push_back(joint);
  }
  for (size_t k = 0; k < skin.joints.size(); ++k)
    skeleton.joints[out.skin_to_joint[k]].inverse_bind = inverse_bind[k];
  return out;
}

// Per file vertex (the meshes' primitives concatenated), its joint influences in
// skeleton joints, merged, sorted, zero weights dropped and renormalized.
struct PrimitiveRange {
  int mesh = 0;
  size_t primitive = 0, offset = 0, count = 0;
};

SkinWeights read_influences(const tinygltf::Model& model, const GltfReader& reader,
                            const std::vector<PrimitiveRange>& ranges, const SkinSkeleton& skin,
                            const std::string& name, std::vector<std::string>& warnings) {
  SkinWeights out;
  out.begin.push_back(0);
  size_t off_sum = 0;
  std::string first_off_sum;
  for (const PrimitiveRange& range : ranges) {
    const tinygltf::Primitive& primitive = model.meshes[size_t(range.mesh)].primitives[range.primitive];
    const std::string what =
        "mesh " + std::to_string(range.mesh) + " primitive " + std::to_string(range.primitive);
    std::vector<std::vector<std::pair<uint32_t, double>>> influences(range.count);
    for (int set = 0;; ++set) {
      const auto joints = primitive.attributes.find("JOINTS_" + std::to_string(set));
      const auto weights = primitive.attributes.find("WEIGHTS_" + std::to_string(set));
      if (joints == primitive.attributes.end() && weights == primitive.attributes.end()) {
        if (set == 0) reader.fail(what + ": the mesh is skinned but the primitive has no JOINTS_0/WEIGHTS_0");
        break;
      }
      const std::string js = what + " JOINTS_" + std::to_string(set),
                        ws = what + " WEIGHTS_" + std::to_string(set);
      if (joints == primitive.attributes.end())
        reader.fail(ws + " has no matching JOINTS_" + std::to_string(set));
      if (weights == primitive.attributes.end())
        reader.fail(js + " has no matching WEIGHTS_" + std::to_string(set));
      const tinygltf::Accessor& ja = reader.accessor(joints->second, js);
      const tinygltf::Accessor& wa = reader.accessor(weights->second, ws);
      const size_t jsize = ja.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE    ? 1
                           : ja.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? 2
                                                                                        : 0;
      if (ja.type != TINYGLTF_TYPE_VEC4 || jsize == 0)
        reader.fail(js + ": must be VEC4 of UNSIGNED_BYTE or UNSIGNED_SHORT");
      const size_t wsize = wa.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT                             ? 4
                           : wa.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && wa.normalized  ? 1
                           : wa.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT && wa.normalized ? 2
                                                                                                         : 0;
      if (wa.type != TINYGLTF_TYPE_VEC4 || wsize == 0)
        reader.fail(ws + ": must be VEC4 of FLOAT, or of normalized UNSIGNED_BYTE or UNSIGNED_SHORT");
      const AccessorData jd = reader.view(joints->second, 4 * jsize, js);
      const AccessorData wd = reader.view(weights->second, 4 * wsize, ws);
      if (jd.count != range.count || wd.count != range.count)
        reader.fail(what + ": JOINTS_" + std::to_string(set) + "/WEIGHTS_" + std::to_string(set) + " have " +
                    std::to_string(jd.count) + "/" + std::to_string(wd.count) + " elements for " +
                    std::to_string(range.count) + " vertices");
      for (size_t v = 0; v < range.count; ++v)
        for (size_t c = 0; c < 4; ++c) {
          const uint32_t joint = load_index(jd.data + v * jd.stride + c * jsize, ja.componentType);
          double w = 0;
          const unsigned char* p = wd.data + v * wd.stride + c * wsize;
          if (wsize == 4) {
            float f;
            std::memcpy(&f, p, 4);
            w = double(f);
          } else {
            w = double(load_index(p, wa.componentType)) / (wsize == 1 ? 255.0 : 65535.0);
          }
          if (!std::isfinite(w) || w < 0)
            reader.fail(ws + ": vertex " + std::to_string(v) + " has weight " + std::to_string(w) +
                        " (weights must be finite and >= 0)");
          if (w == 0) continue;
          if (joint >= skin.skin_to_joint.size())
            reader.fail(js + ": vertex " + std::to_string(v) + " names joint " + std::to_string(joint) +
                        " (the skin has " + std::to_string(skin.skin_to_joint.size()) + " joints)");
          influences[v].emplace_back(skin.skin_to_joint[joint], w);
        }
    }
    for (size_t v = 0; v < range.count; ++v) {
      auto& list = influences[v];
      std::sort(list.begin(), list.end());
      double sum = 0;
      size_t kept = 0;
      for (size_t i = 0; i < list.size(); ++i) {
        sum += list[i].second;
        if (kept && list[kept - 1].first == list[i].first)
          list[kept - 1].second += list[i].second;
        else
          list[kept++] = list[i];
      }
      list.resize(kept);
      if (!(sum > 0))
        reader.fail(what + ": vertex " + std::to_string(v) +
                    " has all-zero skin weights (it follows no joint)");
      if (std::abs(sum - 1) > 1e-3 && off_sum++ == 0)
        first_off_sum = what + " vertex " + std::to_string(v) + ": " + std::to_string(sum);
      for (const auto& [joint, w] : list) {
        out.joint.push_back(joint);
        out.weight.push_back(w / sum);
      }
      out.begin.push_back(uint32_t(out.joint.size()));
    }
  }
  if (off_sum)
    warnings.push_back(name + ": " + std::to_string(off_sum) +
                       " vertices' skin weights do not sum to 1 (first: " + first_off_sum +
                       "); renormalized");
  return out;
}

// Values of a float (or, where `normalized_ok`, normalized integer) accessor of
// `width` components, as doubles.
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

std::vector<Animation> read_animations(const tinygltf::Model& model, const GltfReader& reader,
                                       const std::vector<int>& node_to_joint, const std::string& name,
                                       std::vector<std::string>& warnings) {
  std::vector<Animation> out;
  for (size_t a = 0; a < model.animations.size(); ++a) {
    const tinygltf::Animation& ga = model.animations[a];
    Animation animation;
    animation.name = ga.name.empty() ? "animation" + std::to_string(a) : ga.name;
    size_t off_skeleton = 0, morph = 0;
    for (size_t c = 0; c < ga.channels.size(); ++c) {
      const tinygltf::AnimationChannel& gc = ga.channels[c];
      const std::string what = "animation " + std::to_string(a) + " channel " + std::to_string(c);
      if (gc.target_path == "weights") {
        ++morph;
        continue;
      }
      if (gc.target_node < 0 || size_t(gc.target_node) >= node_to_joint.size() ||
          node_to_joint[size_t(gc.target_node)] < 0) {
        ++off_skeleton;
        continue;
      }
      AnimationChannel channel;
      channel.joint = uint32_t(node_to_joint[size_t(gc.target_node)]);
      size_t width = 3;
      int type = TINYGLTF_TYPE_VEC3;
      if (gc.target_path == "translation")
        channel.path = ChannelPath::translation;
      else if (gc.target_path == "scale")
        channel.path = ChannelPath::scale;
      else if (gc.target_path == "rotation")
        channel.path = ChannelPath::rotation, width = 4, type = TINYGLTF_TYPE_VEC4;
      else
        reader.fail(what + ": unknown target path \"" + gc.target_path + "\"");
      if (gc.sampler < 0 || size_t(gc.sampler) >= ga.samplers.size())
        reader.fail(what + ": sampler " + std::to_string(gc.sampler) + " does not exist");
      const tinygltf::AnimationSampler& sampler = ga.samplers[size_t(gc.sampler)];
      if (sampler.interpolation.empty() || sampler.interpolation == "LINEAR")
        channel.interpolation = Interpolation::linear;
      else if (sampler.interpolation == "STEP")
        channel.interpolation = Interpolation::step;
      else if (sampler.interpolation == "CUBICSPLINE")
        channel.interpolation = Interpolation::cubic_spline;
      else
        reader.fail(what + ": unknown interpolation \"" + sampler.interpolation + "\"");
      channel.times = read_values(reader, sampler.input, TINYGLTF_TYPE_SCALAR, 1, false, what + " input");
      if (channel.times.empty()) reader.fail(what + ": no keys");
      for (size_t k = 1; k < channel.times.size(); ++k)
        if (channel.times[k] < channel.times[k - 1])
          reader.fail(what + ": key " + std::to_string(k) + " time " + std::to_string(channel.times[k]) +
                      " is before key " + std::to_string(k - 1) + "'s " +
                      std::to_string(channel.times[k - 1]) + " (times must increase)");
      channel.values = read_values(reader, sampler.output, type, width, channel.path == ChannelPath::rotation,
                                   what + " output");
      const size_t per_key = (channel.interpolation == Interpolation::cubic_spline ? 3 : 1) * width;
      if (channel.values.size() != channel.times.size() * per_key)
        reader.fail(what + ": " + std::to_string(channel.values.size() / width) + " output values for " +
                    std::to_string(channel.times.size()) + " keys (" + sampler.interpolation + ")");
      animation.duration = std::max(animation.duration, channel.times.back());
      animation.channels.push_back(std::move(channel));
    }
    if (off_skeleton)
      warnings.push_back(name + ": animation \"" + animation.name + "\": " + std::to_string(off_skeleton) +
                         " channel(s) on nodes outside the skin's skeleton skipped");
    if (morph)
      warnings.push_back(name + ": animation \"" + animation.name + "\": " + std::to_string(morph) +
                         " morph-weight channel(s) skipped");
    if (!animation.channels.empty()) out.push_back(std::move(animation));
  }
  return out;
}

// One imported glTF mesh's file vertices and faces within the concatenation over
// the imported meshes (each mesh read once, however many nodes instance it).
struct MeshPart {
  size_t file_begin = 0, file_count = 0, face_begin = 0, face_end = 0;
};

// The render vertices of every instance, instance after instance (each a copy of
// its mesh's part; faces likewise), welded per instance by POSITION bits; positions
// placed by the node's world matrix, or for skinned meshes by the skin at the rest
// pose, and the rig. `result.render.faces` holds the parts' file faces on entry.
// Skinned instances are one per mesh, in part order, so there a render vertex's
// index is its file vertex's.
void place_and_weld(const tinygltf::Model& model, const GltfReader& reader,
                    const std::vector<PrimitiveRange>& ranges,
                    const std::vector<Eigen::Vector3f>& file_positions, const std::vector<MeshPart>& parts,
                    const std::vector<MeshInstance>& instances, const std::vector<size_t>& instance_part,
                    const NodeGraph& graph, const std::string& name, ImportedMesh& result) {
  size_t render_count = 0;
  for (size_t k = 0; k < instances.size(); ++k) {
    const size_t count = parts[instance_part[k]].file_count;
    if (count > UINT32_MAX - 1 - render_count)
      reader.fail("mesh " + std::to_string(instances[k].mesh) + ": more than 2^32 vertices over the " +
                  std::to_string(instances.size()) + " instances imported");
    render_count += count;
  }
  const std::vector<Face> file_faces = std::move(result.render.faces);
  result.render.faces.clear();
  std::unordered_map<PositionBits, uint32_t, PositionBitsHash> welded;
  std::vector<uint32_t> first,
      first_file;  // per welded vertex: its first render vertex, that one's file vertex
  std::vector<size_t> first_instance;
  result.render.render_to_vertex.reserve(render_count);
  for (size_t k = 0; k < instances.size(); ++k) {
    const MeshPart& part = parts[instance_part[k]];
    const uint32_t render_begin = uint32_t(result.render.render_to_vertex.size());
    const uint32_t shift = render_begin - uint32_t(part.file_begin);
    for (size_t f = part.face_begin; f < part.face_end; ++f) {
      Face face = file_faces[f];
      for (uint32_t& index : face) index += shift;
      result.render.faces.push_back(face);
    }
    for (size_t r = part.file_begin; r < part.file_begin + part.file_count; ++r) {
      PositionBits key;
      std::memcpy(key.bits, file_positions[r].data(), 3 * sizeof(uint32_t));
      key.bits[3] = uint32_t(k);
      const auto [it, added] = welded.emplace(key, static_cast<uint32_t>(first.size()));
      if (added) {
        first.push_back(uint32_t(result.render.render_to_vertex.size()));
        first_file.push_back(uint32_t(r));
        first_instance.push_back(k);
      }
      result.render.render_to_vertex.push_back(it->second);
    }
  }
  std::vector<Eigen::Vector3d>& positions = result.mesh.positions;
  const bool skinned = instances[0].skin >= 0;
  if (!skinned) {
    positions.resize(first.size());
    for (size_t v = 0; v < first.size(); ++v) {
      const MeshInstance& instance = instances[first_instance[v]];
      positions[v] = (instance.world * file_positions[first_file[v]].cast<double>().homogeneous()).head<3>();
      if (!positions[v].allFinite())
        reader.fail("node " + std::to_string(instance.node) + ": its world transform makes vertex " +
                    std::to_string(first_file[v] - parts[instance_part[first_instance[v]]].file_begin) +
                    " non-finite");
    }
    if (!model.animations.empty())
      result.warnings.push_back(name + ": animations ignored (mesh " + std::to_string(instances[0].mesh) +
                                " is not skinned)");
    return;
  }
  const SkinSkeleton skin = read_skeleton(model, graph, instances[0].skin, reader);
  const SkinWeights file_weights = read_influences(model, reader, ranges, skin, name, result.warnings);
  const size_t file_count = file_positions.size();
  Rig& rig = result.rig;
  rig.skeleton = skin.skeleton;
  rig.weights.begin.push_back(0);
  for (uint32_t r : first_file) {
    for (uint32_t i = file_weights.begin[r]; i < file_weights.begin[r + 1]; ++i) {
      rig.weights.joint.push_back(file_weights.joint[i]);
      rig.weights.weight.push_back(file_weights.weight[i]);
    }
    rig.weights.begin.push_back(uint32_t(rig.weights.joint.size()));
    rig.bind_positions.push_back(file_positions[r].cast<double>());
  }
  // Welded file vertices should agree on their weights; the first one's are used.
  size_t disagree = 0;
  std::string example;
  for (size_t r = 0; r < file_count; ++r) {
    const uint32_t v = result.render.render_to_vertex[r], f = first[v];
    if (f == r) continue;
    bool same = file_weights.begin[r + 1] - file_weights.begin[r] ==
                file_weights.begin[f + 1] - file_weights.begin[f];
    for (uint32_t i = 0; same && i < file_weights.begin[r + 1] - file_weights.begin[r]; ++i)
      same = file_weights.joint[file_weights.begin[r] + i] == file_weights.joint[file_weights.begin[f] + i] &&
             std::abs(file_weights.weight[file_weights.begin[r] + i] -
                      file_weights.weight[file_weights.begin[f] + i]) <= 1e-4;
    if (!same && disagree++ == 0)
      example = "render vertices " + std::to_string(f) + " and " + std::to_string(r) + " (welded vertex " +
                std::to_string(v) + ")";
  }
  if (disagree)
    result.warnings.push_back(name + ": " + std::to_string(disagree) +
                              " render vertices welded by position have other skin weights than " +
                              "the first render vertex at that position (first: " + example +
                              "); the first one's weights are used");
  positions = linear_blend_skinning(rig.bind_positions, rig.weights,
                                    skinning_matrices(rig.skeleton, rig.skeleton.rest_world()));
  for (size_t v = 0; v < positions.size(); ++v)
    if (!positions[v].allFinite())
      reader.fail("skinned rest position of welded vertex " + std::to_string(v) + " is not finite");
  rig.animations = read_animations(model, reader, skin.node_to_joint, name, result.warnings);
  if (model.skins.size() > 1)
    result.warnings.push_back(name + ": the file has " + std::to_string(model.skins.size()) +
                              " skins; only skin " + std::to_string(instances[0].skin) + " (of node " +
                              std::to_string(instances[0].node) + ") is imported");
}

// ---- Render attributes, per primitive (TEXCOORD_n, NORMAL, TANGENT) ----

// One primitive's render attributes, indexed like its POSITION accessor.
struct PrimitiveAttributes {
  uint32_t primitive = 0, instance = 0;       // the glTF primitive, the instance (GltfRenderSource)
  size_t vertex_begin = 0, vertex_count = 0;  // in the concatenated render vertex list
  size_t face_begin = 0, face_end = 0;        // in RenderTopology::faces
  std::vector<std::vector<Eigen::Vector2f>> uv_sets;
  std::vector<Eigen::Vector3f> normals;   // empty: no NORMAL, flat-shaded by glTF's definition
  std::vector<Eigen::Vector4f> tangents;  // empty: no TANGENT
};

// `components` floats per element of accessor `index`: FLOAT, or (for texture
// coordinates, as glTF allows) normalized UNSIGNED_BYTE / UNSIGNED_SHORT.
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

PrimitiveAttributes read_primitive_attributes(const GltfReader& reader, const tinygltf::Primitive& primitive,
                                              size_t count, const std::string& what) {
  PrimitiveAttributes out;
  out.vertex_count = count;
  for (int set = 0;; ++set) {
    const auto found = primitive.attributes.find("TEXCOORD_" + std::to_string(set));
    if (found == primitive.attributes.end()) break;
    const std::vector<float> f = read_floats(reader, found->second, TINYGLTF_TYPE_VEC2, 2, true, count,
                                             what + " TEXCOORD_" + std::to_string(set));
    std::vector<Eigen::Vector2f>& uv = out.uv_sets.emplace_back(count);
    for (size_t v = 0; v < count; ++v) uv[v] = {f[2 * v], f[2 * v + 1]};
  }
  const auto normal = primitive.attributes.find("NORMAL");
  if (normal != primitive.attributes.end()) {
    const std::vector<float> f =
        read_floats(reader, normal->second, TINYGLTF_TYPE_VEC3, 3, false, count, what + " NORMAL");
    out.normals.resize(count);
    for (size_t v = 0; v < count; ++v) out.normals[v] = {f[3 * v], f[3 * v + 1], f[3 * v + 2]};
  }
  const auto tangent = primitive.attributes.find("TANGENT");
  if (tangent != primitive.attributes.end()) {
    const std::vector<float> f =
        read_floats(reader, tangent->second, TINYGLTF_TYPE_VEC4, 4, false, count, what + " TANGENT");
    out.tangents.resize(count);
    for (size_t v = 0; v < count; ++v) {
      out.tangents[v] = {f[4 * v], f[4 * v + 1], f[4 * v + 2], f[4 * v + 3]};
      if (std::fabs(std::fabs(f[4 * v + 3]) - 1.0f) > 1e-3f)
        reader.fail(what + " TANGENT: vertex " + std::to_string(v) +
                    " has handedness w = " + std::to_string(f[4 * v + 3]) + " (glTF requires +1 or -1)");
    }
  }
  return out;
}

// Per render vertex (after the flat split) its authored normal (NaN x: none) and
// whether it is a flat-shaded corner (a group of its own).
struct AuthoredNormals {
  std::vector<Eigen::Vector3f> normals;
  std::vector<uint8_t> flat;
};

// Builds the render attributes of every primitive and splits the corners of
// flat-shaded primitives (no NORMAL) into render vertices of their own, so each
// face corner can carry its face's normal. Runs after the welding, so the welded
// mesh is the same as without attributes; rewrites the render topology only.
AuthoredNormals apply_primitive_attributes(const std::vector<PrimitiveAttributes>& prims,
                                           RenderTopology& render, RenderAttributes& out,
                                           std::vector<GltfRenderSource::Vertex>& sources,
                                           std::vector<std::string>& warnings, const std::string& name) {
  size_t sets = 0;
  bool all_tangents = !prims.empty(), any_tangents = false, any_uv_missing = false;
  for (const PrimitiveAttributes& p : prims) {
    sets = std::max(sets, p.uv_sets.size());
    all_tangents = all_tangents && !p.tangents.empty();
    any_tangents = any_tangents || !p.tangents.empty();
  }
  for (const PrimitiveAttributes& p : prims) any_uv_missing = any_uv_missing || p.uv_sets.size() < sets;
  if (any_uv_missing)
    warnings.push_back(name +
                       ": some primitives lack TEXCOORD sets others have: their texture coordinates are 0");
  if (any_tangents && !all_tangents)
    warnings.push_back(name + ": TANGENT ignored (not every primitive has it)");
  std::vector<uint32_t> new_map;
  std::vector<Face> new_faces;
  AuthoredNormals authored;
  out.uv_sets.assign(sets, {});
  const auto push = [&](const PrimitiveAttributes& p, size_t v, bool flat) {
    new_map.push_back(render.render_to_vertex[p.vertex_begin + v]);
    for (size_t s = 0; s < sets; ++s)
      out.uv_sets[s].push_back(s < p.uv_sets.size() ? p.uv_sets[s][v] : Eigen::Vector2f::Zero());
    if (all_tangents) out.tangents.push_back(p.tangents[v]);
    authored.normals.push_back(flat ? Eigen::Vector3f::Constant(std::nanf("")) : p.normals[v]);
    authored.flat.push_back(flat);
    sources.push_back({p.instance, p.primitive, uint32_t(v)});
    return uint32_t(new_map.size() - 1);
  };
  for (const PrimitiveAttributes& p : prims) {
    if (!p.normals.empty()) {
      const uint32_t begin = uint32_t(new_map.size());
      for (size_t v = 0; v < p.vertex_count; ++v) push(p, v, false);
      for (size_t f = p.face_begin; f < p.face_end; ++f) {
        Face face = render.faces[f];
        for (uint32_t& c : face) c = c - uint32_t(p.vertex_begin) + begin;
        new_faces.push_back(face);
      }
      continue;
    }
    for (size_t f = p.face_begin; f < p.face_end; ++f) {  // flat: one render vertex per corner
      Face face;
      for (int c = 0; c < 3; ++c) face[c] = push(p, render.faces[f][c] - p.vertex_begin, true);
      new_faces.push_back(face);
    }
  }
  render.render_to_vertex = std::move(new_map);
  render.faces = std::move(new_faces);
  return authored;
}

// Every instance's copy of its mesh's primitives' attributes (`prims`, each with its
// part), in render-vertex order (place_and_weld appends instance k's vertices and
// faces after instance k - 1's), tangents carried into the instance's world (w
// kept). A skinned instance's tangents are skinned afterwards (skin_tangents), as
// its positions are.
std::vector<PrimitiveAttributes> instance_attributes(const std::vector<PrimitiveAttributes>& prims,
                                                     const std::vector<size_t>& prim_part,
                                                     const std::vector<MeshPart>& parts,
                                                     const std::vector<MeshInstance>& instances,
                                                     const std::vector<size_t>& instance_part) {
  std::vector<PrimitiveAttributes> all;
  size_t render_begin = 0, face_begin = 0;
  for (size_t k = 0; k < instances.size(); ++k) {
    const MeshPart& part = parts[instance_part[k]];
    const Eigen::Matrix3f linear =
        instances[k].skin >= 0 ? Eigen::Matrix3f::Identity()
                               : Eigen::Matrix3f(instances[k].world.topLeftCorner<3, 3>().cast<float>());
    for (size_t i = 0; i < prims.size(); ++i) {
      if (prim_part[i] != instance_part[k]) continue;
      PrimitiveAttributes copy = prims[i];
      copy.instance = uint32_t(k);
      copy.vertex_begin = copy.vertex_begin - part.file_begin + render_begin;
      copy.face_begin = copy.face_begin - part.face_begin + face_begin;
      copy.face_end = copy.face_end - part.face_begin + face_begin;
      for (Eigen::Vector4f& t : copy.tangents) {
        const Eigen::Vector3f d = linear * t.head<3>();
        if (d.norm() > 0) t.head<3>() = d.normalized();
      }
      all.push_back(std::move(copy));
    }
    render_begin += part.file_count;
    face_begin += part.face_end - part.face_begin;
  }
  return all;
}

// A skinned mesh's tangents in its rest pose: each carried by its welded vertex's
// blended skinning matrix (the same blend that placed the vertex), w kept.
void skin_tangents(const Rig& rig, const RenderTopology& render, RenderAttributes& attributes) {
  if (rig.empty() || attributes.tangents.empty()) return;
  const std::vector<Eigen::Matrix4d> skinning = skinning_matrices(rig.skeleton, rig.skeleton.rest_world());
  for (size_t r = 0; r < attributes.tangents.size(); ++r) {
    const uint32_t v = render.render_to_vertex[r];
    Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
    for (uint32_t i = rig.weights.begin[v]; i < rig.weights.begin[v + 1]; ++i)
      m += rig.weights.weight[i] * skinning[rig.weights.joint[i]].topLeftCorner<3, 3>();
    const Eigen::Vector3d d = m * attributes.tangents[r].head<3>().cast<double>();
    if (d.norm() > 0) attributes.tangents[r].head<3>() = d.normalized().cast<float>();
  }
}

}  // namespace

tinygltf::Model load_gltf_model(std::string_view bytes, bool binary, const std::string& name,
                                const std::string& base_dir, const std::string& root, std::string& warn,
                                std::vector<InputFile>* read) {
  if (bytes.size() > UINT_MAX) throw Error(name + ": file too large for the glTF loader");
  check_gltf_nesting(bytes, binary, name);
  if (binary) check_glb_bin_chunk(bytes, name);
  GltfFiles files(bytes, binary, name, base_dir, root);
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(skip_image, nullptr);
  loader.SetFsCallbacks(files.callbacks());
  tinygltf::Model model;
  std::string err;
  bool loaded = false;
  try {
    loaded = binary
                 ? loader.LoadBinaryFromMemory(&model, &err, &warn,
                                               reinterpret_cast<const unsigned char*>(bytes.data()),
                                               static_cast<unsigned int>(bytes.size()), files.tinygltf_base())
                 : loader.LoadASCIIFromString(&model, &err, &warn, bytes.data(),
                                              static_cast<unsigned int>(bytes.size()), files.tinygltf_base());
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    // tinygltf 2.7 throws on some malformed files instead of reporting them (a GLB
    // buffer with byteLength 0 reaches vector::at(0)); found by fuzz_import_gltf.
    throw Error(name + ": cannot read glTF: malformed file (the glTF loader stopped with: " + e.what() + ")");
  }
  // A refused URI: our message, not tinygltf's (which names sizes and paths).
  if (!files.error().empty()) throw Error(name + ": cannot read glTF: " + files.error());
  if (read) *read = files.read();
  warn = without_image_warnings(warn);
  while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
  while (!warn.empty() && (warn.back() == '\n' || warn.back() == ' ')) warn.pop_back();
  // glTF 1.0 (objects where 2.0 has arrays) reads as an empty 2.0 model: name the version.
  if (!model.asset.version.empty() && model.asset.version[0] != '2')
    throw Error(
        name + ": glTF " + model.asset.version.substr(0, 16) +
        " is not supported (lrc reads glTF 2.0; convert the file, e.g. with a glTF 1.0 to 2.0 converter)");
  if (!loaded) {
    if (err.empty()) err = "unknown error";
    throw Error(name + ": cannot read glTF: " + err);
  }
  return model;
}

ImportedMesh import_gltf(std::string_view bytes, bool binary, const std::string& name,
                         const std::string& base_dir, const std::string& root, int mesh_index,
                         const std::string& mesh_name) {
  std::string warn;
  std::vector<InputFile> buffers_read;
  const tinygltf::Model model = load_gltf_model(bytes, binary, name, base_dir, root, warn, &buffers_read);

  if (model.meshes.empty()) throw Error(name + ": glTF file has no meshes");
  // No mesh picked: mesh 0, with every other mesh bound to its skin.
  const bool whole_skin = mesh_index == -1 && mesh_name.empty();
  if (whole_skin) mesh_index = 0;
  if (!mesh_name.empty()) mesh_index = mesh_by_name(model, mesh_name, name);
  if (mesh_index < 0 || static_cast<size_t>(mesh_index) >= model.meshes.size())
    throw Error(name + ": glTF mesh " + std::to_string(mesh_index) + " does not exist (file has " +
                std::to_string(model.meshes.size()) + " meshes)");
  const GltfReader reader(model, name);

  ImportedMesh result;
  result.inputs = std::move(buffers_read);
  const NodeGraph graph = node_graph(model, reader);
  std::vector<MeshInstance> instances = mesh_instances(model, graph, mesh_index, name, result.warnings);
  result.gltf_source.meshes = mesh_infos(model, graph);
  const int skin = instances[0].skin;
  if (skin >= 0 && whole_skin) {
    // The character: every mesh on the skin (its first skinned node), in mesh order.
    std::vector<MeshInstance> bound;
    for (size_t m = 0; m < model.meshes.size(); ++m) {
      if (int(m) == mesh_index)
        bound.push_back(instances[0]);
      else if (result.gltf_source.meshes[m].skin == skin)
        bound.push_back(mesh_instances(model, graph, int(m), name, result.warnings)[0]);
    }
    instances = std::move(bound);
  } else if (skin >= 0) {
    warn_other_meshes_on_skin(result.gltf_source.meshes, mesh_index, skin, name, result.warnings);
  }
  // Each mesh read once (a part), instances naming their part.
  std::vector<MeshPart> parts;
  std::vector<int> part_mesh;
  std::vector<size_t> instance_part;
  for (const MeshInstance& instance : instances) {
    const auto found = std::find(part_mesh.begin(), part_mesh.end(), instance.mesh);
    instance_part.push_back(size_t(found - part_mesh.begin()));
    if (found == part_mesh.end()) part_mesh.push_back(instance.mesh);
  }
  std::vector<PrimitiveRange> primitive_ranges;
  std::vector<Eigen::Vector3f> render_positions;
  std::vector<PrimitiveAttributes> primitive_attributes;
  std::vector<size_t> attribute_part;
  size_t skipped = 0, with_targets = 0;
  for (const int part_index : part_mesh) {
    const tinygltf::Mesh& gltf_mesh = model.meshes[size_t(part_index)];
    MeshPart& part = parts.emplace_back();
    part.file_begin = render_positions.size();
    part.face_begin = result.render.faces.size();
    for (size_t p = 0; p < gltf_mesh.primitives.size(); ++p) {
      const tinygltf::Primitive& primitive = gltf_mesh.primitives[p];
      const std::string what = "mesh " + std::to_string(part_index) + " primitive " + std::to_string(p);
      const int mode =
          primitive.mode < 0 ? TINYGLTF_MODE_TRIANGLES : primitive.mode;  // absent means TRIANGLES
      if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
          mode != TINYGLTF_MODE_TRIANGLE_FAN) {
        ++skipped;
        continue;
      }
      const auto position = primitive.attributes.find("POSITION");
      if (position == primitive.attributes.end()) reader.fail(what + " has no POSITION attribute");
      const tinygltf::Accessor& accessor = reader.accessor(position->second, what + " POSITION");
      if (accessor.type != TINYGLTF_TYPE_VEC3 || accessor.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT)
        reader.fail(what + ": POSITION must be VEC3 of FLOAT (quantized positions are not supported)");
      const AccessorData data = reader.view(position->second, 3 * sizeof(float), what + " POSITION");
      if (!primitive.targets.empty()) ++with_targets;

      const size_t offset = render_positions.size();
      if (data.count > UINT32_MAX - offset) reader.fail(what + ": more than 2^32 vertices in the mesh");
      primitive_ranges.push_back({part_index, p, offset, data.count});
      for (size_t v = 0; v < data.count; ++v) {
        Eigen::Vector3f point;
        std::memcpy(point.data(), data.data + v * data.stride, 3 * sizeof(float));
        if (!point.allFinite())
          reader.fail(what + ": vertex " + std::to_string(v) + " has a non-finite coordinate");
        render_positions.push_back(point);
      }
      PrimitiveAttributes& attributes =
          primitive_attributes.emplace_back(read_primitive_attributes(reader, primitive, data.count, what));
      attribute_part.push_back(parts.size() - 1);
      attributes.primitive = uint32_t(p);
      attributes.vertex_begin = offset;
      attributes.face_begin = result.render.faces.size();
      const std::vector<uint32_t> corners = primitive_indices(reader, primitive, data.count, what);
      for (Face face : primitive_triangles(corners, mode, reader, what)) {
        for (uint32_t& index : face) index += static_cast<uint32_t>(offset);
        result.render.faces.push_back(face);
      }
      attributes.face_end = result.render.faces.size();
    }
    part.file_count = render_positions.size() - part.file_begin;
    part.face_end = result.render.faces.size();
  }
  if (result.render.faces.empty())
    throw Error(name + ": no faces (glTF mesh " + std::to_string(mesh_index) + " has no triangles)");

  place_and_weld(model, reader, primitive_ranges, render_positions, parts, instances, instance_part, graph,
                 name, result);
  result.mesh.faces.reserve(result.render.faces.size());
  for (const Face& face : result.render.faces)
    result.mesh.faces.push_back({result.render.render_to_vertex[face[0]],
                                 result.render.render_to_vertex[face[1]],
                                 result.render.render_to_vertex[face[2]]});

  const AuthoredNormals authored = apply_primitive_attributes(
      instance_attributes(primitive_attributes, attribute_part, parts, instances, instance_part),
      result.render, result.attributes, result.gltf_source.vertices, result.warnings, name);
  result.gltf_source.mesh = mesh_index;
  for (const MeshInstance& instance : instances) {
    result.gltf_source.instances.push_back({instance.node, instance.skin, instance.mesh, instance.world});
    result.gltf_source.meshes[size_t(instance.mesh)].imported = true;
  }
  skin_tangents(result.rig, result.render, result.attributes);
  result.attributes.normal_groups =
      normal_groups_from(result.render.render_to_vertex, authored.normals, authored.flat);

  if (skipped)
    result.warnings.push_back(name + ": " + std::to_string(skipped) + " point/line primitive(s) skipped");
  if (with_targets) result.warnings.push_back(name + ": morph targets ignored (POSITION used as stored)");
  if (!warn.empty()) result.warnings.push_back(name + ": glTF loader: " + warn);
  return result;
}

}  // namespace lrc::offline::detail

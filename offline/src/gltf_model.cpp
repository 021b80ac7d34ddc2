// The glTF loader (gltf_model.hpp): tinygltf behind the importer's checks and URI
// policy. Debian's libtinygltf ships the implementation as a shared library
// (TinyGLTF::TinyGLTF), so this file only includes the header; no
// TINYGLTF_IMPLEMENTATION is compiled here.
#include "gltf_model.hpp"
#include "json_nesting.hpp"
#include "lrc/format.hpp"

#include <tiny_gltf.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstring>
#include <exception>
#include <filesystem>
#include <map>
#include <new>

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
// 8 bytes past the end of the input.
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
    // buffer with byteLength 0 reaches vector::at(0)).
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

}  // namespace lrc::offline::detail

// Import dispatch (format from the extension, whole-file reading) and the atomic
// OBJ writer. The parsers themselves live in import_obj/off/ply/gltf.cpp.
#include "lrc/offline/import.hpp"

#include "import_common.hpp"
#include "import_formats.hpp"

#include "atomic_file.hpp"
#include "lrc/format.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>

#include <sys/stat.h>
#include <unistd.h>

namespace lrc::offline {

MeshFormat mesh_format_from_path(const std::string& path) {
  const size_t slash = path.find_last_of("/\\");
  const size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
    throw Error(path + ": unknown mesh format (no file extension; expected .obj, .off, .ply, .gltf or .glb)");
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == "obj") return MeshFormat::obj;
  if (ext == "off") return MeshFormat::off;
  if (ext == "ply") return MeshFormat::ply;
  if (ext == "gltf") return MeshFormat::gltf;
  if (ext == "glb") return MeshFormat::glb;
  throw Error(path + ": unknown mesh format '." + ext + "' (expected .obj, .off, .ply, .gltf or .glb)");
}

namespace {

std::string directory_of(const std::string& path) {
  const size_t slash = path.find_last_of("/\\");
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

ImportedMesh import_bytes(std::string_view bytes, MeshFormat format, const std::string& name,
                          const std::string& base_dir, const ImportOptions& options) {
  switch (format) {
    case MeshFormat::obj:
      return detail::import_obj(bytes, name);
    case MeshFormat::off:
      return detail::import_off(bytes, name);
    case MeshFormat::ply:
      return detail::import_ply(bytes, name);
    case MeshFormat::gltf:
    case MeshFormat::glb: {
      // URIs resolve beside the file (or, from memory, in the named root) and must
      // stay inside the resource root (default: that same folder).
      const std::string& base = base_dir.empty() ? options.resource_root : base_dir;
      const std::string& root = options.resource_root.empty() ? base_dir : options.resource_root;
      return detail::import_gltf(bytes, format == MeshFormat::glb, name, base, root, options.gltf_mesh,
                                 options.gltf_mesh_name);
    }
  }
  throw Error(name + ": unknown mesh format");
}

}  // namespace

void set_gltf_mesh(ImportOptions& options, const std::string& name_or_index) {
  const bool digits =
      !name_or_index.empty() && name_or_index.size() <= 9 &&
      std::all_of(name_or_index.begin(), name_or_index.end(), [](char c) { return c >= '0' && c <= '9'; });
  options.gltf_mesh = digits ? std::atoi(name_or_index.c_str()) : 0;
  options.gltf_mesh_name = digits ? std::string() : name_or_index;
}

ImportedMesh import_mesh_file(const std::string& path, const ImportOptions& options) {
  const MeshFormat format = mesh_format_from_path(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open (" + std::strerror(errno) + ")");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw Error(path + ": read error");
  ImportedMesh imported = import_bytes(bytes, format, path, directory_of(path), options);
  const InputFile mesh{path, uint32_t(lrc::format::InputRole::mesh), uint64_t(bytes.size()),
                       lrc::format::fnv1a64(bytes.data(), bytes.size())};
  imported.inputs.insert(imported.inputs.begin(), mesh);
  return imported;
}

ImportedMesh import_mesh_memory(const void* data, size_t size, MeshFormat format, const std::string& name,
                                const ImportOptions& options) {
  const std::string_view bytes(static_cast<const char*>(data), data ? size : 0);
  return import_bytes(bytes, format, name, std::string(), options);
}

void write_obj_file(const std::string& path, const std::vector<Eigen::Vector3d>& positions,
                    const std::vector<Face>& faces) {
  // Refuse to write a file that could not be read back.
  for (size_t v = 0; v < positions.size(); ++v)
    if (!detail::is_finite(positions[v]))
      throw Error(path + ": cannot write: vertex " + std::to_string(v) + " has a non-finite coordinate");
  for (size_t f = 0; f < faces.size(); ++f)
    for (uint32_t index : faces[f])
      if (index >= positions.size())
        throw Error(path + ": cannot write: face " + std::to_string(f) + " index " + std::to_string(index) +
                    " out of range (" + std::to_string(positions.size()) + " vertices)");

  // The one atomic writer (runtime/tools/atomic_file.hpp): readers never see a half-written file.
  tools::AtomicFile out(path);
  if (!out.file()) throw Error(out.error());
  for (const auto& p : positions) std::fprintf(out.file(), "v %.17g %.17g %.17g\n", p.x(), p.y(), p.z());
  for (const auto& f : faces) std::fprintf(out.file(), "f %u %u %u\n", f[0] + 1, f[1] + 1, f[2] + 1);
  const std::string problem =
      out.commit();  // a failed fprintf sets the stream's error flag, which commit() checks
  if (!problem.empty()) throw Error(problem);
}

}  // namespace lrc::offline

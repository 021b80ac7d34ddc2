// Import dispatch (format from the extension, whole-file reading) and the OBJ
// writer's text. The parsers themselves live in import_obj/off/ply/gltf.cpp.
#include "lrc/offline/import.hpp"

#include "gltf_container.hpp"
#include "import_common.hpp"
#include "import_formats.hpp"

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
  const std::string bytes = detail::read_file(path);
  ImportedMesh imported = import_bytes(bytes, format, path, detail::directory_of(path), options);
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

std::string obj_text(const std::vector<Eigen::Vector3d>& positions, const std::vector<Face>& faces,
                     const std::string& name) {
  // Refuse to write a file that could not be read back.
  for (size_t v = 0; v < positions.size(); ++v)
    if (!detail::is_finite(positions[v]))
      throw Error(name + ": cannot write: vertex " + std::to_string(v) + " has a non-finite coordinate");
  for (size_t f = 0; f < faces.size(); ++f)
    for (uint32_t index : faces[f])
      if (index >= positions.size())
        throw Error(name + ": cannot write: face " + std::to_string(f) + " index " + std::to_string(index) +
                    " out of range (" + std::to_string(positions.size()) + " vertices)");

  std::string text;
  char line[96];  // "v " and three %.17g (at most 24 characters each)
  for (const auto& p : positions)
    text.append(line, size_t(std::snprintf(line, sizeof line, "v %.17g %.17g %.17g\n", p.x(), p.y(), p.z())));
  for (const auto& f : faces)
    text.append(line, size_t(std::snprintf(line, sizeof line, "f %u %u %u\n", f[0] + 1, f[1] + 1, f[2] + 1)));
  return text;
}

}  // namespace lrc::offline

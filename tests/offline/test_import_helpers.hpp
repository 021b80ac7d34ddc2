// Shared by the import tests: import from a string, and capture an import's error message.
#pragma once

#include "lrc/offline/import.hpp"

#include <string>

namespace lrc::test {

inline offline::ImportedMesh import_string(const std::string& bytes, offline::MeshFormat format,
                                           const std::string& name = "test") {
  return offline::import_mesh_memory(bytes.data(), bytes.size(), format, name);
}

// The Error's message, or "<no error>" when the import succeeds.
inline std::string import_error(const std::string& bytes, offline::MeshFormat format,
                                const std::string& name = "test") {
  try {
    import_string(bytes, format, name);
  } catch (const offline::Error& e) {
    return e.what();
  }
  return "<no error>";
}

inline bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace lrc::test

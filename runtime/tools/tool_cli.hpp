// What every lrc command-line tool says the same way: `--version` (the runtime's
// release version and the asset format version it reads) and the lower-case
// extension of an output path. Header-only; the tools link lrc::runtime.
#pragma once

#include "lrc/lrc.hpp"

#include <cctype>
#include <string>

namespace lrc::tools {

// "lrc-bake 0.1.0 (asset format 1)\n": what `TOOL --version` prints to stdout.
inline std::string version_line(const std::string& tool) {
  return tool + " " + lrc::version_string() + " (asset format " + std::to_string(lrc::kFormatVersion) + ")\n";
}

// "obj" for "out/Mesh.OBJ"; empty when the file name has no extension.
inline std::string lower_extension(const std::string& path) {
  const size_t slash = path.find_last_of("/\\");
  const size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return {};
  std::string ext = path.substr(dot + 1);
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace lrc::tools

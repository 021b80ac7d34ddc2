// libFuzzer target: one mesh importer on arbitrary bytes, then validation and,
// for a valid mesh, topology; then the topology repair (lrc-morph --repair) on
// whatever was imported, and the same checks on its result. Importers report bad input by throwing
// lrc::offline::Error only; any other exception escaping is a bug and crashes.
// Built once per format: LRC_FUZZ_FORMAT_{obj,off,ply,gltf} (gltf: .glb when
// the input starts with the binary glTF magic).
#include "lrc/offline/import.hpp"
#include "lrc/offline/repair.hpp"
#include "lrc/offline/topology.hpp"
#include "lrc/offline/validate.hpp"

#include <cstdint>
#include <cstring>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace lrc::offline;
#if defined(LRC_FUZZ_FORMAT_obj)
  const MeshFormat format = MeshFormat::obj;
#elif defined(LRC_FUZZ_FORMAT_off)
  const MeshFormat format = MeshFormat::off;
#elif defined(LRC_FUZZ_FORMAT_ply)
  const MeshFormat format = MeshFormat::ply;
#elif defined(LRC_FUZZ_FORMAT_gltf)
  const MeshFormat format = size >= 4 && std::memcmp(data, "glTF", 4) == 0 ? MeshFormat::glb : MeshFormat::gltf;
#else
#error "define LRC_FUZZ_FORMAT_<format>"
#endif
  const std::vector<uint8_t> copy(data, data + size);  // exact-size heap copy for ASan
  try {
    const ImportedMesh imported = import_mesh_memory(copy.data(), copy.size(), format, "fuzz");
    // The importer's contract: finite coordinates, in-range indices.
    for (const Face& f : imported.mesh.faces)
      for (uint32_t v : f)
        if (v >= imported.mesh.positions.size()) __builtin_trap();
    for (uint32_t v : imported.render.render_to_vertex)
      if (v >= imported.mesh.positions.size()) __builtin_trap();
    const MeshReport report = validate_mesh(imported.mesh);
    if (report.ok()) (void)build_topology(imported.mesh);

    // The repair's contract: in-range indices and sources, no vertex split in a mesh
    // that already validates (it may only be re-oriented), and `remaining` empty
    // exactly when the repaired mesh validates.
    const MeshRepair plan = plan_repair(imported.mesh);
    const Mesh repaired = apply_repair(plan, imported.mesh);
    if (repaired.positions.size() != plan.source_vertex.size()) __builtin_trap();
    for (uint32_t v : plan.source_vertex)
      if (v >= imported.mesh.positions.size()) __builtin_trap();
    for (const Face& f : repaired.faces)
      for (uint32_t v : f)
        if (v >= repaired.positions.size()) __builtin_trap();
    if (report.ok() && plan.new_vertices != 0) __builtin_trap();
    const MeshReport after = validate_mesh(repaired);
    if (after.ok() != plan.remaining.empty()) __builtin_trap();
    if (after.ok()) (void)build_topology(repaired);
  } catch (const Error&) {
    // expected for bad input
  }
  return 0;
}

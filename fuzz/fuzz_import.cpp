// libFuzzer target: one mesh importer on arbitrary bytes, then validation and,
// for a valid mesh, topology; then the topology repair (lrc-morph --repair) on
// whatever was imported, and the same checks on its result. Importers report bad input by throwing
// lrc::offline::Error only; any other exception escaping is a bug and crashes.
// Built once per format: LRC_FUZZ_FORMAT_{obj,off,ply,gltf} (gltf: .glb when
// the input starts with the binary glTF magic). The glTF target also has a
// structure-aware mutator: byte mutations almost never turn a count or an offset
// into 2^64-4096, which is what wrapped the importer's bounds checks (issue 10).
#include "lrc/offline/import.hpp"
#include "lrc/offline/repair.hpp"
#include "lrc/offline/topology.hpp"
#include "lrc/offline/validate.hpp"

#include <cstdint>
#include <cstring>
#include <vector>

#if defined(LRC_FUZZ_FORMAT_gltf)
#include <nlohmann/json.hpp>

#include <random>
#include <string>
#include <string_view>

extern "C" size_t LLVMFuzzerMutate(uint8_t* data, size_t size, size_t max_size);

namespace {

// Sizes that wrap a product or a sum, sit on a type's limit or are just off one.
const uint64_t kExtremes[] = {0,           1,           3,           4,           12,          16,
                              252,         255,         256,         65535,       65536,       0x7fffffffu,
                              0x80000000u, 0xffffffffu, 1ull << 32,  (1ull << 60) + 1, 1ull << 62, 1ull << 63,
                              UINT64_MAX - 4095, UINT64_MAX - 47, UINT64_MAX - 1, UINT64_MAX};

void collect_numbers(nlohmann::json& j, std::vector<nlohmann::json*>& out, int depth) {
  if (j.is_number()) out.push_back(&j);
  if (depth > 32 || !j.is_structured()) return;
  for (nlohmann::json& child : j) collect_numbers(child, out, depth + 1);
}

// Sets one to three numbers of the JSON (of a .gltf, or a .glb's JSON chunk) to an
// extreme value, a neighbour of one, or a random 64-bit value; 0 when the input has
// no parsable JSON with numbers.
size_t mutate_numbers(uint8_t* data, size_t size, size_t max_size, std::minstd_rand& rng) {
  const bool glb = size >= 20 && std::memcmp(data, "glTF", 4) == 0;
  std::string_view text(reinterpret_cast<const char*>(data), size), rest;
  if (glb) {
    uint32_t length;
    std::memcpy(&length, data + 12, 4);
    if (length > size - 20) return 0;
    text = std::string_view(reinterpret_cast<const char*>(data) + 20, length);
    rest = std::string_view(reinterpret_cast<const char*>(data) + 20 + length, size - 20 - length);
  }
  nlohmann::json doc = nlohmann::json::parse(text.begin(), text.end(), nullptr, false);
  if (doc.is_discarded()) return 0;
  std::vector<nlohmann::json*> numbers;
  collect_numbers(doc, numbers, 0);
  if (numbers.empty()) return 0;
  for (unsigned n = 1 + rng() % 3; n > 0; --n) {
    nlohmann::json& target = *numbers[rng() % numbers.size()];
    const uint64_t extreme = kExtremes[rng() % (sizeof kExtremes / sizeof kExtremes[0])];
    switch (rng() % 6) {
      case 0: target = extreme + 1; break;
      case 1: target = extreme - 1; break;
      case 2: target = (uint64_t(rng()) << 33) ^ (uint64_t(rng()) << 11) ^ rng(); break;
      case 3: target = -1; break;
      default: target = extreme; break;
    }
  }
  std::string out = doc.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  if (glb) {
    while (out.size() % 4) out.push_back(' ');
    std::string container(reinterpret_cast<const char*>(data), 8);  // magic and version
    const auto u32 = [&](uint64_t v) {
      const uint32_t w = static_cast<uint32_t>(v);
      container.append(reinterpret_cast<const char*>(&w), 4);
    };
    u32(12 + 8 + out.size() + rest.size());
    u32(out.size());
    u32(0x4E4F534A);  // "JSON"
    container += out;
    container += rest;
    out.swap(container);
  }
  if (out.size() > max_size) return 0;
  std::memcpy(data, out.data(), out.size());
  return out.size();
}

}  // namespace

extern "C" size_t LLVMFuzzerCustomMutator(uint8_t* data, size_t size, size_t max_size, unsigned int seed) {
  std::minstd_rand rng(seed);
  if (rng() % 2 == 0) {
    const size_t mutated = mutate_numbers(data, size, max_size, rng);
    if (mutated) return mutated;
  }
  return LLVMFuzzerMutate(data, size, max_size);
}
#endif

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

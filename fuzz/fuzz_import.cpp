// libFuzzer target: one mesh importer on arbitrary bytes, then validation and,
// for a valid mesh, topology; then the topology repair (lrc-morph --repair) on
// whatever was imported, and the same checks on its result. Importers report bad input by throwing
// lrc::offline::Error only; any other exception escaping is a bug and crashes.
// Built once per format: LRC_FUZZ_FORMAT_{obj,off,ply,gltf} (gltf: .glb when
// the input starts with the binary glTF magic). The glTF target also has a
// structure-aware mutator: byte mutations almost never turn a count or an offset
// into 2^64-4096, the kind of value that wraps a bounds check computed as a sum.
#include "lrc/offline/import.hpp"
#include "lrc/offline/repair.hpp"
#include "lrc/offline/topology.hpp"
#include "lrc/offline/validate.hpp"

#include <cstdint>
#include <cstring>
#include <vector>

#if defined(LRC_FUZZ_FORMAT_gltf)
#include "json_nesting.hpp"  // offline/src

#include <nlohmann/json.hpp>

#include <random>
#include <string>
#include <string_view>

extern "C" size_t LLVMFuzzerMutate(uint8_t* data, size_t size, size_t max_size);

namespace {

// Sizes that wrap a product or a sum, sit on a type's limit or are just off one.
const uint64_t kExtremes[] = {0,
                              1,
                              3,
                              4,
                              12,
                              16,
                              252,
                              255,
                              256,
                              65535,
                              65536,
                              0x7fffffffu,
                              0x80000000u,
                              0xffffffffu,
                              1ull << 32,
                              (1ull << 60) + 1,
                              1ull << 62,
                              1ull << 63,
                              UINT64_MAX - 4095,
                              UINT64_MAX - 47,
                              UINT64_MAX - 1,
                              UINT64_MAX};

void collect_numbers(nlohmann::json& j, std::vector<nlohmann::json*>& out, int depth) {
  if (j.is_number()) out.push_back(&j);
  if (depth > 32 || !j.is_structured()) return;
  for (nlohmann::json& child : j) collect_numbers(child, out, depth + 1);
}

// The JSON of the input (a .gltf, or a .glb's JSON chunk) and, for a .glb, the
// bytes after the chunk. False when there is none to edit, or when it nests deeper
// than the mutator's own (recursive) dump can take: byte mutations go on then.
struct Document {
  bool glb = false;
  nlohmann::json doc;
  std::string rest;
};

bool parse_document(const uint8_t* data, size_t size, Document& out) {
  out.glb = size >= 20 && std::memcmp(data, "glTF", 4) == 0;
  std::string_view text(reinterpret_cast<const char*>(data), size);
  if (out.glb) {
    uint32_t length;
    std::memcpy(&length, data + 12, 4);
    if (length > size - 20) return false;
    text = std::string_view(reinterpret_cast<const char*>(data) + 20, length);
    out.rest.assign(reinterpret_cast<const char*>(data) + 20 + length, size - 20 - length);
  }
  if (lrc::offline::detail::json_nesting_overflow(text, 200) != std::string_view::npos) return false;
  out.doc = nlohmann::json::parse(text.begin(), text.end(), nullptr, false);
  return !out.doc.is_discarded();
}

// Writes `text` (the new JSON) as the input was: a .gltf, or a .glb with its header
// and JSON chunk header fixed up. 0 when it does not fit.
size_t emit_document(const Document& d, std::string text, uint8_t* data, size_t max_size) {
  if (d.glb) {
    while (text.size() % 4) text.push_back(' ');
    std::string container(reinterpret_cast<const char*>(data), 8);  // magic and version
    const auto u32 = [&](uint64_t v) {
      const uint32_t w = static_cast<uint32_t>(v);
      container.append(reinterpret_cast<const char*>(&w), 4);
    };
    u32(12 + 8 + text.size() + d.rest.size());
    u32(text.size());
    u32(0x4E4F534A);  // "JSON"
    container += text;
    container += d.rest;
    text.swap(container);
  }
  if (text.size() > max_size) return 0;
  std::memcpy(data, text.data(), text.size());
  return text.size();
}

std::string dump(const nlohmann::json& doc) {
  return doc.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

// Sets one to three numbers of the JSON (of a .gltf, or a .glb's JSON chunk) to an
// extreme value, a neighbour of one, or a random 64-bit value; 0 when the input has
// no parsable JSON with numbers.
size_t mutate_numbers(uint8_t* data, size_t size, size_t max_size, std::minstd_rand& rng) {
  Document d;
  if (!parse_document(data, size, d)) return 0;
  std::vector<nlohmann::json*> numbers;
  collect_numbers(d.doc, numbers, 0);
  if (numbers.empty()) return 0;
  for (unsigned n = 1 + rng() % 3; n > 0; --n) {
    nlohmann::json& target = *numbers[rng() % numbers.size()];
    const uint64_t extreme = kExtremes[rng() % (sizeof kExtremes / sizeof kExtremes[0])];
    switch (rng() % 6) {
      case 0:
        target = extreme + 1;
        break;
      case 1:
        target = extreme - 1;
        break;
      case 2:
        target = (uint64_t(rng()) << 33) ^ (uint64_t(rng()) << 11) ^ rng();
        break;
      case 3:
        target = -1;
        break;
      default:
        target = extreme;
        break;
    }
  }
  return emit_document(d, dump(d.doc), data, max_size);
}

void collect_values(nlohmann::json& j, std::vector<nlohmann::json*>& out, int depth) {
  out.push_back(&j);
  if (depth > 32 || !j.is_structured()) return;
  for (nlohmann::json& child : j) collect_values(child, out, depth + 1);
}

// Structural edits, which byte and number mutations almost never make: a value
// nested hundreds to tens of thousands of arrays or objects deep (a stack overflow
// unless the nesting is limited: tinygltf converts JSON recursively), a value of another type, an
// array element or object member duplicated or dropped, one subtree copied over
// another. 0 when the input has no parsable JSON.
size_t mutate_structure(uint8_t* data, size_t size, size_t max_size, std::minstd_rand& rng) {
  Document d;
  if (!parse_document(data, size, d)) return 0;
  std::vector<nlohmann::json*> values;
  collect_values(d.doc, values, 0);
  nlohmann::json& target = *values[rng() % values.size()];
  switch (rng() % 5) {
    case 0: {  // deep nesting, spliced in as text (the mutator's own dump is recursive)
      static const size_t kDepths[] = {100, 255, 256, 257, 1000, 5000, 20000};
      const size_t depth = kDepths[rng() % (sizeof kDepths / sizeof kDepths[0])];
      const bool objects = rng() % 2;
      std::string deep;
      for (size_t k = 0; k < depth; ++k) deep += objects ? "{\"a\":" : "[";
      deep += target.is_structured() ? "0" : dump(target);
      for (size_t k = 0; k < depth; ++k) deep += objects ? "}" : "]";
      const std::string marker = "\\u0001lrc-nest\\u0001";  // how the dump writes the placeholder
      // Into an object's "extras" (or "extensions") half the time: every glTF object
      // may have them, and tinygltf converts them recursively; the seeds have none.
      if (target.is_object() && rng() % 2)
        target[rng() % 2 ? "extras" : "extensions"] = "\x01lrc-nest\x01";
      else
        target = "\x01lrc-nest\x01";
      std::string text = dump(d.doc);
      const size_t at = text.find(marker);
      if (at == std::string::npos) return 0;
      text.replace(at - 1, marker.size() + 2, deep);  // the marker and its quotes
      return emit_document(d, std::move(text), data, max_size);
    }
    case 1: {  // another type
      static const nlohmann::json kOthers[] = {nullptr,
                                               true,
                                               "",
                                               "x",
                                               nlohmann::json::array(),
                                               nlohmann::json::object(),
                                               nlohmann::json::array({0}),
                                               nlohmann::json::object({{"uri", "a"}}),
                                               0.5,
                                               -0.0};
      target = kOthers[rng() % (sizeof kOthers / sizeof kOthers[0])];
      break;
    }
    case 2:  // duplicate an element or member (arrays grow: counts and indices shift)
      if (target.is_array() && !target.empty())
        target.push_back(nlohmann::json(target[rng() % target.size()]));
      else if (target.is_object() && !target.empty())
        target[std::string(target.begin().key()) + "_"] = target.begin().value();
      else
        return 0;
      break;
    case 3:  // drop an element or member (required ones too)
      if (target.is_array() && !target.empty())
        target.erase(rng() % target.size());
      else if (target.is_object() && !target.empty())
        target.erase(target.begin());
      else
        return 0;
      break;
    default: {  // copy another subtree here (a copy of an ancestor only grows the document)
      const nlohmann::json copy = *values[rng() % values.size()];
      target = copy;
      break;
    }
  }
  return emit_document(d, dump(d.doc), data, max_size);
}

}  // namespace

extern "C" size_t LLVMFuzzerCustomMutator(uint8_t* data, size_t size, size_t max_size, unsigned int seed) {
  std::minstd_rand rng(seed);
  const unsigned kind = rng() % 4;  // a quarter each: numbers, structure; half bytes
  if (kind < 2) {
    const size_t mutated =
        kind == 0 ? mutate_numbers(data, size, max_size, rng) : mutate_structure(data, size, max_size, rng);
    if (mutated) return mutated;
  }
  return LLVMFuzzerMutate(data, size, max_size);
}
#endif

// fuzz_gltf_material reuses the glTF mutator above with its own test function
// (fuzz_gltf_material.cpp).
#if !defined(LRC_FUZZ_MATERIAL)
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace lrc::offline;
#if defined(LRC_FUZZ_FORMAT_obj)
  const MeshFormat format = MeshFormat::obj;
#elif defined(LRC_FUZZ_FORMAT_off)
  const MeshFormat format = MeshFormat::off;
#elif defined(LRC_FUZZ_FORMAT_ply)
  const MeshFormat format = MeshFormat::ply;
#elif defined(LRC_FUZZ_FORMAT_gltf)
  const MeshFormat format =
      size >= 4 && std::memcmp(data, "glTF", 4) == 0 ? MeshFormat::glb : MeshFormat::gltf;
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
#endif  // !LRC_FUZZ_MATERIAL

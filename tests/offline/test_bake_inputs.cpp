// What the bake read (issue 30 item 2, issue 27 item 6): the INPT section (every input
// file's size and FNV-1a 64 digest, and one digest over them and the bake settings),
// its load checks, `lrc-bake --inspect ASSET`, `lrc-bake -MD DEPFILE`, and lrc-pose
// lrc-pose-gltf refusing a source that is not the baked file.
#include "lrc/format.hpp"
#include "lrc/lrc.h"
#include "lrc/lrc.hpp"
#include "lrc/offline/bake.hpp"
#include "lrc/offline/import.hpp"
#include "lrc/offline/procedural.hpp"
#include "offline_files.hpp"
#include "lrc/offline/topology.hpp"

#include "support/asset_edit.hpp"
#include "support/cli_run.hpp"
#include "support/test_support.hpp"

#include <doctest/doctest.h>
#include <tiny_gltf.h>

#include <cstring>
#include <string>
#include <vector>

using lrc::test::quote;
using lrc::test::TempDir;
using lrc::test::ToolRun;

namespace {

const std::string kBake = LRC_BINARY_DIR "/offline/lrc-bake";
const std::string kPose = LRC_BINARY_DIR "/runtime/lrc-pose";
const std::string kPoseGltf = LRC_BINARY_DIR "/offline/lrc-pose-gltf";

lrc::offline::RoiSpec tip_roi(const lrc::offline::Mesh& bar) {
  lrc::offline::RoiSpec roi;
  roi.name = "bend";
  lrc::offline::HandleSpec h;
  h.name = "tip";
  for (uint32_t v = 0; v < bar.positions.size(); ++v) {
    if (bar.positions[v].z() > 0.4) roi.region.push_back(v);
    if (bar.positions[v].z() > 0.85) h.vertices.push_back(v);
  }
  roi.handles.push_back(h);
  return roi;
}

struct Loaded {
  lrc::Asset* asset = nullptr;
  lrc::Status status;
  explicit Loaded(const std::vector<uint8_t>& b) : status(lrc::load_asset(b.data(), b.size(), &asset)) {}
  ~Loaded() { lrc::destroy_asset(asset); }
};

// DIR/bar.gltf with its buffer in DIR/bar.bin, DIR/spec.json: a bar made here, through
// lrc-pose's own .glb of a bake of it, rewritten by tinygltf with an external buffer.
void write_gltf_bar(const TempDir& dir) {
  const lrc::offline::Mesh bar = lrc::offline::make_bar(4, 8, 0.1, 1.0);
  lrc::tools::write_obj_file(dir / "seed.obj", bar.positions, bar.faces);
  lrc::test::write_file(
      dir / "spec.json",
      R"({"rois": [{"name": "bend", "region": {"sphere": {"center": [0, 0, 1], "radius": 0.6}},
      "handles": [{"name": "tip", "select": {"sphere": {"center": [0, 0, 1], "radius": 0.15}}}]}]})");
  REQUIRE(lrc::test::run_tool(kBake, dir,
                              quote(dir / "seed.obj") + " --spec " + quote(dir / "spec.json") +
                                  " --quiet -o " + quote(dir / "seed.lrc"))
              .code == 0);
  REQUIRE(lrc::test::run_tool(kPose, dir, quote(dir / "seed.lrc") + " -o " + quote(dir / "seed.glb")).code ==
          0);
  tinygltf::Model m;
  tinygltf::TinyGLTF io;
  std::string err, warn;
  REQUIRE_MESSAGE(io.LoadBinaryFromFile(&m, &err, &warn, dir / "seed.glb"), err);
  m.buffers.at(0).uri = "bar.bin";
  REQUIRE(io.WriteGltfSceneToFile(&m, dir / "bar.gltf", false, false, true, false));
  REQUIRE(lrc::test::file_exists(dir / "bar.bin"));
}

std::string inspect(const TempDir& dir, const std::string& asset) {
  const ToolRun run = lrc::test::run_tool(kBake, dir, "--inspect " + quote(asset));
  REQUIRE_MESSAGE(run.code == 0, run.err);
  return run.out;
}

std::string digest_line(const std::string& inspect_text) {
  const size_t at = inspect_text.find("input digest ");
  REQUIRE(at != std::string::npos);
  return inspect_text.substr(at, inspect_text.find('\n', at) - at);
}

}  // namespace

TEST_CASE("bake inputs: fnv1a64 is FNV-1a 64 (the published test vectors)") {
  // Independent of the code: the FNV reference's vectors, so a tool outside lrc can
  // check an INPT digest with any FNV-1a 64.
  CHECK(lrc::format::fnv1a64("", 0) == 0xcbf29ce484222325ull);
  CHECK(lrc::format::fnv1a64("a", 1) == 0xaf63dc4c8601ec8cull);
  CHECK(lrc::format::fnv1a64("foobar", 6) == 0x85944171f73967e8ull);
}

TEST_CASE(
    "bake inputs: INPT round-trips through the loader, a bake without inputs has none, and an edited record "
    "is refused") {
  const lrc::offline::Mesh bar = lrc::offline::make_bar(4, 8, 0.1, 1.0);
  const lrc::offline::Topology topo = lrc::offline::build_topology(bar);
  const std::vector<lrc::offline::RoiSpec> rois = {tip_roi(bar)};
  const std::vector<uint8_t> plain = lrc::offline::bake_asset(bar, {}, topo, rois).bytes;
  const std::vector<lrc::offline::InputFile> files = {{"/some/where/bar.obj", 1, 1234, 0x1122334455667788ull},
                                                      {"spec.json", 3, 56, 0x99aabbccddeeff00ull}};
  lrc::offline::BakeOptions options;
  options.inputs = &files;
  options.settings_digest = 0x0123456789abcdefull;
  const std::vector<uint8_t> with = lrc::offline::bake_asset(bar, {}, topo, rois, options).bytes;
  {
    Loaded a(plain);
    REQUIRE(a.status == lrc::Status::ok);
    CHECK(lrc::asset_input_count(a.asset) == 0);
    CHECK_FALSE(lrc::asset_input_digest(a.asset, nullptr, nullptr));
    lrc::InputInfo none;
    CHECK(lrc::asset_input_info(a.asset, 0, &none) == lrc::Status::invalid_argument);
  }
  Loaded a(with);
  REQUIRE(a.status == lrc::Status::ok);
  REQUIRE(lrc::asset_input_count(a.asset) == 2);
  lrc::InputInfo in[2];
  for (uint32_t k = 0; k < 2; ++k) REQUIRE(lrc::asset_input_info(a.asset, k, &in[k]) == lrc::Status::ok);
  CHECK(std::string(in[0].name) == "bar.obj");  // the last path component
  CHECK(in[0].role == 1);
  CHECK(in[0].size == 1234);
  CHECK(in[0].digest == 0x1122334455667788ull);
  CHECK(std::string(in[1].name) == "spec.json");
  CHECK(in[1].role == 3);
  uint64_t digest = 0, settings = 0;
  REQUIRE(lrc::asset_input_digest(a.asset, &digest, &settings));
  CHECK(settings == 0x0123456789abcdefull);
  // The digest, recomputed here from its definition (docs/format.md "Inputs").
  uint64_t h = lrc::format::kFnvOffset;
  const auto mix = [&](uint64_t v, int bytes) {
    for (int b = 0; b < bytes; ++b) h = (h ^ ((v >> (8 * b)) & 0xFF)) * 1099511628211ull;
  };
  mix(settings, 8);
  for (const auto& f : files) mix(f.role, 4), mix(f.size, 8), mix(f.digest, 8);
  CHECK(digest == h);
  // The rest of the asset is the plain bake's: only the section table and INPT differ in size.
  CHECK(with.size() > plain.size());

  // Checksum-valid edits of INPT: each refused.
  const auto edited = [&](size_t offset_in_section, uint8_t value) {
    lrc::test::AssetEdit e(with);
    const lrc::format::SectionEntry& s = e.entry(lrc::format::kInputs);
    e.b[s.offset + offset_in_section] ^= value;
    const std::vector<uint8_t>& bytes = e.seal();
    Loaded l(bytes);
    return l.status;
  };
  const size_t record0 = sizeof(lrc::format::InputsHeader);
  CHECK(edited(record0 + offsetof(lrc::format::InputRecord, digest), 1) ==
        lrc::Status::bad_header);  // a file's digest: the header's no longer matches
  CHECK(edited(record0 + offsetof(lrc::format::InputRecord, size), 1) == lrc::Status::bad_header);
  CHECK(edited(record0 + offsetof(lrc::format::InputRecord, role), 7) ==
        lrc::Status::bad_header);                          // role 6: unknown
  CHECK(edited(record0, 'b') == lrc::Status::bad_header);  // name "\0ar.obj": empty
  CHECK(edited(offsetof(lrc::format::InputsHeader, input_count), 1) ==
        lrc::Status::bad_section_table);  // 3 records declared, 2 there
  CHECK(edited(offsetof(lrc::format::InputsHeader, settings_digest), 1) == lrc::Status::bad_header);
  CHECK(edited(offsetof(lrc::format::InputsHeader, reserved), 1) == lrc::Status::bad_header);
  CHECK(edited(0, 0) == lrc::Status::ok);  // the unedited copy loads
}

TEST_CASE("bake inputs: the C API reports the inputs as the C++ one does") {
  const lrc::offline::Mesh bar = lrc::offline::make_bar(4, 8, 0.1, 1.0);
  const lrc::offline::Topology topo = lrc::offline::build_topology(bar);
  const std::vector<lrc::offline::RoiSpec> rois = {tip_roi(bar)};
  const std::vector<lrc::offline::InputFile> files = {{"dir/bar.gltf", 1, 900, 0x0102030405060708ull},
                                                      {"bar.bin", 2, 4096, 0x1112131415161718ull},
                                                      {"spec.json", 3, 77, 0x2122232425262728ull}};
  lrc::offline::BakeOptions options;
  options.inputs = &files;
  options.settings_digest = 0x3132333435363738ull;
  const std::vector<uint8_t> plain = lrc::offline::bake_asset(bar, {}, topo, rois).bytes;
  const std::vector<uint8_t> with = lrc::offline::bake_asset(bar, {}, topo, rois, options).bytes;

  lrc_asset* none = nullptr;
  REQUIRE(lrc_load_asset(plain.data(), plain.size(), &none, nullptr) == LRC_STATUS_OK);
  CHECK(lrc_asset_input_count(none) == 0);
  uint64_t untouched = 7;
  CHECK(lrc_asset_input_digest(none, &untouched, &untouched) == 0);
  CHECK(untouched == 7);
  lrc_input_info info = {"x", 9, 9, 9};
  CHECK(lrc_asset_input_info(none, 0, &info) == LRC_STATUS_INVALID_ARGUMENT);
  CHECK(std::string(info.name) == "x");  // out untouched
  lrc_destroy_asset(none);
  CHECK(lrc_asset_input_count(nullptr) == 0);
  CHECK(lrc_asset_input_digest(nullptr, nullptr, nullptr) == 0);
  CHECK(lrc_asset_input_info(nullptr, 0, &info) == LRC_STATUS_INVALID_ARGUMENT);

  lrc_asset* c = nullptr;
  REQUIRE(lrc_load_asset(with.data(), with.size(), &c, nullptr) == LRC_STATUS_OK);
  Loaded cpp(with);
  REQUIRE(cpp.status == lrc::Status::ok);
  REQUIRE(lrc_asset_input_count(c) == 3);
  CHECK(lrc_asset_input_count(c) == lrc::asset_input_count(cpp.asset));
  for (uint32_t k = 0; k < 3; ++k) {
    lrc_input_info in;
    lrc::InputInfo expected;
    REQUIRE(lrc_asset_input_info(c, k, &in) == LRC_STATUS_OK);
    REQUIRE(lrc::asset_input_info(cpp.asset, k, &expected) == lrc::Status::ok);
    CHECK(std::string(in.name) == expected.name);
    CHECK(in.role == files[k].role);
    CHECK(in.size == files[k].size);
    CHECK(in.digest == files[k].digest);
  }
  lrc_input_info in;
  CHECK(lrc_asset_input_info(c, 3, &in) == LRC_STATUS_INVALID_ARGUMENT);
  CHECK(lrc_asset_input_info(c, 0, nullptr) == LRC_STATUS_INVALID_ARGUMENT);
  uint64_t digest = 0, settings = 0, cpp_digest = 1;
  REQUIRE(lrc_asset_input_digest(c, &digest, &settings) == 1);
  REQUIRE(lrc::asset_input_digest(cpp.asset, &cpp_digest, nullptr));
  CHECK(digest == cpp_digest);
  CHECK(settings == 0x3132333435363738ull);
  CHECK(lrc_asset_input_digest(c, nullptr, nullptr) == 1);
  lrc_destroy_asset(c);
}

TEST_CASE(
    "bake inputs: lrc-bake records the .gltf, its buffer and the spec; -MD names them; the digest follows "
    "inputs and settings") {
  REQUIRE(lrc::test::file_exists(kBake));
  TempDir dir;
  write_gltf_bar(dir);
  const std::string bake = quote(dir / "bar.gltf") + " --spec " + quote(dir / "spec.json") + " --quiet -o ";
  const ToolRun first =
      lrc::test::run_tool(kBake, dir, bake + quote(dir / "a.lrc") + " -MD " + quote(dir / "a.lrc.d"));
  REQUIRE_MESSAGE(first.code == 0, first.err);
  // The depfile: Makefile syntax, the target, then every file read.
  const std::string dep = lrc::test::read_file(dir / "a.lrc.d");
  CHECK(dep.rfind(dir / "a.lrc" + ": \\\n", 0) == 0);
  CHECK(dep.find("  " + dir / "bar.gltf" + " \\\n") != std::string::npos);
  CHECK(dep.find("/bar.bin \\\n") != std::string::npos);
  CHECK(dep.find("  " + dir / "spec.json" + "\n") != std::string::npos);
  CHECK(dep.back() == '\n');
  const std::string a = inspect(dir, dir / "a.lrc");
  const std::string gltf_size = std::to_string(lrc::test::read_file(dir / "bar.gltf").size());
  const std::string bin_size = std::to_string(lrc::test::read_file(dir / "bar.bin").size());
  CHECK(a.find("  mesh bar.gltf: " + gltf_size + " bytes, digest ") != std::string::npos);
  CHECK(a.find("  buffer bar.bin: " + bin_size + " bytes, digest ") != std::string::npos);
  CHECK(a.find("  spec spec.json: ") != std::string::npos);
  char mesh_digest[40];
  std::snprintf(
      mesh_digest, sizeof mesh_digest, "digest %016llx",
      static_cast<unsigned long long>(lrc::format::fnv1a64(lrc::test::read_file(dir / "bar.gltf").data(),
                                                           lrc::test::read_file(dir / "bar.gltf").size())));
  CHECK(a.find(mesh_digest) != std::string::npos);  // an independent digest of the file matches the record

  // Same inputs, same settings: the same digest (and the same asset).
  REQUIRE(lrc::test::run_tool(kBake, dir, bake + quote(dir / "b.lrc")).code == 0);
  CHECK(digest_line(inspect(dir, dir / "b.lrc")) == digest_line(a));
  CHECK(lrc::test::read_file(dir / "a.lrc") == lrc::test::read_file(dir / "b.lrc"));
  // Another setting: the settings digest and the input digest change.
  // (lrc-bake's default weights are cotangent, so uniform is the other setting.)
  REQUIRE(lrc::test::run_tool(kBake, dir, bake + quote(dir / "c.lrc") + " --weights uniform").code == 0);
  CHECK(digest_line(inspect(dir, dir / "c.lrc")) != digest_line(a));
  // Only the external buffer changed (the same mesh: its last byte is index padding
  // or a coordinate's low bits): the input digest changes.
  std::string bin = lrc::test::read_file(dir / "bar.bin");
  bin[0] = char(bin[0] ^ 1);
  lrc::test::write_file(dir / "bar.bin", bin);
  REQUIRE(lrc::test::run_tool(kBake, dir, bake + quote(dir / "d.lrc")).code == 0);
  const std::string d = inspect(dir, dir / "d.lrc");
  CHECK(digest_line(d) != digest_line(a));
  CHECK(d.find("  mesh bar.gltf: " + gltf_size + " bytes, " + std::string(mesh_digest)) !=
        std::string::npos);  // the .gltf itself did not change
  // --json carries the same records.
  const ToolRun json = lrc::test::run_tool(kBake, dir, "--inspect " + quote(dir / "a.lrc") + " --json");
  REQUIRE(json.code == 0);
  CHECK(json.out.find("\"role\": \"buffer\", \"name\": \"bar.bin\", \"size\": " + bin_size) !=
        std::string::npos);
  CHECK(json.out.find("\"render_vertices\": ") != std::string::npos);
}

TEST_CASE(
    "bake inputs: lrc-pose-gltf refuses a file other than the baked one by name (same positions, other "
    "faces), exit 1, no output") {
  TempDir dir;
  write_gltf_bar(dir);
  const ToolRun baked = lrc::test::run_tool(kBake, dir,
                                            quote(dir / "bar.gltf") + " --spec " + quote(dir / "spec.json") +
                                                " --quiet -o " + quote(dir / "bar.lrc"));
  REQUIRE_MESSAGE(baked.code == 0, baked.err);
  const ToolRun same = lrc::test::run_tool(
      kPoseGltf, dir,
      quote(dir / "bar.lrc") + " --source " + quote(dir / "bar.gltf") + " -o " + quote(dir / "ok.glb"));
  CHECK_MESSAGE(same.code == 0, same.err);
  // The same file with two indices of one triangle swapped (positions untouched).
  tinygltf::Model m;
  tinygltf::TinyGLTF io;
  std::string err, warn;
  REQUIRE(io.LoadASCIIFromFile(&m, &err, &warn, dir / "bar.gltf"));
  const tinygltf::Accessor& ia = m.accessors.at(size_t(m.meshes[0].primitives[0].indices));
  const tinygltf::BufferView& iv = m.bufferViews.at(size_t(ia.bufferView));
  uint32_t* idx = reinterpret_cast<uint32_t*>(m.buffers[0].data.data() + iv.byteOffset + ia.byteOffset);
  std::swap(idx[0], idx[1]);
  m.buffers[0].uri = "other.bin";
  REQUIRE(io.WriteGltfSceneToFile(&m, dir / "other.gltf", false, false, true, false));
  const ToolRun other = lrc::test::run_tool(
      kPoseGltf, dir,
      quote(dir / "bar.lrc") + " --source " + quote(dir / "other.gltf") + " -o " + quote(dir / "bad.glb"));
  CHECK(other.code == 1);
  CHECK(other.err.find("--source " + dir / "other.gltf" + " is not the mesh " + dir / "bar.lrc" +
                       " was baked from, bar.gltf (") != std::string::npos);
  CHECK_FALSE(lrc::test::file_exists(dir / "bad.glb"));
}

// lrc-pose-gltf: pose a baked asset as lrc-pose does (the same pose flags, tools/pose_cli.hpp)
// and write the pose as a copy of the glTF the asset was baked from
// (lrc::offline::posed_gltf_copy): the source's posed positions, normals and
// tangents, everything else carried through.
#include "lrc/format.hpp"
#include "lrc/lrc.hpp"
#include "lrc/offline/gltf_copy.hpp"
#include "offline_files.hpp"
#include "pose_cli.hpp"
#include "tool_cli.hpp"

#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

namespace {

const char* kUsage =
    "usage: lrc-pose-gltf ASSET.lrc --source SOURCE.glb|SOURCE.gltf [--mesh NAME|INDEX] -o OUT.glb|OUT.gltf\n"
    "                [--skin rest|pose|none]\n"
    "                [pose flags: those of lrc-pose, "
    "--handle/--joint/--animation/--skinning/--twist/--refine...]\n"
    "       lrc-pose-gltf --help | --version\n"
    "Poses ASSET.lrc as lrc-pose does with the same flags (lrc-pose --help) and writes a copy of the glTF\n"
    "the asset was baked from with the posed positions, normals and tangents, everything else carried\n"
    "through (.glb: one binary chunk; .gltf: the buffer as a data: URI). A source that does not match the\n"
    "asset, or whose bytes differ from the mesh file the asset records, is refused (exit 1); --mesh: the\n"
    "glTF mesh the asset was baked from, as lrc-bake's --mesh; an -o other than .glb or .gltf is refused\n"
    "(exit 2).\n"
    "--skin, for a skinned source (docs/skins.md \"A posed glTF\"):\n"
    "  rest  (default) skin, joints and clips as stored, the mesh in bind space so that skinning at the\n"
    "        file's rest pose shows the pose: a viewer showing the file unanimated shows the pose (one\n"
    "        playing a clip skins it a second time)\n"
    "  pose  skin and clips kept, the joints' nodes carry the pose and the mesh skins to it at that pose:\n"
    "        for an engine that re-skins the character at the pose (what hangs on a joint follows it)\n"
    "  none  the posed mesh in its node's frame without the skin (no JOINTS_n/WEIGHTS_n; the clips stay\n"
    "        and move only the joint nodes): for a DCC tool or viewer that shows the frame as it is\n";

// --skin MODE, taken out of the command line before the pose flags are parsed.
struct SkinFlag {
  lrc::offline::SkinCopy mode = lrc::offline::SkinCopy::rest;
  std::vector<char*> argv;
  SkinFlag(int argc, char** in) {
    for (int i = 0; i < argc; ++i) {
      if (i == 0 || std::strcmp(in[i], "--skin") != 0) {
        argv.push_back(in[i]);
        continue;
      }
      const std::string value = i + 1 < argc ? in[++i] : "";
      if (value == "rest")
        mode = lrc::offline::SkinCopy::rest;
      else if (value == "pose")
        mode = lrc::offline::SkinCopy::pose;
      else if (value == "none")
        mode = lrc::offline::SkinCopy::none;
      else
        lrc::tools::fail("usage: --skin takes rest, pose or none, not '" + lrc::tools::shown(value) + "'");
    }
    argv.push_back(nullptr);
  }
  int argc() const { return int(argv.size()) - 1; }
};

// -o must be .glb or .gltf, --source given. True for .glb.
bool binary_output(const lrc::tools::PoseOptions& o) {
  using lrc::tools::fail;
  const std::string format = lrc::tools::lower_extension(o.out_path);
  if (format != "glb" && format != "gltf")
    fail("usage: -o " + o.out_path + ": lrc-pose-gltf writes .glb or .gltf, not " +
         (format.empty() ? std::string("a name without extension") : "." + format) +
         " (lrc-pose writes .obj and .ply)");
  if (o.source_path.empty())
    fail(std::string("usage: --source SOURCE.glb|SOURCE.gltf is required\n") + kUsage);
  return format == "glb";
}

// --source must be the mesh file the asset was baked from, byte for byte, when the
// asset records it (INPT, written by lrc-bake): same size and FNV-1a 64 digest.
// Same positions with other indices or weights would otherwise pass the copy's
// rest-position check and be written silently wrong.
void refuse_other_source(const lrc::Asset* asset, const lrc::tools::PoseOptions& o,
                         const lrc::offline::PosedGltfCopy& copy) {
  for (uint32_t k = 0; k < lrc::asset_input_count(asset); ++k) {
    lrc::InputInfo in;
    if (lrc::asset_input_info(asset, k, &in) != lrc::Status::ok ||
        in.role != uint32_t(lrc::format::InputRole::mesh))
      continue;
    if (copy.source_size == in.size && copy.source_digest == in.digest) return;
    char text[160];
    std::snprintf(text, sizeof text,
                  " (%llu bytes, digest %016llx; the asset records %llu bytes, digest %016llx)",
                  static_cast<unsigned long long>(copy.source_size),
                  static_cast<unsigned long long>(copy.source_digest),
                  static_cast<unsigned long long>(in.size), static_cast<unsigned long long>(in.digest));
    lrc::tools::fail("--source " + o.source_path + " is not the mesh " + o.asset_path + " was baked from, " +
                     in.name + text + ": rebake, or pass that file");
  }
}

// The runtime's normals with every handle at rest, so the copy turns the authored
// normals by the pose instead of replacing them (gltf_copy.hpp).
std::vector<float> rest_normals(const lrc::tools::Posed& posed, size_t handle_count) {
  const size_t n = 3 * size_t(posed.job.output.vertex_count);
  std::vector<float> normals(n), scratch(n);
  const std::vector<lrc::HandleTransform> at_rest(handle_count, lrc::transform_identity());
  lrc::PoseJob rest_job = posed.job;
  rest_job.handles = at_rest.data();
  rest_job.output.positions = scratch.data();
  rest_job.output.normals = normals.data();
  rest_job.output.tangents = nullptr;
  const lrc::Status rs = rest_job.run();
  if (rs != lrc::Status::ok) lrc::tools::fail(std::string("rest pose failed: ") + lrc::status_message(rs));
  return normals;
}

void write_copy(const lrc::Asset* asset, const lrc::tools::PoseOptions& o, const lrc::tools::Pose& pose,
                const lrc::tools::Posed& posed, lrc::offline::SkinCopy skin, bool binary) {
  const uint32_t render_count = uint32_t(posed.job.output.vertex_count);
  const uint32_t* to_vertex = lrc::asset_render_to_vertex(asset);
  const float* rest = lrc::asset_rest_positions(asset);
  std::vector<float> rest_render(3 * size_t(render_count));
  for (uint32_t r = 0; r < render_count; ++r)
    std::memcpy(&rest_render[3 * size_t(r)], &rest[3 * size_t(to_vertex[r])], 12);
  const std::vector<float> normals_at_rest = rest_normals(posed, pose.transforms.size());
  lrc::offline::PosedRender render;
  render.vertex_count = render_count;
  render.rest_positions = rest_render.data();
  render.positions = posed.positions.data();
  render.normals = posed.normals.data();
  render.rest_normals = normals_at_rest.data();
  render.tangents = posed.job.output.tangents ? posed.tangents.data() : nullptr;
  render.skin = skin;
  if (!o.joint_edits.empty() || o.lbs || !o.animation.empty()) {  // the joints are posed (build_pose)
    render.joint_worlds = pose.joint_worlds.data();
    render.joint_count = pose.joint_worlds.size() / 16;
  }
  std::vector<std::string> warnings;
  try {
    // The copy's own checks first (they name the render vertex that differs), then
    // the byte identity the asset records (same positions, other faces or weights).
    lrc::offline::ImportOptions source_options;
    if (!o.source_mesh.empty()) lrc::offline::set_gltf_mesh(source_options, o.source_mesh);
    const lrc::offline::PosedGltfCopy copy =
        lrc::offline::posed_gltf_copy(o.source_path, source_options, render, binary, warnings);
    refuse_other_source(asset, o, copy);
    lrc::tools::write_file_or_throw(o.out_path, copy.bytes);
  } catch (const lrc::tools::CliError&) {
    throw;
  } catch (const std::exception& e) {
    lrc::tools::fail(e.what());
  }
  for (const std::string& w : warnings) std::fprintf(stderr, "lrc-pose-gltf: warning: %s\n", w.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  lrc::tools::SplitFlagValues split(argc, argv);  // --flag=value as --flag value
  const lrc::tools::PoseTool tool{"lrc-pose-gltf", kUsage,
                                  "usage: an asset, --source SOURCE.glb and -o OUT.glb are required"};
  try {
    SkinFlag skin(split.argc(), split.argv());
    lrc::tools::PoseOptions o;
    if (!lrc::tools::parse_pose_options(skin.argc(), skin.argv.data(), tool, o)) return 0;
    const bool binary = binary_output(o);
    const lrc::tools::AssetPtr asset = lrc::tools::load_pose_asset(o);
    const lrc::tools::Pose pose = lrc::tools::build_pose(asset.get(), o);
    lrc::tools::Posed posed;
    lrc::tools::run_pose(asset.get(), o, pose, true, posed);
    write_copy(asset.get(), o, pose, posed, skin.mode, binary);
    return 0;
  } catch (const lrc::tools::CliError& e) {
    return lrc::tools::report_error(tool.name, e.what());
  }
}

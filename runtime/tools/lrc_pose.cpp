// lrc-pose: pose a baked asset with handle transforms or joints and write an OBJ,
// a PLY or a glTF of its own, using only the runtime (the way an engine would) and
// the tool support library. A posed copy of the source glTF is lrc-pose-gltf's
// (offline/tools). --repeat N measures the per-frame job; --instances N --threads T
// measures a crowd of N instances posed by T threads.
#include "atomic_file.hpp"
#include "gltf_write.hpp"
#include "lrc/lrc.hpp"
#include "ply_write.hpp"
#include "pose_cli.hpp"
#include "tool_cli.hpp"

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace {

const char* kUsage =
    "usage: lrc-pose ASSET.lrc [--handle ROI/HANDLE (--rotate ax,ay,az,deg | --matrix m00,...,m22 | --def "
    "FILE.def)\n"
    "                [--scale s] [--translate x,y,z] [--free-rotation]]... [--blend linear|rotation]\n"
    "                [--normalize auto|never|always] [--refine | --iterations N] [--tolerance T] [--repeat "
    "N]\n"
    "                -o OUT.obj|OUT.ply|OUT.glb|OUT.gltf\n"
    "                [--instances N [--threads T] [--batch]] [--joint NAME --rotate ax,ay,az,deg]...\n"
    "                [--skinning lrc|lbs|dqs] [--twist on|off] [--animation CLIP --time T]\n"
    "       lrc-pose --help | --version\n"
    "-o by extension: .obj (welded vertices v, per render vertex vt (UV set 0, when baked) and vn, faces\n"
    "f v/vt/vn in render topology: seams and hard edges stay split), .ply (binary little-endian, one vertex\n"
    "per render vertex with position, normal and, when baked, u v), .glb/.gltf: a glTF of its own (the\n"
    "posed render vertices: POSITION, NORMAL, TANGENT and TEXCOORD_n when baked, indices); any other\n"
    "extension is refused (exit 2). A posed copy of the glTF the asset was baked from is lrc-pose-gltf's\n"
    "(the same flags and --source SOURCE.glb|SOURCE.gltf; --source here is refused, exit 2).\n"
    "Each transform flag applies to the preceding --handle. --def reads a 4x4 row-major matrix M\n"
    "(column vectors: A = M's 3x3, t = M's last column, pivot 0: the handle's baked pivot is compensated).\n"
    "--free-rotation: only the handle's position is given (where its pivot goes: --translate, or the\n"
    "--def's image of the pivot); its rotation is inferred. --refine: as-rigid-as-possible refinement\n"
    "until converged (the recommended tolerance, at most 50 iterations); --iterations N: N iterations\n"
    "(0: the paper's one-shot result), or at most N with --tolerance T (the relative energy decrease at\n"
    "which a ROI stops; 0: run all N). With refinement, stdout says the iterations each ROI ran.\n"
    "--instances N --threads T: every frame poses N instances (each its own workspace and output) on\n"
    "T threads sharing the asset; the median is per frame for all N; -o gets instance 0. --batch: each\n"
    "thread solves its instances' ROIs 8 at a time in one pass over the factor (PoseJob::solve_roi_batch).\n"
    "A crowd may take at most 4 GiB (N times an instance's workspace and outputs; the message names the\n"
    "largest N for the asset).\n"

    "--joint NAME --rotate ax,ay,az,deg (a skinned asset): the joint's local rotation becomes\n"
    "rest_rotation * R(axis, deg), the axis in the joint's own frame; its descendants follow and the\n"
    "handles the joints drive get their transforms from the joints (lrc::handle_transforms_from_joints;\n"
    "--blend defaults to rotation then). Several --joint flags compose, in order. --handle edits\n"
    "given as well override the joints' transforms for those handles. With no --handle and no --joint\n"
    "the output is the rest pose. --skinning lbs: linear blend skinning of the same joint pose (the\n"
    "asset's skin weights) instead of lrc, for comparison; --skinning dqs: dual quaternion skinning\n"
    "(lrc::skin_dual_quaternion) of it. --animation CLIP --time T: the joints take the baked clip's\n"
    "pose at T seconds (held at the ends), the clip played from its start at 60 fps so that joints are\n"
    "read as the motion turns them; then the --joint edits apply on top. --twist on (the default): on\n"
    "an asset with twist fields, each joint's twist about its bone is applied after the solve\n"
    "(lrc::handle_transforms_and_twists_from_joints, PoseJob::twists); off: through the solve.\n";

// The format from -o's extension, decided before any work (after the refusal to
// overwrite an input, the more specific message); --source is lrc-pose-gltf's.
std::string output_format(const lrc::tools::PoseOptions& o) {
  using lrc::tools::fail;
  const std::string format = lrc::tools::lower_extension(o.out_path);
  if (format != "obj" && format != "ply" && format != "glb" && format != "gltf")
    fail("usage: -o " + o.out_path + ": lrc-pose writes .obj, .ply, .glb or .gltf, not " +
         (format.empty() ? std::string("a name without extension") : "." + format));
  if (!o.source_path.empty())
    fail(
        "usage: --source: lrc-pose writes a glTF of its own; a posed copy of the source glTF is "
        "lrc-pose-gltf's (the same flags)");
  if (!o.source_mesh.empty()) fail("usage: --mesh is only used with --source (lrc-pose-gltf)");
  return format;
}

// A glTF of its own: the posed render vertices with the asset's UV sets.
void write_gltf(const lrc::Asset* asset, const lrc::tools::Posed& posed, const std::string& path,
                bool binary) {
  std::vector<const float*> uv_sets;
  for (uint32_t s = 0; s < lrc::asset_uv_set_count(asset); ++s)
    uv_sets.push_back(lrc::asset_render_uvs(asset, s));
  lrc::tools::GltfMeshView mesh;
  mesh.vertex_count = lrc::asset_render_vertex_count(asset);
  mesh.positions = posed.positions.data();
  mesh.normals = posed.normals.data();
  mesh.tangents = posed.job.output.tangents ? posed.tangents.data() : nullptr;
  mesh.uv_sets = uv_sets.data();
  mesh.uv_set_count = uint32_t(uv_sets.size());
  mesh.face_count = lrc::asset_face_count(asset);
  mesh.indices = lrc::asset_render_indices(asset);
  mesh.generator = "lrc-pose " + std::string(lrc::version_string());
  mesh.name = "lrc-pose";
  const std::string problem = lrc::tools::write_gltf_file(path, mesh, binary);
  if (!problem.empty()) lrc::tools::fail(problem);
}

// OBJ: every welded vertex in its original order (v), then per render vertex its
// UV of set 0 (vt, when the asset has UVs) and its posed normal (vn), and the
// faces in render topology (f v/vt/vn, 1-based): re-importing gives back the
// positions, the UVs and the seam structure (one render vertex per distinct triple).
void write_obj(const lrc::Asset* asset, const lrc::tools::Posed& posed, const std::string& path) {
  const uint32_t n = lrc::asset_vertex_count(asset), render_count = lrc::asset_render_vertex_count(asset);
  const std::vector<float>& positions = posed.positions;
  const std::vector<float>& normals = posed.normals;
  std::vector<float> welded(3 * size_t(n));
  const uint32_t* to_vertex = lrc::asset_render_to_vertex(asset);
  for (uint32_t r = 0; r < render_count; ++r)
    std::memcpy(&welded[3 * size_t(to_vertex[r])], &positions[3 * size_t(r)], 12);
  lrc::tools::AtomicFile out(path);
  if (!out.file()) lrc::tools::fail(out.error());
  for (uint32_t i = 0; i < n; ++i)
    std::fprintf(out.file(), "v %.9g %.9g %.9g\n", welded[3 * i], welded[3 * i + 1], welded[3 * i + 2]);
  const float* uv = lrc::asset_render_uvs(asset, 0);
  if (uv)
    for (uint32_t r = 0; r < render_count; ++r)
      std::fprintf(out.file(), "vt %.9g %.9g\n", uv[2 * r], uv[2 * r + 1]);
  for (uint32_t r = 0; r < render_count; ++r)
    std::fprintf(out.file(), "vn %.9g %.9g %.9g\n", normals[3 * size_t(r)], normals[3 * size_t(r) + 1],
                 normals[3 * size_t(r) + 2]);
  const uint32_t* idx = lrc::asset_render_indices(asset);
  for (uint32_t t = 0; t < lrc::asset_face_count(asset); ++t) {
    std::fputc('f', out.file());
    for (int c = 0; c < 3; ++c) {
      const uint32_t r = idx[3 * t + c];
      if (uv)
        std::fprintf(out.file(), " %u/%u/%u", to_vertex[r] + 1, r + 1, r + 1);
      else
        std::fprintf(out.file(), " %u//%u", to_vertex[r] + 1, r + 1);
    }
    std::fputc('\n', out.file());
  }
  const std::string problem = out.commit();  // checks the stream's error flag: a failed fprintf fails here
  if (!problem.empty()) lrc::tools::fail(problem);
}

void write_output(const lrc::Asset* asset, const lrc::tools::Posed& posed, const std::string& path,
                  const std::string& format) {
  if (format == "glb" || format == "gltf") return write_gltf(asset, posed, path, format == "glb");
  if (format == "obj") return write_obj(asset, posed, path);
  const std::string problem = lrc::tools::write_ply_file(
      path, posed.positions.data(), posed.normals.data(), lrc::asset_render_vertex_count(asset),
      lrc::asset_render_indices(asset), lrc::asset_face_count(asset), lrc::asset_render_uvs(asset, 0));
  if (!problem.empty()) lrc::tools::fail(problem);
}

}  // namespace

int main(int argc, char** argv) {
  lrc::tools::SplitFlagValues split(argc, argv);  // --flag=value as --flag value
  const lrc::tools::PoseTool tool{"lrc-pose", kUsage, "usage: an asset and -o OUT.obj are required"};
  try {
    lrc::tools::PoseOptions o;
    if (!lrc::tools::parse_pose_options(split.argc(), split.argv(), tool, o)) return 0;
    const std::string format = output_format(o);
    const lrc::tools::AssetPtr asset = lrc::tools::load_pose_asset(o);
    const lrc::tools::Pose pose = lrc::tools::build_pose(asset.get(), o);
    lrc::tools::Posed posed;
    lrc::tools::run_pose(asset.get(), o, pose, format == "glb" || format == "gltf", posed);
    write_output(asset.get(), posed, o.out_path, format);
    return 0;
  } catch (const lrc::tools::CliError& e) {
    return lrc::tools::report_error(tool.name, e.what());
  }
}

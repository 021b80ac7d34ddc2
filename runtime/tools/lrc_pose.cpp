// lrc-pose: pose a baked asset with handle transforms and write an OBJ, using
// only the runtime (the way an engine would; a posed glTF copy, -o .glb/.gltf --source,
// goes through lrc::offline when that is built). --repeat N measures the per-frame job;
// --instances N --threads T measures a crowd of N instances posed by T threads.
#include "atomic_file.hpp"
#include "gltf_write.hpp"
#include "lrc/animation.hpp"
#include "lrc/format.hpp"
#include "lrc/lrc.hpp"
#include "joint_rotation.hpp"
#include "ply_write.hpp"
#include "pose_crowd.hpp"
#include "tool_cli.hpp"

#if defined(LRC_POSE_GLTF_COPY)
#include "lrc/offline/gltf_copy.hpp"  // built with the offline library: -o .glb/.gltf with --source
#endif

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>
#include <string>
#include <system_error>
#include <vector>

namespace {

const char* kUsage =
    "usage: lrc-pose ASSET.lrc [--handle ROI/HANDLE (--rotate ax,ay,az,deg | --matrix m00,...,m22 | --def "
    "FILE.def)\n"
    "                [--scale s] [--translate x,y,z] [--free-rotation]]... [--blend linear|rotation]\n"
    "                [--normalize auto|never|always] [--refine | --iterations N] [--tolerance T] [--repeat "
    "N]\n"
    "                -o OUT.obj|OUT.ply|OUT.glb|OUT.gltf [--source SOURCE.glb|SOURCE.gltf [--mesh "
    "NAME|INDEX]]\n"
    "                [--instances N [--threads T] [--batch]] [--joint NAME --rotate ax,ay,az,deg]...\n"
    "                [--skinning lrc|lbs|dqs] [--animation CLIP --time T]\n"
    "       lrc-pose --help | --version\n"
    "-o by extension: .obj (welded vertices v, per render vertex vt (UV set 0, when baked) and vn, faces\n"
    "f v/vt/vn in render topology: seams and hard edges stay split), .ply (binary little-endian, one vertex\n"
    "per render vertex with position, normal and, when baked, u v), .glb/.gltf: without --source a glTF of\n"
    "its own (the posed render vertices: POSITION, NORMAL, TANGENT and TEXCOORD_n when baked, indices);\n"
    "with --source a copy of the\n"
    "glTF the asset was baked from with the posed positions, normals and tangents, everything else carried\n"
    "through (.glb: one binary chunk; .gltf: the buffer as a data: URI; a source that does not match the\n"
    "asset is refused, exit 1; --mesh: the glTF mesh the asset was baked from, as lrc-bake's --mesh);\n"
    "any other extension is refused (exit 2).\n"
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
    "read as the motion turns them; then the --joint edits apply on top.\n";

// A name or value from the command line as a message quotes it: at most 64 bytes
// (a 1 MB --animation name was echoed whole).
std::string shown(const std::string& s) {
  constexpr size_t kShown = 64;
  return s.size() <= kShown ? s : s.substr(0, kShown) + "... (" + std::to_string(s.size()) + " bytes)";
}

// Messages are capped too (16 KB: the usage text and an asset's name lists fit).
[[noreturn]] void die(const std::string& message) {
  constexpr size_t kMaxMessage = 16384;
  const std::string text = message.size() <= kMaxMessage
                               ? message
                               : message.substr(0, kMaxMessage) + "... (" +
                                     std::to_string(message.size() - kMaxMessage) + " more bytes)";
  std::fprintf(stderr, "lrc-pose: %s\n", text.c_str());
  std::exit(message.rfind("usage", 0) == 0 ? 2 : 1);
}

std::vector<double> numbers(const std::string& text, size_t count, const char* flag) {
  std::vector<double> out;
  const char* p = text.c_str();
  while (*p) {
    char* end = nullptr;
    const double v = std::strtod(p, &end);
    if (end == p || !std::isfinite(v))
      die(std::string(flag) + ": \"" + shown(text) + "\" is not a list of " + std::to_string(count) +
          " numbers");
    out.push_back(v);
    p = end;
    if (*p == ',') ++p;
  }
  if (out.size() != count)
    die(std::string(flag) + ": expected " + std::to_string(count) + " comma-separated numbers, got " +
        std::to_string(out.size()));
  return out;
}

std::vector<double> read_def(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "r");
  if (!f) die(path + ": cannot open");
  std::vector<double> m;
  char line[512];
  while (std::fgets(line, sizeof line, f)) {
    if (line[0] == '#') continue;
    const char* p = line;
    for (;;) {
      char* end = nullptr;
      const double v = std::strtod(p, &end);
      if (end == p) break;
      m.push_back(v);
      p = end;
    }
  }
  std::fclose(f);
  if (m.size() != 16) die(path + ": expected a 4x4 matrix (16 numbers), found " + std::to_string(m.size()));
  return m;
}

// The most a --instances crowd may allocate (workspaces and outputs together):
// 4 GiB, 1 GiB in a 32-bit address space.
constexpr uint64_t kMaxCrowdBytes = sizeof(void*) >= 8 ? uint64_t(4) << 30 : uint64_t(1) << 30;

struct JointEdit {
  std::string name;
  double axis[3] = {0, 0, 1};
  double degrees = 0;
  bool has_rotation = false;
};

// local rotation (x, y, z, w) = local * R(axis, degrees), in double.

struct Edit {
  int handle = -1;
  double linear[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  double axis[3] = {0, 0, 1};
  double degrees = 0;
  bool axis_angle = false, absolute_def = false, free_rotation = false;
  double scale = 1;
  double translate[3] = {0, 0, 0};
};

}  // namespace

#if defined(LRC_POSE_GLTF_COPY)
// --source must be the mesh file the asset was baked from, byte for byte, when the
// asset records it (INPT, written by lrc-bake): same size and FNV-1a 64 digest.
// Same positions with other indices or weights would otherwise pass the copy's
// rest-position check and be written silently wrong.
static void refuse_other_source(const lrc::Asset* asset, const std::string& asset_path,
                                const std::string& source_path) {
  for (uint32_t k = 0; k < lrc::asset_input_count(asset); ++k) {
    lrc::InputInfo in;
    if (lrc::asset_input_info(asset, k, &in) != lrc::Status::ok ||
        in.role != uint32_t(lrc::format::InputRole::mesh))
      continue;
    std::FILE* f = std::fopen(source_path.c_str(), "rb");
    if (!f) die("--source " + source_path + ": cannot open");
    std::vector<unsigned char> bytes;
    unsigned char chunk[65536];
    for (size_t n; (n = std::fread(chunk, 1, sizeof chunk, f)) > 0;)
      bytes.insert(bytes.end(), chunk, chunk + n);
    const bool read_error = std::ferror(f) != 0;
    std::fclose(f);
    if (read_error) die("--source " + source_path + ": read error");
    const uint64_t digest = lrc::format::fnv1a64(bytes.data(), bytes.size());
    if (bytes.size() == in.size && digest == in.digest) return;
    char text[160];
    std::snprintf(text, sizeof text,
                  " (%zu bytes, digest %016llx; the asset records %llu bytes, digest %016llx)", bytes.size(),
                  static_cast<unsigned long long>(digest), static_cast<unsigned long long>(in.size),
                  static_cast<unsigned long long>(in.digest));
    die("--source " + source_path + " is not the mesh " + asset_path + " was baked from, " + in.name + text +
        ": rebake, or pass that file");
  }
}
#endif

int main(int argc, char** argv) {
  lrc::tools::SplitFlagValues split(argc, argv);  // --flag=value as --flag value
  argc = split.argc(), argv = split.argv();
  std::string asset_path, out_path, source_path, source_mesh;
  std::vector<Edit> edits;
  std::vector<JointEdit> joint_edits;
  bool last_is_joint = false;  // the target of the next --rotate
  bool blend_given = false, lbs = false,
       dqs = false;  // lbs: a classic skinning (dqs: dual quaternion), not lrc
  std::string animation;
  double animation_time = std::nan("");
  lrc::Blend blend = lrc::Blend::linear;
  lrc::Normalize normalize = lrc::Normalize::automatic;
  int repeat = 0;
  int instances = 1, threads = 1;
  bool batch = false;
  uint32_t iterations = 0;
  float tolerance = 0;
  bool iterations_given = false, tolerance_given = false;
  lrc::Asset* asset = nullptr;
  std::vector<std::string> handle_names;
  std::vector<std::string> inputs;  // every file read, which -o must not name

  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) die("usage: " + a + " needs a value");
      return argv[++i];
    };
    auto current = [&]() -> Edit& {
      if (edits.empty() || last_is_joint)
        die("usage: " + a + " must follow a --handle" +
            (last_is_joint ? " (a --joint takes --rotate only)" : ""));
      return edits.back();
    };
    if (a == "--handle") {
      edits.emplace_back();
      handle_names.push_back(value());
      last_is_joint = false;
    } else if (a == "--joint") {
      joint_edits.emplace_back();
      joint_edits.back().name = value();
      last_is_joint = true;
    } else if (a == "--rotate" && last_is_joint) {
      const std::string text = value();
      const auto v = numbers(text, 4, "--rotate");
      if (!(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] > 0))
        die("usage: --rotate: the axis " + text.substr(0, text.find_last_of(',')) +
            " has zero length (ax,ay,az must be a nonzero direction)");
      JointEdit& e = joint_edits.back();
      if (e.has_rotation)
        die("usage: --joint " + shown(e.name) + " has two --rotate (give --joint again to compose)");
      std::copy(v.begin(), v.begin() + 3, e.axis);
      e.degrees = v[3];
      e.has_rotation = true;
    } else if (a == "--animation") {
      animation = value();
    } else if (a == "--time") {
      animation_time = numbers(value(), 1, "--time")[0];
    } else if (a == "--skinning") {
      const std::string k = value();
      if (k == "lbs" || k == "dqs")
        lbs = true, dqs = k == "dqs";
      else if (k == "lrc")
        lbs = dqs = false;
      else
        die("usage: --skinning must be lrc, lbs or dqs, not \"" + shown(k) + "\"");
    } else if (a == "--rotate") {
      const std::string text = value();
      const auto v = numbers(text, 4, "--rotate");
      // Named here: the runtime only says bad_transform for a zero axis (lrc.hpp).
      const float axis[3] = {float(v[0]), float(v[1]), float(v[2])};
      const float length_squared = axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2];
      if (!(length_squared > 0) || !std::isfinite(length_squared))
        die("usage: --rotate: the axis " + text.substr(0, text.find_last_of(',')) + " has " +
            (length_squared > 0 ? "an overflowing length" : "zero length") +
            " (ax,ay,az must be a nonzero direction)");
      Edit& e = current();
      e.axis_angle = true;
      std::copy(v.begin(), v.begin() + 3, e.axis);
      e.degrees = v[3];
    } else if (a == "--matrix") {
      const auto v = numbers(value(), 9, "--matrix");
      std::copy(v.begin(), v.end(), current().linear);
    } else if (a == "--def") {
      inputs.push_back(value());
      const auto m = read_def(inputs.back());
      Edit& e = current();
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) e.linear[3 * r + c] = m[4 * r + c];
      for (int r = 0; r < 3; ++r) e.translate[r] = m[4 * r + 3];
      e.absolute_def = true;
    } else if (a == "--scale") {
      current().scale = numbers(value(), 1, "--scale")[0];
    } else if (a == "--translate") {
      const auto v = numbers(value(), 3, "--translate");
      std::copy(v.begin(), v.end(), current().translate);
    } else if (a == "--free-rotation") {
      current().free_rotation = true;
    } else if (a == "--refine") {
      if (!iterations_given) iterations = lrc::kConvergeIterationCap;
      if (!tolerance_given) tolerance = lrc::kRecommendedTolerance;
    } else if (a == "--tolerance") {
      const std::string v = value();
      char* end = nullptr;
      const double t = std::strtod(v.c_str(), &end);
      if (v.empty() || *end || !(t >= 0) || !std::isfinite(t))
        die("usage: --tolerance needs a finite number >= 0, got \"" + v + "\"");
      tolerance = float(t);
      tolerance_given = true;
    } else if (a == "--iterations") {
      const std::string v = value();
      char* end = nullptr;
      const long n = std::strtol(v.c_str(), &end, 10);
      if (v.empty() || *end || n < 0 || n > long(lrc::kMaxIterations))
        die("usage: --iterations needs a count from 0 to " + std::to_string(lrc::kMaxIterations) +
            ", got \"" + shown(v) + "\"");
      iterations = uint32_t(n);
      iterations_given = true;
      if (!tolerance_given) tolerance = 0;
    } else if (a == "--blend") {
      const std::string b = value();
      blend_given = true;
      if (b == "linear")
        blend = lrc::Blend::linear;
      else if (b == "rotation")
        blend = lrc::Blend::rotation;
      else
        die("usage: --blend must be linear or rotation");
    } else if (a == "--normalize") {
      const std::string b = value();
      if (b == "auto")
        normalize = lrc::Normalize::automatic;
      else if (b == "never")
        normalize = lrc::Normalize::never;
      else if (b == "always")
        normalize = lrc::Normalize::always;
      else
        die("usage: --normalize must be auto, never or always");
    } else if (a == "-o" || a == "--output") {
      out_path = value();
    } else if (a == "--source") {
      source_path = value();
    } else if (a == "--mesh") {
      source_mesh = value();
    } else if (a == "--instances") {
      instances = std::atoi(value().c_str());
      if (instances < 1 || instances > 100000) die("usage: --instances needs a count from 1 to 100000");
    } else if (a == "--threads") {
      threads = std::atoi(value().c_str());
      if (threads < 1 || threads > 256) die("usage: --threads needs a count from 1 to 256");
    } else if (a == "--batch") {
      batch = true;
    } else if (a == "--repeat") {
      repeat = std::atoi(value().c_str());
      if (repeat < 1) die("usage: --repeat needs a positive count");
    } else if (a == "-h" || a == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (a == "--version") {
      std::fputs(lrc::tools::version_line("lrc-pose").c_str(), stdout);
      return 0;
    } else if (!a.empty() && a[0] == '-') {
      die("usage: unknown option " + shown(a) + "\n" + kUsage);
    } else if (asset_path.empty()) {
      asset_path = a;
    } else {
      die("usage: unexpected argument " + shown(a));
    }
  }
  if (asset_path.empty() || out_path.empty())
    die(std::string("usage: an asset and -o OUT.obj are required\n") + kUsage);
  inputs.push_back(asset_path);
  if (!source_path.empty()) inputs.push_back(source_path);
  for (const std::string& in : inputs)
    if (lrc::tools::same_file(in, out_path))
      die("-o " + out_path + " is the input " + in + ": refusing to overwrite it");
  // The format comes from -o's extension, decided before any work
  // (after the refusal to overwrite an input, the more specific message).
  const std::string out_format = lrc::tools::lower_extension(out_path);
  const bool gltf_out = out_format == "glb" || out_format == "gltf";
  if (out_format != "obj" && out_format != "ply" && !gltf_out)
    die("usage: -o " + out_path + ": lrc-pose writes .obj, .ply, .glb or .gltf, not " +
        (out_format.empty() ? std::string("a name without extension") : "." + out_format));
#if !defined(LRC_POSE_GLTF_COPY)
  if (!source_path.empty())
    die("usage: --source: this lrc-pose was built without the offline library (LRC_BUILD_OFFLINE), which "
        "writes posed glTF copies; without --source it writes a glTF of its own");
#endif
  if (!gltf_out && !source_path.empty()) die("usage: --source is only used with -o OUT.glb or OUT.gltf");
  if (!source_mesh.empty() && source_path.empty()) die("usage: --mesh is only used with --source");

  const lrc::Status st = lrc::load_asset_file(asset_path.c_str(), &asset);
  if (st != lrc::Status::ok) die(asset_path + ": " + lrc::status_message(st));

  std::vector<lrc::HandleTransform> transforms(lrc::asset_handle_count(asset));
  // The joint pose: rest locals, each --joint's rotation applied in order; the
  // driven handles' transforms from it (the --handle edits below override them).
  const uint32_t joint_count = lrc::asset_joint_count(asset);
  std::vector<lrc::JointLocal> locals(joint_count);
  std::vector<float> joint_worlds(16 * size_t(joint_count)), rotation_vectors(3 * size_t(joint_count));
  std::vector<float> unwrap(3 * size_t(joint_count));  // handle_transforms_from_joints' state, from rest
  if (animation.empty() != std::isnan(animation_time))
    die("usage: --animation CLIP and --time T go together");
  if (!joint_edits.empty() || lbs || !animation.empty()) {
    if (joint_count == 0)
      die(asset_path +
          ": the asset has no skeleton (bake a skinned mesh to use --joint, --animation or --skinning lbs)");
    lrc::joint_rest_locals(asset, locals.data(), locals.size());
    if (!animation.empty()) {
      const int32_t clip = lrc::find_animation(asset, animation.c_str());
      if (clip < 0) {
        std::string known;
        for (uint32_t k = 0; k < lrc::asset_animation_count(asset); ++k) {
          lrc::AnimationInfo info;
          lrc::asset_animation_info(asset, k, &info);
          known += std::string(known.empty() ? "" : ", ") + info.name;
        }
        die("no animation \"" + shown(animation) + "\" in " + asset_path +
            (known.empty() ? " (it has none)" : " (it has: " + known + ")"));
      }
      // Played from its start at 60 fps or finer up to T, the unwrap state carried
      // frame to frame as a game plays it, so a joint the clip turns past 180 degrees
      // is read so and one near rest stays near rest. Held at the ends: T is clamped
      // to the clip in double, so --time 1e39 does not become an infinite float
      // (which sample_animation refuses).
      lrc::AnimationInfo info;
      lrc::asset_animation_info(asset, uint32_t(clip), &info);
      const double played = std::clamp(animation_time, 0.0, double(info.duration));
      const uint32_t steps = played > 0 ? uint32_t(std::ceil(played * 60)) : 0;
      std::vector<lrc::HandleTransform> scratch(transforms.size());
      for (uint32_t k = 0; k <= steps; ++k) {
        const double t = k == steps ? played : played * k / steps;
        lrc::joint_rest_locals(asset, locals.data(), locals.size());
        const lrc::Status as =
            lrc::sample_animation(asset, uint32_t(clip), float(t), locals.data(), locals.size());
        if (as != lrc::Status::ok) die(std::string("animation sampling failed: ") + lrc::status_message(as));
        if (k == steps) break;
        const lrc::Status ps = lrc::handle_transforms_from_joints(
            asset, locals.data(), locals.size(), joint_worlds.data(), rotation_vectors.data(), scratch.data(),
            scratch.size(), unwrap.data());
        if (ps != lrc::Status::ok)
          die(std::string("joint pose failed at t = ") + std::to_string(t) + ": " + lrc::status_message(ps));
      }
    }
    for (const JointEdit& e : joint_edits) {
      if (!e.has_rotation) die("usage: --joint " + shown(e.name) + " needs a --rotate ax,ay,az,deg");
      const int32_t j = lrc::find_joint(asset, e.name.c_str());
      if (j < 0) {
        std::string known;
        for (uint32_t k = 0; k < joint_count; ++k) {
          lrc::JointInfo info;
          lrc::asset_joint_info(asset, k, &info);
          known += std::string(known.empty() ? "" : ", ") + info.name;
        }
        die("no joint \"" + shown(e.name) + "\" in " + asset_path + " (it has: " + known + ")");
      }
      lrc::tools::rotate_joint_local(locals[size_t(j)], e.axis[0], e.axis[1], e.axis[2], e.degrees);
      lrc::tools::add_joint_turn(unwrap.data() + 3 * size_t(j), e.axis[0], e.axis[1], e.axis[2], e.degrees);
    }
    const lrc::Status js = lrc::handle_transforms_from_joints(
        asset, locals.data(), locals.size(), joint_worlds.data(), rotation_vectors.data(), transforms.data(),
        transforms.size(), unwrap.data());
    if (js != lrc::Status::ok) die(std::string("joint pose failed: ") + lrc::status_message(js));
    if (!blend_given) blend = lrc::Blend::rotation;  // twists beyond 180 degrees need it
  }
  for (size_t k = 0; k < edits.size(); ++k) {
    Edit& e = edits[k];
    e.handle = lrc::find_handle(asset, handle_names[k].c_str());
    if (e.handle < 0) {
      std::string known;
      for (uint32_t h = 0; h < lrc::asset_handle_count(asset); ++h) {
        lrc::HandleInfo info;
        lrc::RoiInfo roi;
        lrc::asset_handle_info(asset, h, &info);
        lrc::asset_roi_info(asset, info.roi, &roi);
        known += std::string(known.empty() ? "" : ", ") + roi.name + "/" + info.name;
      }
      die("no handle \"" + shown(handle_names[k]) + "\" in " + asset_path + " (it has: " + known + ")");
    }
    lrc::HandleInfo info;
    lrc::asset_handle_info(asset, uint32_t(e.handle), &info);
    lrc::HandleTransform& t = transforms[size_t(e.handle)];
    if (e.axis_angle) {
      const float axis[3] = {float(e.axis[0]), float(e.axis[1]), float(e.axis[2])};
      t = lrc::transform_axis_angle(axis, float(e.degrees * 3.14159265358979323846 / 180.0), float(e.scale));
    } else {
      float m[9];
      for (int i = 0; i < 9; ++i) m[i] = float(e.linear[i] * e.scale);
      t = lrc::transform_matrix(m);
    }
    for (int i = 0; i < 3; ++i) t.translation[i] = float(e.translate[i]);
    if (e.absolute_def) {
      // x -> A x + t about the origin equals A (x - p) + p + t' with t' = t + A p - p.
      for (int r = 0; r < 3; ++r) {
        double ap = 0;
        for (int c = 0; c < 3; ++c) ap += double(t.linear[3 * r + c]) * info.pivot[c];
        t.translation[r] = float(e.translate[r] + ap - info.pivot[r]);
      }
    }
    t.position_only = e.free_rotation;
  }

  const uint32_t render_count = lrc::asset_render_vertex_count(asset);
  std::vector<float> positions(3 * size_t(render_count)), normals(3 * size_t(render_count));
  // Tangents only for a glTF output of an asset baked with TANGENT.
  const bool want_tangents = gltf_out && lrc::asset_has_tangents(asset) && !lbs;
  std::vector<float> tangents(want_tangents ? 4 * size_t(render_count) : 0);
  const size_t ws_size = lrc::pose_workspace_size(asset);
  void* workspace =
      std::aligned_alloc(lrc::kWorkspaceAlignment, ws_size);  // a multiple of 64, as aligned_alloc needs
  lrc::PoseJob job;
  job.asset = asset;
  job.handles = transforms.data();
  job.handle_count = transforms.size();
  job.blend = blend;
  job.normalize = normalize;
  job.iterations = iterations;
  job.tolerance = tolerance;
  job.workspace = workspace;
  job.workspace_size = ws_size;
  job.output.positions = positions.data();
  job.output.normals = normals.data();
  job.output.vertex_count = render_count;
  job.output.tangents = want_tangents ? tangents.data() : nullptr;

  std::vector<double> times;
  const int runs = std::max(1, repeat);
  if (lbs) {
    if (instances != 1 || threads != 1 || batch)
      die("usage: --skinning lbs poses one instance (no --instances/--threads/--batch)");
    if (!edits.empty()) die("usage: --skinning lbs poses the joints: --handle edits have no meaning there");
    const size_t skin_size = lrc::skin_workspace_size(asset);
    if (skin_size == 0)
      die(asset_path + ": the asset has a skeleton but no skin weights (--skinning lbs needs them)");
    void* skin_workspace = std::aligned_alloc(lrc::kWorkspaceAlignment, skin_size);
    for (int r = 0; r < runs; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      const lrc::Status s = dqs ? lrc::skin_dual_quaternion(asset, joint_worlds.data(), joint_count,
                                                            skin_workspace, skin_size, job.output)
                                : lrc::skin_linear_blend(asset, joint_worlds.data(), joint_count,
                                                         skin_workspace, skin_size, job.output);
      times.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      if (s != lrc::Status::ok)
        die(std::string(dqs ? "dual quaternion" : "linear blend") +
            " skinning failed: " + lrc::status_message(s));
    }
    std::free(skin_workspace);
  } else if (instances == 1 && threads == 1 && !batch) {
    for (int r = 0; r < runs; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      const lrc::Status s = job.run();
      times.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      if (s != lrc::Status::ok) die(std::string("pose failed: ") + lrc::status_message(s));
    }
  } else {
    // Sized before any allocation: --instances 100000 of CesiumMan (about 245 KB an
    // instance) would need 24 GB.
    const uint64_t each = lrc::tools::PoseCrowd::instance_bytes(asset),
                   total_mb = (each * uint64_t(instances)) >> 20;
    if (each > kMaxCrowdBytes / uint64_t(instances))
      die("usage: --instances " + std::to_string(instances) + ": each instance of " + asset_path + " needs " +
          std::to_string((each + 1023) / 1024) + " KB, so the crowd would need " + std::to_string(total_mb) +
          " MB; lrc-pose allocates at most " + std::to_string(kMaxCrowdBytes >> 20) +
          " MB for a crowd (at most " + std::to_string(kMaxCrowdBytes / each) + " instances of this asset)");
    std::unique_ptr<lrc::tools::PoseCrowd> made;
    try {
      made = std::make_unique<lrc::tools::PoseCrowd>(job, uint32_t(instances), uint32_t(threads), batch);
    } catch (const std::bad_alloc&) {
      die("--instances " + std::to_string(instances) + ": out of memory for the crowd (" +
          std::to_string(total_mb) + " MB)");
    } catch (const std::system_error& e) {
      die("--threads " + std::to_string(threads) + ": cannot start the threads (" + e.what() + ")");
    }
    lrc::tools::PoseCrowd& crowd = *made;
    for (int r = 0; r < runs; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      const lrc::Status s = crowd.frame();
      times.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      if (s != lrc::Status::ok) die(std::string("pose failed: ") + lrc::status_message(s));
    }
    positions = crowd.positions(0);
    normals = crowd.normals(0);
    if (want_tangents) {  // the crowd keeps no tangents: instance 0 once more, alone
      const lrc::Status s = job.run();
      if (s != lrc::Status::ok) die(std::string("pose failed: ") + lrc::status_message(s));
    }
  }
  if (iterations > 0 && !lbs && instances == 1 && threads == 1 && !batch)
    for (uint32_t r = 0; r < lrc::asset_roi_count(asset); ++r) {
      lrc::RoiInfo roi;
      lrc::asset_roi_info(asset, r, &roi);
      std::printf("refinement: ROI %s %u iterations (cap %u, tolerance %g)\n", roi.name,
                  unsigned(job.iterations_used(r)), unsigned(iterations), double(tolerance));
    }
  if (repeat) {
    std::sort(times.begin(), times.end());
    std::printf(
        "per-frame median: %.4f ms (%d runs, %d instances on %d threads%s, %u render vertices each)\n",
        times[times.size() / 2], runs, instances, threads, batch ? ", batched" : "", render_count);
  }

#if defined(LRC_POSE_GLTF_COPY)
  if (gltf_out && !source_path.empty()) {
    const uint32_t* to_vertex = lrc::asset_render_to_vertex(asset);
    const float* rest = lrc::asset_rest_positions(asset);
    std::vector<float> rest_render(3 * size_t(render_count));
    for (uint32_t r = 0; r < render_count; ++r)
      std::memcpy(&rest_render[3 * size_t(r)], &rest[3 * size_t(to_vertex[r])], 12);
    // The runtime's normals at rest, so the copy turns the authored normals by the
    // pose instead of replacing them (gltf_copy.hpp).
    std::vector<float> rest_normals(3 * size_t(render_count)), scratch(3 * size_t(render_count));
    const std::vector<lrc::HandleTransform> at_rest(transforms.size(), lrc::transform_identity());
    lrc::PoseJob rest_job = job;
    rest_job.handles = at_rest.data();
    rest_job.output.positions = scratch.data();
    rest_job.output.normals = rest_normals.data();
    rest_job.output.tangents = nullptr;
    const lrc::Status rs = rest_job.run();
    if (rs != lrc::Status::ok) die(std::string("rest pose failed: ") + lrc::status_message(rs));
    lrc::offline::PosedRender posed;
    posed.vertex_count = render_count;
    posed.rest_positions = rest_render.data();
    posed.positions = positions.data();
    posed.normals = normals.data();
    posed.rest_normals = rest_normals.data();
    posed.tangents = want_tangents ? tangents.data() : nullptr;
    std::vector<std::string> warnings;
    try {
      // The copy's own checks first (they name the render vertex that differs), then
      // the byte identity the asset records (same positions, other faces or weights).
      lrc::offline::ImportOptions source_options;
      if (!source_mesh.empty()) lrc::offline::set_gltf_mesh(source_options, source_mesh);
      const std::vector<unsigned char> copy =
          lrc::offline::posed_gltf_copy(source_path, source_options, posed, out_format == "glb", warnings);
      refuse_other_source(asset, asset_path, source_path);
      const std::string problem = lrc::tools::write_file_atomically(out_path, copy.data(), copy.size());
      if (!problem.empty()) die(problem);
    } catch (const std::exception& e) {
      die(e.what());
    }
    for (const std::string& w : warnings) std::fprintf(stderr, "lrc-pose: warning: %s\n", w.c_str());
    std::free(workspace);
    lrc::destroy_asset(asset);
    return 0;
  }
#endif
  if (gltf_out) {  // a glTF of its own: the posed render vertices with the asset's UV sets
    std::vector<const float*> uv_sets;
    for (uint32_t s = 0; s < lrc::asset_uv_set_count(asset); ++s)
      uv_sets.push_back(lrc::asset_render_uvs(asset, s));
    lrc::tools::GltfMeshView mesh;
    mesh.vertex_count = render_count;
    mesh.positions = positions.data();
    mesh.normals = normals.data();
    mesh.tangents = want_tangents ? tangents.data() : nullptr;
    mesh.uv_sets = uv_sets.data();
    mesh.uv_set_count = uint32_t(uv_sets.size());
    mesh.face_count = lrc::asset_face_count(asset);
    mesh.indices = lrc::asset_render_indices(asset);
    mesh.generator = "lrc-pose " + std::string(lrc::version_string());
    mesh.name = "lrc-pose";
    const std::string problem = lrc::tools::write_gltf_file(out_path, mesh, out_format == "glb");
    if (!problem.empty()) die(problem);
    std::free(workspace);
    lrc::destroy_asset(asset);
    return 0;
  }
  if (out_format == "ply") {
    const std::string problem = lrc::tools::write_ply_file(
        out_path, positions.data(), normals.data(), render_count, lrc::asset_render_indices(asset),
        lrc::asset_face_count(asset), lrc::asset_render_uvs(asset, 0));
    if (!problem.empty()) die(problem);
    std::free(workspace);
    lrc::destroy_asset(asset);
    return 0;
  }

  // OBJ: every welded vertex in its original order (v), then per render vertex its
  // UV of set 0 (vt, when the asset has UVs) and its posed normal (vn), and the
  // faces in render topology (f v/vt/vn, 1-based): re-importing gives back the
  // positions, the UVs and the seam structure (one render vertex per distinct triple).
  const uint32_t n = lrc::asset_vertex_count(asset);
  std::vector<float> welded(3 * size_t(n));
  const uint32_t* to_vertex = lrc::asset_render_to_vertex(asset);
  for (uint32_t r = 0; r < render_count; ++r)
    std::memcpy(&welded[3 * size_t(to_vertex[r])], &positions[3 * size_t(r)], 12);
  lrc::tools::AtomicFile out(out_path);
  if (!out.file()) die(out.error());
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
  if (!problem.empty()) die(problem);
  std::free(workspace);
  lrc::destroy_asset(asset);
  return 0;
}

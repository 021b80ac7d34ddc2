#include "pose_cli.hpp"

#include "atomic_file.hpp"
#include "joint_rotation.hpp"
#include "lrc/animation.hpp"
#include "pose_crowd.hpp"
#include "tool_cli.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <system_error>

namespace lrc::tools {

void fail(const std::string& message) { throw CliError(message); }

int report_error(const char* tool, const std::string& message) {
  constexpr size_t kMaxMessage = 16384;  // the usage text and an asset's name lists fit
  const std::string text = message.size() <= kMaxMessage
                               ? message
                               : message.substr(0, kMaxMessage) + "... (" +
                                     std::to_string(message.size() - kMaxMessage) + " more bytes)";
  std::fprintf(stderr, "%s: %s\n", tool, text.c_str());
  return message.rfind("usage", 0) == 0 ? 2 : 1;
}

std::string shown(const std::string& s) {
  constexpr size_t kShown = 64;  // a 1 MB --animation name is not echoed whole
  return s.size() <= kShown ? s : s.substr(0, kShown) + "... (" + std::to_string(s.size()) + " bytes)";
}

void FreeDeleter::operator()(void* p) const { std::free(p); }

namespace {

std::vector<double> numbers(const std::string& text, size_t count, const char* flag) {
  std::vector<double> out;
  const char* p = text.c_str();
  while (*p) {
    char* end = nullptr;
    const double v = std::strtod(p, &end);
    if (end == p || !std::isfinite(v))
      fail(std::string(flag) + ": \"" + shown(text) + "\" is not a list of " + std::to_string(count) +
           " numbers");
    out.push_back(v);
    p = end;
    if (*p == ',') ++p;
  }
  if (out.size() != count)
    fail(std::string(flag) + ": expected " + std::to_string(count) + " comma-separated numbers, got " +
         std::to_string(out.size()));
  return out;
}

std::vector<double> read_def(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "r");
  if (!f) fail(path + ": cannot open");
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
  if (m.size() != 16) fail(path + ": expected a 4x4 matrix (16 numbers), found " + std::to_string(m.size()));
  return m;
}

// The command line, read flag by flag; `i` is the flag's index.
struct Parser {
  int argc;
  char** argv;
  PoseOptions& o;
  bool last_is_joint = false;  // the target of the next --rotate
  bool iterations_given = false, tolerance_given = false;

  std::string value(int& i, const std::string& a) const {
    if (i + 1 >= argc) fail("usage: " + a + " needs a value");
    return argv[++i];
  }
  HandleEdit& current(const std::string& a) const {
    if (o.edits.empty() || last_is_joint)
      fail("usage: " + a + " must follow a --handle" +
           (last_is_joint ? " (a --joint takes --rotate only)" : ""));
    return o.edits.back();
  }
  bool joint_flag(int& i, const std::string& a);
  bool handle_flag(int& i, const std::string& a);
  bool solve_flag(int& i, const std::string& a);
  bool run_flag(int& i, const std::string& a);
};

bool Parser::joint_flag(int& i, const std::string& a) {
  if (a == "--joint") {
    o.joint_edits.emplace_back();
    o.joint_edits.back().name = value(i, a);
    last_is_joint = true;
  } else if (a == "--rotate" && last_is_joint) {
    const std::string text = value(i, a);
    const auto v = numbers(text, 4, "--rotate");
    if (!(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] > 0))
      fail("usage: --rotate: the axis " + text.substr(0, text.find_last_of(',')) +
           " has zero length (ax,ay,az must be a nonzero direction)");
    JointEdit& e = o.joint_edits.back();
    if (e.has_rotation)
      fail("usage: --joint " + shown(e.name) + " has two --rotate (give --joint again to compose)");
    std::copy(v.begin(), v.begin() + 3, e.axis);
    e.degrees = v[3];
    e.has_rotation = true;
  } else if (a == "--animation") {
    o.animation = value(i, a);
  } else if (a == "--time") {
    o.animation_time = numbers(value(i, a), 1, "--time")[0];
    o.time_given = true;
  } else if (a == "--twist") {
    const std::string k = value(i, a);
    if (k != "on" && k != "off") fail("usage: --twist must be on or off, not \"" + shown(k) + "\"");
    o.twist = k == "on";
  } else if (a == "--skinning") {
    const std::string k = value(i, a);
    if (k == "lbs" || k == "dqs")
      o.lbs = true, o.dqs = k == "dqs";
    else if (k == "lrc")
      o.lbs = o.dqs = false;
    else
      fail("usage: --skinning must be lrc, lbs or dqs, not \"" + shown(k) + "\"");
  } else {
    return false;
  }
  return true;
}

bool Parser::handle_flag(int& i, const std::string& a) {
  if (a == "--handle") {
    o.edits.emplace_back();
    o.edits.back().name = value(i, a);
    last_is_joint = false;
  } else if (a == "--rotate") {
    const std::string text = value(i, a);
    const auto v = numbers(text, 4, "--rotate");
    // Named here: the runtime only says bad_transform for a zero axis (lrc.hpp).
    const float axis[3] = {float(v[0]), float(v[1]), float(v[2])};
    const float length_squared = axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2];
    if (!(length_squared > 0) || !std::isfinite(length_squared))
      fail("usage: --rotate: the axis " + text.substr(0, text.find_last_of(',')) + " has " +
           (length_squared > 0 ? "an overflowing length" : "zero length") +
           " (ax,ay,az must be a nonzero direction)");
    HandleEdit& e = current(a);
    e.axis_angle = true;
    std::copy(v.begin(), v.begin() + 3, e.axis);
    e.degrees = v[3];
  } else if (a == "--matrix") {
    const auto v = numbers(value(i, a), 9, "--matrix");
    std::copy(v.begin(), v.end(), current(a).linear);
  } else if (a == "--def") {
    o.inputs.push_back(value(i, a));
    const auto m = read_def(o.inputs.back());
    HandleEdit& e = current(a);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) e.linear[3 * r + c] = m[4 * r + c];
    for (int r = 0; r < 3; ++r) e.translate[r] = m[4 * r + 3];
    e.absolute_def = true;
  } else if (a == "--scale") {
    current(a).scale = numbers(value(i, a), 1, "--scale")[0];
  } else if (a == "--translate") {
    const auto v = numbers(value(i, a), 3, "--translate");
    std::copy(v.begin(), v.end(), current(a).translate);
  } else if (a == "--free-rotation") {
    current(a).free_rotation = true;
  } else {
    return false;
  }
  return true;
}

bool Parser::solve_flag(int& i, const std::string& a) {
  if (a == "--refine") {
    if (!iterations_given) o.iterations = kConvergeIterationCap;
    if (!tolerance_given) o.tolerance = kRecommendedTolerance;
  } else if (a == "--tolerance") {
    const std::string v = value(i, a);
    char* end = nullptr;
    const double t = std::strtod(v.c_str(), &end);
    if (v.empty() || *end || !(t >= 0) || !std::isfinite(t))
      fail("usage: --tolerance needs a finite number >= 0, got \"" + v + "\"");
    o.tolerance = float(t);
    tolerance_given = true;
  } else if (a == "--iterations") {
    const std::string v = value(i, a);
    char* end = nullptr;
    const long n = std::strtol(v.c_str(), &end, 10);
    if (v.empty() || *end || n < 0 || n > long(kMaxIterations))
      fail("usage: --iterations needs a count from 0 to " + std::to_string(kMaxIterations) + ", got \"" +
           shown(v) + "\"");
    o.iterations = uint32_t(n);
    iterations_given = true;
    if (!tolerance_given) o.tolerance = 0;
  } else if (a == "--blend") {
    const std::string b = value(i, a);
    o.blend_given = true;
    if (b == "linear")
      o.blend = Blend::linear;
    else if (b == "rotation")
      o.blend = Blend::rotation;
    else
      fail("usage: --blend must be linear or rotation");
  } else if (a == "--normalize") {
    const std::string b = value(i, a);
    if (b == "auto")
      o.normalize = Normalize::automatic;
    else if (b == "never")
      o.normalize = Normalize::never;
    else if (b == "always")
      o.normalize = Normalize::always;
    else
      fail("usage: --normalize must be auto, never or always");
  } else {
    return false;
  }
  return true;
}

bool Parser::run_flag(int& i, const std::string& a) {
  if (a == "-o" || a == "--output") {
    o.out_path = value(i, a);
  } else if (a == "--source") {
    o.source_path = value(i, a);
  } else if (a == "--mesh") {
    o.source_mesh = value(i, a);
  } else if (a == "--instances") {
    o.instances = std::atoi(value(i, a).c_str());
    if (o.instances < 1 || o.instances > 100000) fail("usage: --instances needs a count from 1 to 100000");
  } else if (a == "--threads") {
    o.threads = std::atoi(value(i, a).c_str());
    if (o.threads < 1 || o.threads > 256) fail("usage: --threads needs a count from 1 to 256");
  } else if (a == "--batch") {
    o.batch = true;
  } else if (a == "--repeat") {
    o.repeat = std::atoi(value(i, a).c_str());
    if (o.repeat < 1) fail("usage: --repeat needs a positive count");
  } else {
    return false;
  }
  return true;
}

}  // namespace

bool parse_pose_options(int argc, char** argv, const PoseTool& tool, PoseOptions& o) {
  Parser p{argc, argv, o};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (p.joint_flag(i, a) || p.handle_flag(i, a) || p.solve_flag(i, a) || p.run_flag(i, a)) continue;
    if (a == "-h" || a == "--help") {
      std::fputs(tool.usage, stdout);
      return false;
    } else if (a == "--version") {
      std::fputs(version_line(tool.name).c_str(), stdout);
      return false;
    } else if (!a.empty() && a[0] == '-') {
      fail("usage: unknown option " + shown(a) + "\n" + tool.usage);
    } else if (o.asset_path.empty()) {
      o.asset_path = a;
    } else {
      fail("usage: unexpected argument " + shown(a));
    }
  }
  if (o.asset_path.empty() || o.out_path.empty()) fail(std::string(tool.required) + "\n" + tool.usage);
  o.inputs.push_back(o.asset_path);
  if (!o.source_path.empty()) o.inputs.push_back(o.source_path);
  for (const std::string& in : o.inputs)
    if (same_file(in, o.out_path))
      fail("-o " + o.out_path + " is the input " + in + ": refusing to overwrite it");
  return true;
}

AssetPtr load_pose_asset(const PoseOptions& o) {
  Asset* asset = nullptr;
  const Status st = load_asset_file(o.asset_path.c_str(), &asset);
  if (st != Status::ok) fail(o.asset_path + ": " + status_message(st));
  return AssetPtr(asset);
}

namespace {

// "a, b, c": every name `name_of(k)` gives for k < count.
template <class NameOf>
std::string name_list(uint32_t count, NameOf name_of) {
  std::string known;
  for (uint32_t k = 0; k < count; ++k) known += std::string(known.empty() ? "" : ", ") + name_of(k);
  return known;
}

// The joints' handle-driving state while a pose is built: rest locals, each joint's
// world matrix and rotation vector, and handle_transforms_from_joints' unwrap state;
// with the twist stage (an asset with twist fields, --twist on) the joints' twists,
// the handles then the swing-only skeleton's.
struct JointPose {
  std::vector<JointLocal> locals;
  std::vector<float> worlds, rotation_vectors, unwrap;
  std::vector<JointTwist> twists;  // empty without the twist stage
  JointPose(const Asset* asset, bool twist)
      : locals(asset_joint_count(asset)),
        worlds(16 * locals.size()),
        rotation_vectors(3 * locals.size()),
        unwrap(3 * locals.size()),
        twists(twist && asset_has_twist(asset) ? locals.size() : 0) {}
  Status drive(const Asset* asset, HandleTransform* transforms, size_t count) {
    if (!twists.empty())
      return handle_transforms_and_twists_from_joints(asset, locals.data(), locals.size(), worlds.data(),
                                                      rotation_vectors.data(), transforms, count,
                                                      twists.data(), twists.size(), unwrap.data());
    return handle_transforms_from_joints(asset, locals.data(), locals.size(), worlds.data(),
                                         rotation_vectors.data(), transforms, count, unwrap.data());
  }
};

// The clip's pose at o.animation_time into j.locals. Played from its start at 60 fps
// or finer up to T, the unwrap state carried frame to frame as a game plays it, so a
// joint the clip turns past 180 degrees is read so and one near rest stays near rest.
// Held at the ends: T is clamped to the clip in double, so --time 1e39 does not become
// an infinite float (which sample_animation refuses).
void play_animation(const Asset* asset, const PoseOptions& o, size_t handle_count, JointPose& j) {
  const int32_t clip = find_animation(asset, o.animation.c_str());
  if (clip < 0) {
    const std::string known = name_list(asset_animation_count(asset), [&](uint32_t k) {
      AnimationInfo info;
      asset_animation_info(asset, k, &info);
      return std::string(info.name);
    });
    fail("no animation \"" + shown(o.animation) + "\" in " + o.asset_path +
         (known.empty() ? " (it has none)" : " (it has: " + known + ")"));
  }
  AnimationInfo info;
  asset_animation_info(asset, uint32_t(clip), &info);
  const double played = std::clamp(o.animation_time, 0.0, double(info.duration));
  const uint32_t steps = played > 0 ? uint32_t(std::ceil(played * 60)) : 0;
  std::vector<HandleTransform> scratch(handle_count);
  for (uint32_t k = 0; k <= steps; ++k) {
    const double t = k == steps ? played : played * k / steps;
    joint_rest_locals(asset, j.locals.data(), j.locals.size());
    const Status as = sample_animation(asset, uint32_t(clip), float(t), j.locals.data(), j.locals.size());
    if (as != Status::ok) fail(std::string("animation sampling failed: ") + status_message(as));
    if (k == steps) break;
    const Status ps = j.drive(asset, scratch.data(), scratch.size());
    if (ps != Status::ok)
      fail(std::string("joint pose failed at t = ") + std::to_string(t) + ": " + status_message(ps));
  }
}

// The joint pose: rest locals (or the clip's), each --joint's rotation applied in
// order; the driven handles' transforms from it.
void joint_pose(const Asset* asset, const PoseOptions& o, Pose& pose) {
  const uint32_t joint_count = asset_joint_count(asset);
  JointPose j(asset, o.twist && !o.lbs);
  if (joint_count == 0)
    fail(o.asset_path +
         ": the asset has no skeleton (bake a skinned mesh to use --joint, --animation or --skinning lbs)");
  joint_rest_locals(asset, j.locals.data(), j.locals.size());
  if (!o.animation.empty()) play_animation(asset, o, pose.transforms.size(), j);
  for (const JointEdit& e : o.joint_edits) {
    if (!e.has_rotation) fail("usage: --joint " + shown(e.name) + " needs a --rotate ax,ay,az,deg");
    const int32_t joint = find_joint(asset, e.name.c_str());
    if (joint < 0)
      fail("no joint \"" + shown(e.name) + "\" in " + o.asset_path + " (it has: " +
           name_list(joint_count,
                     [&](uint32_t k) {
                       JointInfo info;
                       asset_joint_info(asset, k, &info);
                       return std::string(info.name);
                     }) +
           ")");
    rotate_joint_local(j.locals[size_t(joint)], e.axis[0], e.axis[1], e.axis[2], e.degrees);
    add_joint_turn(j.unwrap.data() + 3 * size_t(joint), e.axis[0], e.axis[1], e.axis[2], e.degrees);
  }
  const Status js = j.drive(asset, pose.transforms.data(), pose.transforms.size());
  if (js != Status::ok) fail(std::string("joint pose failed: ") + status_message(js));
  if (!o.blend_given) pose.blend = Blend::rotation;  // twists beyond 180 degrees need it
  pose.joint_worlds = std::move(j.worlds);
  pose.twists = std::move(j.twists);
}

// One --handle edit's transform (it overrides what the joints gave that handle).
HandleTransform handle_transform(const HandleEdit& e, const HandleInfo& info) {
  HandleTransform t;
  if (e.axis_angle) {
    const float axis[3] = {float(e.axis[0]), float(e.axis[1]), float(e.axis[2])};
    t = transform_axis_angle(axis, float(e.degrees * 3.14159265358979323846 / 180.0), float(e.scale));
  } else {
    float m[9];
    for (int i = 0; i < 9; ++i) m[i] = float(e.linear[i] * e.scale);
    t = transform_matrix(m);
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
  return t;
}

}  // namespace

Pose build_pose(const Asset* asset, const PoseOptions& o) {
  Pose pose;
  pose.transforms.resize(asset_handle_count(asset));
  pose.joint_worlds.resize(16 * size_t(asset_joint_count(asset)));
  pose.blend = o.blend;
  if (o.animation.empty() == o.time_given) fail("usage: --animation CLIP and --time T go together");
  if (!o.joint_edits.empty() || o.lbs || !o.animation.empty()) joint_pose(asset, o, pose);
  for (const HandleEdit& e : o.edits) {
    const int32_t handle = find_handle(asset, e.name.c_str());
    if (handle < 0)
      fail("no handle \"" + shown(e.name) + "\" in " + o.asset_path + " (it has: " +
           name_list(asset_handle_count(asset),
                     [&](uint32_t h) {
                       HandleInfo info;
                       RoiInfo roi;
                       asset_handle_info(asset, h, &info);
                       asset_roi_info(asset, info.roi, &roi);
                       return std::string(roi.name) + "/" + info.name;
                     }) +
           ")");
    HandleInfo info;
    asset_handle_info(asset, uint32_t(handle), &info);
    pose.transforms[size_t(handle)] = handle_transform(e, info);
  }
  return pose;
}

namespace {

// The most a --instances crowd may allocate (workspaces and outputs together):
// 4 GiB, 1 GiB in a 32-bit address space.
constexpr uint64_t kMaxCrowdBytes = sizeof(void*) >= 8 ? uint64_t(4) << 30 : uint64_t(1) << 30;

double milliseconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// --skinning lbs|dqs: the joint pose skinned classically, one instance.
void run_skinning(const Asset* asset, const PoseOptions& o, const Pose& pose, Posed& posed,
                  std::vector<double>& times) {
  if (!o.single()) fail("usage: --skinning lbs poses one instance (no --instances/--threads/--batch)");
  if (!o.edits.empty()) fail("usage: --skinning lbs poses the joints: --handle edits have no meaning there");
  const size_t skin_size = skin_workspace_size(asset);
  if (skin_size == 0)
    fail(o.asset_path + ": the asset has a skeleton but no skin weights (--skinning lbs needs them)");
  const std::unique_ptr<void, FreeDeleter> skin_workspace(std::aligned_alloc(kWorkspaceAlignment, skin_size));
  const uint32_t joint_count = asset_joint_count(asset);
  for (int r = 0; r < std::max(1, o.repeat); ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    const Status s = o.dqs ? skin_dual_quaternion(asset, pose.joint_worlds.data(), joint_count,
                                                  skin_workspace.get(), skin_size, posed.job.output)
                           : skin_linear_blend(asset, pose.joint_worlds.data(), joint_count,
                                               skin_workspace.get(), skin_size, posed.job.output);
    times.push_back(milliseconds_since(t0));
    if (s != Status::ok)
      fail(std::string(o.dqs ? "dual quaternion" : "linear blend") +
           " skinning failed: " + status_message(s));
  }
}

// --instances N --threads T [--batch]: every frame poses the crowd; instance 0 is the output.
void run_crowd(const Asset* asset, const PoseOptions& o, Posed& posed, std::vector<double>& times) {
  // Sized before any allocation: --instances 100000 of CesiumMan (about 245 KB an
  // instance) would need 24 GB.
  const uint64_t each = PoseCrowd::instance_bytes(asset), total_mb = (each * uint64_t(o.instances)) >> 20;
  if (each > kMaxCrowdBytes / uint64_t(o.instances))
    fail("usage: --instances " + std::to_string(o.instances) + ": each instance of " + o.asset_path +
         " needs " + std::to_string((each + 1023) / 1024) + " KB, so the crowd would need " +
         std::to_string(total_mb) + " MB; lrc-pose allocates at most " +
         std::to_string(kMaxCrowdBytes >> 20) + " MB for a crowd (at most " +
         std::to_string(kMaxCrowdBytes / each) + " instances of this asset)");
  std::unique_ptr<PoseCrowd> made;
  try {
    made = std::make_unique<PoseCrowd>(posed.job, uint32_t(o.instances), uint32_t(o.threads), o.batch);
  } catch (const std::bad_alloc&) {
    fail("--instances " + std::to_string(o.instances) + ": out of memory for the crowd (" +
         std::to_string(total_mb) + " MB)");
  } catch (const std::system_error& e) {
    fail("--threads " + std::to_string(o.threads) + ": cannot start the threads (" + e.what() + ")");
  }
  PoseCrowd& crowd = *made;
  for (int r = 0; r < std::max(1, o.repeat); ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    const Status s = crowd.frame();
    times.push_back(milliseconds_since(t0));
    if (s != Status::ok) fail(std::string("pose failed: ") + status_message(s));
  }
  posed.positions = crowd.positions(0);
  posed.normals = crowd.normals(0);
  if (posed.job.output.tangents) {  // the crowd keeps no tangents: instance 0 once more, alone
    const Status s = posed.job.run();
    if (s != Status::ok) fail(std::string("pose failed: ") + status_message(s));
  }
}

void prepare_job(const Asset* asset, const PoseOptions& o, const Pose& pose, bool want_tangents,
                 Posed& posed) {
  const uint32_t render_count = asset_render_vertex_count(asset);
  posed.positions.assign(3 * size_t(render_count), 0.0f);
  posed.normals.assign(3 * size_t(render_count), 0.0f);
  posed.tangents.assign(want_tangents ? 4 * size_t(render_count) : 0, 0.0f);
  const size_t ws_size = pose_workspace_size(asset);
  // A multiple of 64, as aligned_alloc needs.
  posed.workspace.reset(std::aligned_alloc(kWorkspaceAlignment, ws_size));
  PoseJob& job = posed.job;
  job.asset = asset;
  job.handles = pose.transforms.data();
  job.handle_count = pose.transforms.size();
  job.blend = pose.blend;
  job.normalize = o.normalize;
  job.iterations = o.iterations;
  job.tolerance = o.tolerance;
  job.twists = pose.twists.empty() ? nullptr : pose.twists.data();
  job.twist_count = pose.twists.size();
  job.workspace = posed.workspace.get();
  job.workspace_size = ws_size;
  job.output.positions = posed.positions.data();
  job.output.normals = posed.normals.data();
  job.output.vertex_count = render_count;
  job.output.tangents = want_tangents ? posed.tangents.data() : nullptr;
}

}  // namespace

void run_pose(const Asset* asset, const PoseOptions& o, const Pose& pose, bool want_tangents, Posed& posed) {
  prepare_job(asset, o, pose, want_tangents && asset_has_tangents(asset) && !o.lbs, posed);
  std::vector<double> times;
  if (o.lbs) {
    run_skinning(asset, o, pose, posed, times);
  } else if (o.single()) {
    for (int r = 0; r < std::max(1, o.repeat); ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      const Status s = posed.job.run();
      times.push_back(milliseconds_since(t0));
      if (s != Status::ok) fail(std::string("pose failed: ") + status_message(s));
    }
  } else {
    run_crowd(asset, o, posed, times);
  }
  if (o.iterations > 0 && !o.lbs && o.single())
    for (uint32_t r = 0; r < asset_roi_count(asset); ++r) {
      RoiInfo roi;
      asset_roi_info(asset, r, &roi);
      std::printf("refinement: ROI %s %u iterations (cap %u, tolerance %g)\n", roi.name,
                  unsigned(posed.job.iterations_used(r)), unsigned(o.iterations), double(o.tolerance));
    }
  if (o.repeat) {
    std::sort(times.begin(), times.end());
    std::printf(
        "per-frame median: %.4f ms (%d runs, %d instances on %d threads%s, %u render vertices each)\n",
        times[times.size() / 2], std::max(1, o.repeat), o.instances, o.threads, o.batch ? ", batched" : "",
        unsigned(posed.job.output.vertex_count));
  }
}

}  // namespace lrc::tools

// lrc-bench-skin: per-frame cost, one thread, of posing a skinned character by
// joints with lrc (clip sampling + forward kinematics + handle transforms from
// joints + PoseJob with Blend::rotation, one-shot and with k refinement
// iterations) beside the runtime's linear blend skinning of the same frames (clip
// sampling + forward kinematics + skin_linear_blend) and its dual quaternion
// skinning (skin_dual_quaternion), in the same run. Cases: the
// procedural skinned arm (offline/procedural.hpp; an elbow bend and twist sweeping
// 0..270 degrees), and fox.glb's Walk and cesium-man.glb's clip from the shared
// meshes (--meshes DIR, $LRC_MESHES or ../shared/meshes) when present; or instead the
// skinned glTF characters named on the command line, each playing --clip NAME, else
// its first clip, else (no clip) every joint swept about its local x axis by 0..20
// degrees; or with --creature only the procedural 16k-vertex, 66-joint creature
// (make_skinned_creature, swept so). Characters are baked as `lrc-bake --rig skin` does (frames spread evenly
// over the clip). Times are this thread's CPU time (a shared machine's descheduled
// time is not counted), median over the frames.
// Usage: lrc-bench-skin [CHAR.glb...] [--clip NAME] [--frames N] [--iterations K] [--core-weight W]
//                       [--weights uniform|cotangent] [--normals authored|recomputed] [--meshes DIR]
//                       [--creature]
// --normals: bake with the mesh's authored normals (the default, as lrc-bake) or without.
#include "joint_rotation.hpp"
#include "lrc/animation.hpp"
#include "lrc/lrc.hpp"
#include "lrc/offline/bake.hpp"
#include "lrc/offline/import.hpp"
#include "lrc/offline/procedural.hpp"
#include "lrc/offline/rig.hpp"
#include "meshes_dir.hpp"
#include "tool_cli.hpp"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

namespace {

double thread_ms() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

// Median over `frames` calls of body(frame), after one untimed warm-up call.
double median_ms(int frames, const std::function<void(int)>& body) {
  std::vector<double> t;
  body(0);
  for (int f = 0; f < frames; ++f) {
    const double t0 = thread_ms();
    body(f);
    t.push_back(thread_ms() - t0);
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

// l's rotation = rest's * R(axis, degrees), as lrc-pose --joint --rotate poses.
void set_rotation(lrc::JointLocal& l, const lrc::JointLocal& rest, double ax, double ay, double az,
                  double degrees) {
  for (int k = 0; k < 4; ++k) l.rotation[k] = rest.rotation[k];
  lrc::tools::rotate_joint_local(l, ax, ay, az, degrees);
}

struct Settings {
  int frames = 2000;
  uint32_t iterations = lrc::kRecommendedIterations;
  lrc::offline::SkinRigOptions rig;
  lrc::offline::LaplacianWeights weights = lrc::offline::LaplacianWeights::uniform;
  bool recomputed_normals = false;  // --normals recomputed: bake without the authored normals
};

// One character: bakes it, then times the four per-frame paths on the same frames.
// `clip_name`: the clip to play; empty: the first clip; null, or empty on an asset
// without clips: the sweep (the procedural arm's elbow, else every joint).
bool run_case(const char* name, const lrc::offline::Mesh& mesh, const lrc::offline::RenderTopology& render,
              const lrc::offline::RenderAttributes& attributes,
              const std::vector<lrc::offline::RoiSpec>& rois, const lrc::offline::Rig& rig,
              const char* clip_name, const Settings& s) {
  lrc::offline::BakeOptions options;
  options.rig = &rig;
  options.weights = s.weights;
  lrc::offline::RenderAttributes baked = attributes;
  if (s.recomputed_normals) baked.normals.clear();
  const bool authored = std::any_of(baked.normals.begin(), baked.normals.end(),
                                    [](const Eigen::Vector3f& n) { return !std::isnan(n.x()); });
  options.twist_fields = true;  // as lrc-bake --rig skin bakes: the twist row needs them
  const std::vector<uint8_t> bytes =
      lrc::offline::bake_asset(mesh, render, baked, lrc::offline::build_topology(mesh), rois, options).bytes;
  lrc::Asset* asset = nullptr;
  if (lrc::load_asset(bytes.data(), bytes.size(), &asset) != lrc::Status::ok)
    return std::fprintf(stderr, "%s: load failed\n", name), false;
  const uint32_t joints = lrc::asset_joint_count(asset), render_count = lrc::asset_render_vertex_count(asset);
  std::vector<lrc::JointLocal> rest(joints), locals(joints);
  lrc::joint_rest_locals(asset, rest.data(), joints);
  std::vector<float> worlds(16 * size_t(joints)), vectors(3 * size_t(joints));
  std::vector<lrc::HandleTransform> handles(lrc::asset_handle_count(asset));
  std::vector<float> positions(3 * size_t(render_count)), normals(3 * size_t(render_count));
  const size_t ws = lrc::pose_workspace_size(asset), ss = lrc::skin_workspace_size(asset);
  void* workspace = std::aligned_alloc(lrc::kWorkspaceAlignment, ws);
  void* skin = std::aligned_alloc(lrc::kWorkspaceAlignment, ss);
  lrc::PoseJob job;
  job.asset = asset;
  job.handles = handles.data();
  job.handle_count = handles.size();
  job.blend = lrc::Blend::rotation;
  job.workspace = workspace;
  job.workspace_size = ws;
  job.output = {positions.data(), 12, normals.data(), 12, render_count};
  if (clip_name && !*clip_name) {
    lrc::AnimationInfo first{};
    clip_name =
        lrc::asset_animation_count(asset) && lrc::asset_animation_info(asset, 0, &first) == lrc::Status::ok
            ? first.name
            : nullptr;
  }
  const int32_t clip = clip_name ? lrc::find_animation(asset, clip_name) : -1;
  float duration = 0;
  if (clip_name) {
    lrc::AnimationInfo info;
    if (clip < 0 || lrc::asset_animation_info(asset, uint32_t(clip), &info) != lrc::Status::ok)
      return std::fprintf(stderr, "%s: no clip %s\n", name, clip_name), false;
    duration = info.duration;
  }
  const int32_t elbow = lrc::find_joint(asset, "elbow");
  bool ok = true;
  // The frame's joint locals: the clip at an evenly spread time, or the arm's sweep.
  auto sample = [&](int frame) {
    locals = rest;
    if (clip >= 0) {
      const float t = duration * float(frame % 100) / 99.0f;
      ok &= lrc::sample_animation(asset, uint32_t(clip), t, locals.data(), joints) == lrc::Status::ok;
    } else if (elbow >= 0) {
      const double t = double(frame % 100) / 99.0;
      set_rotation(locals[size_t(elbow)], rest[size_t(elbow)], 1, 0, 3 * t, 270 * t);  // bend + twist
    } else {
      const double t = double(frame % 100) / 99.0;
      for (uint32_t j = 0; j < joints; ++j) set_rotation(locals[j], rest[j], 1, 0, 0, 20 * t);
    }
  };
  // The unwrap state carried frame to frame, reset where the frames start over.
  std::vector<float> unwrap(3 * size_t(joints));
  auto to_handles = [&](int frame) {
    sample(frame);
    if (frame % 100 == 0) std::fill(unwrap.begin(), unwrap.end(), 0.0f);
    ok &=
        lrc::handle_transforms_from_joints(asset, locals.data(), joints, worlds.data(), vectors.data(),
                                           handles.data(), handles.size(), unwrap.data()) == lrc::Status::ok;
  };
  const double fk = median_ms(s.frames, to_handles);
  job.iterations = 0;
  const double lrc_ms =
      median_ms(s.frames, [&](int f) { to_handles(f), ok &= job.run() == lrc::Status::ok; });
  // The twist stage (an asset with twist fields): swing-only handles, twists after the solve.
  std::vector<lrc::JointTwist> twists(joints);
  double twist_ms = -1;
  if (lrc::asset_has_twist(asset)) {
    lrc::PoseJob twisted = job;
    twisted.twists = twists.data();
    twisted.twist_count = twists.size();
    twist_ms = median_ms(s.frames, [&](int f) {
      sample(f);
      if (f % 100 == 0) std::fill(unwrap.begin(), unwrap.end(), 0.0f);
      ok &= lrc::handle_transforms_and_twists_from_joints(
                asset, locals.data(), joints, worlds.data(), vectors.data(), handles.data(), handles.size(),
                twists.data(), twists.size(), unwrap.data()) == lrc::Status::ok;
      ok &= twisted.run() == lrc::Status::ok;
    });
  }
  job.iterations = s.iterations;
  const double refined_ms =
      median_ms(s.frames, [&](int f) { to_handles(f), ok &= job.run() == lrc::Status::ok; });
  const double lbs_ms = median_ms(s.frames, [&](int f) {
    sample(f);
    ok &= lrc::joint_world_matrices(asset, locals.data(), joints, worlds.data()) == lrc::Status::ok;
    ok &= lrc::skin_linear_blend(asset, worlds.data(), joints, skin, ss, job.output) == lrc::Status::ok;
  });
  const double dqs_ms = median_ms(s.frames, [&](int f) {
    sample(f);
    ok &= lrc::joint_world_matrices(asset, locals.data(), joints, worlds.data()) == lrc::Status::ok;
    ok &= lrc::skin_dual_quaternion(asset, worlds.data(), joints, skin, ss, job.output) == lrc::Status::ok;
  });
  std::printf(
      "%s: %u vertices, %u joints, %zu handles, %s weights, %s normals%s%s; per-frame median over %d "
      "frames, one thread:\n",
      name, lrc::asset_vertex_count(asset), joints, handles.size(),
      s.weights == lrc::offline::LaplacianWeights::cotangent ? "cotangent" : "uniform",
      authored ? "authored" : "recomputed", clip_name ? ", clip " : "", clip_name ? clip_name : "", s.frames);
  std::printf("  clip + joints -> handle transforms   %8.4f ms\n", fk);
  std::printf("  lrc one-shot (Blend::rotation)       %8.4f ms (including the joints)\n", lrc_ms);
  if (twist_ms >= 0)
    std::printf("  lrc + twist stage (one-shot)         %8.4f ms (including the joints)\n", twist_ms);
  else
    std::printf("  lrc + twist stage                    (the asset has no twist fields)\n");
  std::printf("  lrc + %2u refinement iterations       %8.4f ms\n", s.iterations, refined_ms);
  std::printf("  linear blend skinning (runtime)      %8.4f ms (including clip and FK)\n", lbs_ms);
  std::printf("  dual quaternion skinning (runtime)   %8.4f ms (including clip and FK)\n", dqs_ms);
  std::free(workspace);
  std::free(skin);
  lrc::destroy_asset(asset);
  if (!ok) std::fprintf(stderr, "%s: a call failed\n", name);
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  lrc::tools::SplitFlagValues split(argc, argv);  // --flag=value as --flag value
  argc = split.argc(), argv = split.argv();
  const std::string meshes = lrc::bench::take_meshes_dir(argc, argv);
  Settings s;
  std::vector<std::string> paths;
  std::string clip;
  bool creature = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--frames") && i + 1 < argc)
      s.frames = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--iterations") && i + 1 < argc)
      s.iterations = uint32_t(std::max(0, std::atoi(argv[++i])));
    else if (!std::strcmp(argv[i], "--core-weight") && i + 1 < argc)
      s.rig.core_weight = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--weights") && i + 1 < argc && !std::strcmp(argv[i + 1], "cotangent"))
      ++i, s.weights = lrc::offline::LaplacianWeights::cotangent;
    else if (!std::strcmp(argv[i], "--weights") && i + 1 < argc && !std::strcmp(argv[i + 1], "uniform"))
      ++i;
    else if (!std::strcmp(argv[i], "--clip") && i + 1 < argc)
      clip = argv[++i];
    else if (!std::strcmp(argv[i], "--creature"))
      creature = true;
    else if (!std::strcmp(argv[i], "--normals") && i + 1 < argc &&
             (!std::strcmp(argv[i + 1], "authored") || !std::strcmp(argv[i + 1], "recomputed")))
      s.recomputed_normals = !std::strcmp(argv[++i], "recomputed");
    else if (argv[i][0] != '-')
      paths.push_back(argv[i]);
    else {
      std::fprintf(stderr,
                   "usage: lrc-bench-skin [CHAR.glb...] [--clip NAME] [--frames N] [--iterations K] "
                   "[--core-weight W]\n"
                   "                      [--weights uniform|cotangent] [--normals authored|recomputed] "
                   "[--meshes DIR] [--creature]\n");
      return 2;
    }
  }
  bool ok = true;
  if (!paths.empty()) {  // the characters named, each from its own file
    for (const std::string& path : paths) {
      lrc::offline::ImportedMesh m;
      try {
        m = lrc::offline::import_mesh_file(path);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "lrc-bench-skin: %s\n", e.what());
        return 1;
      }
      if (m.rig.empty()) {
        std::fprintf(stderr, "lrc-bench-skin: %s has no skin (a skinned glTF mesh is needed)\n",
                     path.c_str());
        return 1;
      }
      const lrc::offline::Topology topo = lrc::offline::build_topology(m.mesh);
      const lrc::offline::RoiSpec roi = lrc::offline::rig_from_skin(m.mesh, topo, m.rig, s.rig);
      ok &= run_case(path.c_str(), m.mesh, m.render, m.attributes, {roi}, m.rig, clip.c_str(), s);
    }
    return ok ? 0 : 1;
  }
  if (!clip.empty()) return std::fprintf(stderr, "lrc-bench-skin: --clip needs a CHAR.glb\n"), 2;
  if (creature) {
    const lrc::offline::SkinnedSample c = lrc::offline::make_skinned_creature();
    return run_case("procedural creature", c.mesh, {}, {}, c.rois, c.rig, nullptr, s) ? 0 : 1;
  }
  const lrc::offline::SkinnedSample arm = lrc::offline::make_skinned_arm();
  ok &= run_case("skinned arm", arm.mesh, {}, {}, arm.rois, arm.rig, nullptr, s);
  const struct {
    const char* file;
    const char* clip;
  } characters[] = {{"fox.glb", "Walk"}, {"cesium-man.glb", "animation0"}};
  for (const auto& c : characters) {
    const std::string path = meshes + "/" + c.file;
    if (!std::ifstream(path)) {
      std::printf("(%s skipped: %s is absent)\n", c.file, path.c_str());
      continue;
    }
    const lrc::offline::ImportedMesh m = lrc::offline::import_mesh_file(path);
    const lrc::offline::Topology topo = lrc::offline::build_topology(m.mesh);
    const lrc::offline::RoiSpec roi = lrc::offline::rig_from_skin(m.mesh, topo, m.rig, s.rig);
    ok &= run_case(c.file, m.mesh, m.render, m.attributes, {roi}, m.rig, c.clip, s);
  }
  return ok ? 0 : 1;
}

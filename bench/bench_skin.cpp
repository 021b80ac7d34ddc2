// lrc-bench-skin: per-frame cost, one thread, of posing a skinned asset by joints
// with lrc (forward kinematics + handle transforms from joints + PoseJob with
// Blend::rotation, with and without refinement) beside the runtime's linear blend
// skinning of the same frames, in the same run, on the procedural skinned arm
// (offline/procedural.hpp make_skinned_arm). Each frame is a different pose (an
// elbow bend and a forearm twist sweeping through 0..270 degrees).
// Usage: lrc-bench-skin [--frames N]
#include "lrc/lrc.hpp"
#include "lrc/offline/bake.hpp"
#include "lrc/offline/procedural.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

double median_ms(int runs, const std::function<void(int)>& body) {
  std::vector<double> t;
  body(0);  // warm caches
  for (int r = 0; r < runs; ++r) {
    const auto t0 = Clock::now();
    body(r);
    t.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

void set_rotation(lrc::JointLocal& l, const lrc::JointLocal& rest, double ax, double ay, double az, double degrees) {
  const double n = std::sqrt(ax * ax + ay * ay + az * az), h = degrees * 3.14159265358979323846 / 360.0;
  const double r[4] = {ax / n * std::sin(h), ay / n * std::sin(h), az / n * std::sin(h), std::cos(h)};
  const double a[4] = {rest.rotation[0], rest.rotation[1], rest.rotation[2], rest.rotation[3]};
  l.rotation[0] = float(a[3] * r[0] + a[0] * r[3] + a[1] * r[2] - a[2] * r[1]);
  l.rotation[1] = float(a[3] * r[1] - a[0] * r[2] + a[1] * r[3] + a[2] * r[0]);
  l.rotation[2] = float(a[3] * r[2] + a[0] * r[1] - a[1] * r[0] + a[2] * r[3]);
  l.rotation[3] = float(a[3] * r[3] - a[0] * r[0] - a[1] * r[1] - a[2] * r[2]);
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 2000;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--frames") && i + 1 < argc) frames = std::max(1, std::atoi(argv[++i]));
    else {
      std::fprintf(stderr, "usage: lrc-bench-skin [--frames N]\n");
      return 2;
    }
  }
  const lrc::offline::SkinnedSample arm = lrc::offline::make_skinned_arm();
  lrc::offline::BakeOptions options;
  options.rig = &arm.rig;
  const std::vector<uint8_t> bytes = lrc::offline::bake_asset(arm.mesh, {}, lrc::offline::build_topology(arm.mesh), arm.rois, options).bytes;
  lrc::Asset* asset = nullptr;
  if (lrc::load_asset(bytes.data(), bytes.size(), &asset) != lrc::Status::ok) return std::fprintf(stderr, "load failed\n"), 1;
  const uint32_t joints = lrc::asset_joint_count(asset), render = lrc::asset_render_vertex_count(asset);
  std::vector<lrc::JointLocal> rest(joints), locals(joints);
  lrc::joint_rest_locals(asset, rest.data(), joints);
  std::vector<float> worlds(16 * size_t(joints)), vectors(3 * size_t(joints));
  std::vector<lrc::HandleTransform> handles(lrc::asset_handle_count(asset));
  std::vector<float> positions(3 * size_t(render)), normals(3 * size_t(render));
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
  job.output = {positions.data(), 12, normals.data(), 12, render};
  const int32_t elbow = lrc::find_joint(asset, "elbow");
  auto pose_joints = [&](int frame) {
    locals = rest;
    const double t = double(frame % 100) / 99.0;
    set_rotation(locals[size_t(elbow)], rest[size_t(elbow)], 1, 0, 3 * t, 270 * t);  // bend + twist
    lrc::handle_transforms_from_joints(asset, locals.data(), joints, worlds.data(), vectors.data(), handles.data(), handles.size());
  };
  bool ok = true;
  const double fk = median_ms(frames, [&](int f) { pose_joints(f); });
  const double lrc_ms = median_ms(frames, [&](int f) { pose_joints(f), ok &= job.run() == lrc::Status::ok; });
  job.iterations = lrc::kRecommendedIterations;
  const double refined_ms = median_ms(frames / 4 + 1, [&](int f) { pose_joints(f), ok &= job.run() == lrc::Status::ok; });
  const double lbs_ms = median_ms(frames, [&](int f) {
    pose_joints(f);
    ok &= lrc::skin_linear_blend(asset, worlds.data(), joints, skin, ss, job.output) == lrc::Status::ok;
  });
  std::printf("skinned arm: %u vertices, %u joints, %zu handles; per-frame median, one thread:\n", lrc::asset_vertex_count(asset),
              joints, handles.size());
  std::printf("  joints -> handle transforms          %8.4f ms\n", fk);
  std::printf("  lrc (Blend::rotation)                %8.4f ms (including the joints)\n", lrc_ms);
  std::printf("  lrc + %u refinement iterations        %8.4f ms\n", lrc::kRecommendedIterations, refined_ms);
  std::printf("  linear blend skinning (runtime)      %8.4f ms (including the joints)\n", lbs_ms);
  std::free(workspace);
  std::free(skin);
  lrc::destroy_asset(asset);
  return ok ? 0 : 1;
}

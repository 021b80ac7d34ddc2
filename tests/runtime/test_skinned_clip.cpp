// fox.glb's Walk clip, frame by frame, through the path an engine takes: the clip
// baked into the asset (ANIM), sampled by the runtime (lrc/animation.hpp), joints to
// handle transforms (handle_transforms_from_joints), one PoseJob. Its truth is the
// offline path, written separately: the importer's own clip, the offline sampler and
// forward kinematics (lrc/offline/animation.hpp). Every handle vertex must sit where
// its joint's rigid motion W_j(t) W_j_rest^-1 carries its rest position.
#include "lrc/animation.hpp"
#include "lrc/lrc.hpp"
#include "lrc/offline/animation.hpp"
#include "lrc/offline/bake.hpp"
#include "lrc/offline/import.hpp"
#include "lrc/offline/rig.hpp"
#include "lrc/offline/topology.hpp"
#include "support/test_support.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

using namespace lrc;

TEST_CASE(
    "skinned clip: every frame of fox.glb's Walk puts the handle vertices on their joints (runtime vs "
    "offline sampler)") {
  const std::string path = test::shared_mesh("fox.glb");
  if (path.empty()) return;  // skipped, with a message
  const offline::ImportedMesh imported = offline::import_mesh_file(path);
  REQUIRE(!imported.rig.empty());
  const offline::Topology topo = offline::build_topology(imported.mesh);
  const offline::RoiSpec roi = offline::rig_from_skin(imported.mesh, topo, imported.rig);
  offline::BakeOptions options;
  options.rig = &imported.rig;
  const std::vector<uint8_t> bytes =
      offline::bake_asset(imported.mesh, imported.render, imported.attributes, topo, {roi}, options).bytes;
  Asset* asset = nullptr;
  REQUIRE(load_asset(bytes.data(), bytes.size(), &asset) == Status::ok);

  const offline::Skeleton& skeleton = imported.rig.skeleton;
  const auto clip = std::find_if(imported.rig.animations.begin(), imported.rig.animations.end(),
                                 [](const offline::Animation& a) { return a.name == "Walk"; });
  REQUIRE(clip != imported.rig.animations.end());
  const int32_t runtime_clip = find_animation(asset, "Walk");
  REQUIRE(runtime_clip >= 0);
  const size_t nj = asset_joint_count(asset);
  REQUIRE(nj == skeleton.joints.size());

  // Every key time of the clip, the midpoints between them, and times beyond both ends.
  std::vector<double> times = {-0.1, clip->duration + 0.1};
  for (const offline::AnimationChannel& c : clip->channels)
    times.insert(times.end(), c.times.begin(), c.times.end());
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  for (size_t k = times.size() - 1; k-- > 0;) times.push_back(0.5 * (times[k] + times[k + 1]));
  REQUIRE(times.size() > 20);

  const double diag = offline::bounding_box_diagonal(imported.mesh.positions);
  const std::vector<Eigen::Matrix4d> rest_world = skeleton.rest_world();
  const uint32_t nv = asset_vertex_count(asset), nr = asset_render_vertex_count(asset);
  std::vector<JointLocal> locals(nj);
  std::vector<float> worlds(16 * nj), rotation_vectors(3 * nj), positions(3 * size_t(nr));
  std::vector<HandleTransform> handles(asset_handle_count(asset));
  std::vector<uint8_t> workspace_bytes(pose_workspace_size(asset) + kWorkspaceAlignment);
  void* workspace =
      workspace_bytes.data() +
      (kWorkspaceAlignment - reinterpret_cast<uintptr_t>(workspace_bytes.data()) % kWorkspaceAlignment);
  double worst = 0;
  size_t checked_handles = 0;
  for (double t : times) {
    CAPTURE(t);
    REQUIRE(joint_rest_locals(asset, locals.data(), nj) == Status::ok);
    REQUIRE(sample_animation(asset, uint32_t(runtime_clip), float(t), locals.data(), nj) == Status::ok);
    REQUIRE(handle_transforms_from_joints(asset, locals.data(), nj, worlds.data(), rotation_vectors.data(),
                                          handles.data(), handles.size()) == Status::ok);
    PoseJob job;
    job.asset = asset;
    job.handles = handles.data();
    job.handle_count = handles.size();
    job.blend = Blend::rotation;
    job.workspace = workspace;
    job.workspace_size = pose_workspace_size(asset);
    job.output.positions = positions.data();
    job.output.vertex_count = nr;
    REQUIRE(job.run() == Status::ok);
    std::vector<Eigen::Vector3d> posed(nv);
    for (uint32_t r = 0; r < nr; ++r)
      posed[asset_render_to_vertex(asset)[r]] =
          Eigen::Vector3d(positions[3 * r], positions[3 * r + 1], positions[3 * r + 2]);

    const std::vector<Eigen::Matrix4d> world =
        offline::joint_world_matrices(skeleton, offline::sample_animation(skeleton, *clip, t));
    for (size_t j = 0; j < nj; ++j) {
      JointInfo info;
      REQUIRE(asset_joint_info(asset, uint32_t(j), &info) == Status::ok);
      REQUIRE(std::string(info.name) == skeleton.joints[j].name);
      if (info.handle < 0) continue;
      HandleInfo h;
      REQUIRE(asset_handle_info(asset, uint32_t(info.handle), &h) == Status::ok);
      const Eigen::Matrix4d motion = world[j] * rest_world[j].inverse();
      for (uint32_t k = 0; k < h.vertex_count; ++k) {
        const uint32_t v = h.vertices[k];
        const Eigen::Vector3d expected = (motion * imported.mesh.positions[v].homogeneous()).head<3>();
        worst = std::max(worst, (posed[v] - expected).norm() / diag);
      }
      ++checked_handles;
    }
  }
  MESSAGE("fox Walk: " << times.size() << " times, " << checked_handles / times.size()
                       << " handles each, worst handle-vertex error " << worst << " of the bbox diagonal");
  CHECK(checked_handles >= 10 * times.size());
  CHECK(worst <= 1e-5);
  destroy_asset(asset);
}

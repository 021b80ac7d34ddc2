// The skeleton helpers allocate nothing (lrc.hpp: forward kinematics, handle
// transforms from joints or worlds, linear blend skinning, clip sampling).
#include "skinned_arm.hpp"

#include "lrc/animation.hpp"
#include "support/counting_allocator.hpp"

#include <doctest/doctest.h>

using namespace lrc;
using namespace lrc::test;

TEST_CASE("skeleton: the per-frame skeleton helpers make no allocation") {
  const Asset* a = arm().asset.get();
  SkeletonPose p(a);
  p.rotate("wrist", 0, 0, 1, 200);
  const size_t ws = skin_workspace_size(a);
  void* w = std::aligned_alloc(kWorkspaceAlignment, ws);
  std::vector<float> out(3 * size_t(asset_render_vertex_count(a))), normals(out.size());
  VertexOutput o;
  o.positions = out.data();
  o.normals = normals.data();
  o.vertex_count = asset_render_vertex_count(a);
  AllocationCounts counts;
  Status s[7];
  {
    CountingScope scope;  // no doctest macro inside: only the helpers are counted
    s[0] = sample_animation(a, 0, 1.3f, p.locals.data(), p.locals.size());
    s[1] = joint_world_matrices(a, p.locals.data(), p.locals.size(), p.worlds.data());
    s[2] = handle_transforms_from_joints(a, p.locals.data(), p.locals.size(), p.worlds.data(),
                                         p.rotation_vectors.data(), p.handles.data(), p.handles.size());
    s[3] = handle_transforms_from_joint_worlds(a, p.worlds.data(), p.locals.size(), p.handles.data(),
                                               p.handles.size());
    s[4] = skin_linear_blend(a, p.worlds.data(), p.locals.size(), w, ws, o);
    s[5] = skin_dual_quaternion(a, p.worlds.data(), p.locals.size(), w, ws, o);
    s[6] = handle_transforms_from_joints(a, p.locals.data(), p.locals.size(), p.worlds.data(),
                                         p.rotation_vectors.data(), p.handles.data(), p.handles.size(),
                                         p.unwrap.data());
    counts = scope.counts();
  }
  std::free(w);
  for (Status st : s) CHECK(st == Status::ok);
  CHECK(counts.allocations == 0);
}

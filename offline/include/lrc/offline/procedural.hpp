// Procedural meshes for tests, benchmarks and samples: closed, consistently
// CCW-outward (or open with a consistent orientation), made by our own code.
#pragma once

#include "lrc/offline/mesh.hpp"
#include "lrc/offline/roi_spec.hpp"
#include "lrc/offline/skin.hpp"

#include <vector>

namespace lrc::offline {

// Latitude-longitude sphere of radius r: two poles of valence `segments`.
Mesh make_uv_sphere(int stacks, int segments, double radius = 1.0);
// Open height-field grid over [0,1]^2 with a smooth bump: one boundary loop.
Mesh make_grid(int nx, int ny);
// Open disk: one centre vertex of valence `valence` and two rings around it.
Mesh make_fan(int valence);
// Closed capped tube along +z from z = 0 to `length`, `segments` around, `rings`
// cross-sections (including both ends), each cap a fan to a centre vertex.
Mesh make_bar(int segments, int rings, double radius, double length);

// A skinned sample: a capped tube "arm" along +z (radius 0.15, length 4.2, a ring
// every 0.01 along the bone, 24 around: a blend zone must span many edge rings for
// the uniform Laplacian to twist it without shrinking, docs/runtime.md), lifted
// by the skeleton's above_roots (a fixed translation by (0, 1, 0)), with three
// joints: shoulder (root, at the origin of the arm), elbow (1.6 along the bone, rest
// rotation 90 degrees about the bone, so its local x is the world y), wrist (1.4
// further, rest rotation -90 degrees about the bone). Smooth weights: smoothstep
// blend zones of half width kArmElbowZone (narrow: the elbow bends) and
// kArmWristZone (wide: a wrist twist spreads along the forearm) about the elbow and
// wrist. The ROI "arm" covers the whole mesh; its handles are the joints' rigid
// cores (weight >= kArmCoreWeight), named by joint, pivoted at the joint. The mesh
// is the skinned rest pose in world space; bind pose = rest pose. Clips: "twist"
// (the wrist to 135 and 270 degrees about the forearm's bone, LINEAR) and "wave" (the
// shoulder swings 40 degrees about x and back, CUBICSPLINE; the wrist steps out, STEP).
struct SkinnedSample {
  Mesh mesh;
  Rig rig;
  std::vector<RoiSpec> rois;
};
constexpr double kArmRadius = 0.15, kArmElbow = 1.6, kArmWrist = 3.0, kArmLength = 4.2, kArmRingStep = 0.01;
constexpr double kArmElbowZone = 0.2, kArmWristZone = 0.6, kArmCoreWeight = 0.95;
SkinnedSample make_skinned_arm();

}  // namespace lrc::offline

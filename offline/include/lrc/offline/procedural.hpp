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

// A skinned many-limbed creature at a game character's density, for the skinning
// benchmark (lrc-bench-skin --creature): 16,018 vertices, 66 joints. A body tube
// along +x (radius 0.5, length 6, 24 around, 112 rings) on a chain of 10 joints
// (spine0..spine7, neck, head) and eight legs (two rows of four, "leg0L".."leg3R",
// each a tube of radius 0.12 and length 3.5, 16 around, 104 rings, pointing out
// and down) on chains of 7 joints ("leg0L_0".."leg0L_6"), each leg's first joint
// parented to the spine joint above it. The legs are closed tubes of their own whose
// roots sit inside the body (not stitched to it), as separate parts often are. Rest
// rotations are the identity, bind pose = rest pose. Smooth weights over 2-4
// joints per vertex, falling off along each chain: the body's wide (no vertex
// reaches 0.9, so its joints get peak handles, as on artists' spines), the legs'
// narrower (cores of >= 0.9 mid-bone), a leg's root shared with its spine joint. The
// ROI is the one lrc-bake --rig skin makes (rig_from_skin with default options).
SkinnedSample make_skinned_creature();

}  // namespace lrc::offline

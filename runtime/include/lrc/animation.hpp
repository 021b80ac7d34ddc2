// lrc runtime: the animation clips a skinned bake keeps (the optional ANIM section,
// docs/format.md "Animations"), sampled into joint local transforms for the
// skeleton helpers of lrc.hpp (handle_transforms_from_joints, skin_linear_blend).
// Allocation-free, no exceptions; on an error nothing is written.
#pragma once

#include "lrc/lrc.hpp"

namespace lrc {

struct AnimationInfo {
  const char* name;        // NUL-terminated, lives as long as the asset
  float duration;          // seconds: the largest key time
  uint32_t channel_count;  // joint translation/rotation/scale channels
};

// Clip count (0 without clips or for a null asset).
uint32_t asset_animation_count(const Asset* asset);
Status asset_animation_info(const Asset* asset, uint32_t clip, AnimationInfo* out);
// Clip index by name, or -1 when absent.
int32_t find_animation(const Asset* asset, const char* name);

// Writes the clip's channels at `time` seconds into `locals` (asset_joint_count()
// entries): each animated joint's translation, rotation or scale is replaced, the
// rest is left as the caller set it (start from joint_rest_locals() for the clip
// as authored). Times before the first key or after the last hold the end keys
// (no looping: pass fmod(time, duration) to loop). Interpolation as glTF: LINEAR
// (lerp; rotations slerp along the shorter arc, keeping the first key's sign),
// STEP (the key at or before the time) and CUBICSPLINE (Hermite with the stored
// tangents scaled by the key interval; rotations normalized). Status::invalid_argument
// for a bad clip index, count or null pointer; Status::bad_transform for a
// non-finite time.
Status sample_animation(const Asset* asset, uint32_t clip, float time, JointLocal* locals,
                        size_t joint_count);

}  // namespace lrc

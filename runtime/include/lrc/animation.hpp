// lrc runtime: the animation clips a skinned bake keeps (the optional ANIM section,
// docs/format.md "Animations"), sampled into joint local transforms for the
// skeleton helpers of lrc.hpp (handle_transforms_from_joints, skin_linear_blend).
// load_asset() checks the section with the skeleton's (a bad ANIM section fails the
// load with Status::bad_skeleton, as a bad SKEL or SKIN does). Every call here is
// allocation-free, throws nothing, reads the asset only (any threads at once) and
// writes nothing on an error.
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
// Fills *out for clip `clip` < asset_animation_count(). Returns ok, or
// invalid_argument (out untouched) for a null asset or `out`, or `clip` out of range.
Status asset_animation_info(const Asset* asset, uint32_t clip, AnimationInfo* out);
// Clip index by (exact) name, or -1 when absent or for a null asset or name.
int32_t find_animation(const Asset* asset, const char* name);

// Writes the clip's channels at `time` seconds into `locals` (asset_joint_count()
// entries): each animated joint's translation, rotation or scale is replaced, the
// rest is left as the caller set it (start from joint_rest_locals() for the clip
// as authored). Times before the first key or after the last hold the end keys
// (no looping: pass fmod(time, duration) to loop). Interpolation as glTF: LINEAR
// (lerp; rotations slerp along the shorter arc, keeping the first key's sign),
// STEP (the key at or before the time) and CUBICSPLINE (Hermite with the stored
// tangents scaled by the key interval; rotations normalized). Returns ok;
// invalid_argument for a null asset or `locals`, `clip` out of range or
// `joint_count` other than asset_joint_count(); bad_transform for a non-finite
// time.
Status sample_animation(const Asset* asset, uint32_t clip, float time, JointLocal* locals,
                        size_t joint_count);

}  // namespace lrc

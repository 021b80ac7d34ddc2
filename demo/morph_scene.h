// The "morph" scene: shape interpolation played back, no lrc asset involved.
//
// lrc-morph (offline) writes the in-betweens of a pose pair as OBJ files at build
// time (demo/CMakeLists.txt): samples/morph/rotation_NNN.obj (rotation-aware,
// paper Sec. 4.1) and samples/morph/linear_NNN.obj (linear interpolation of the
// positions, for comparison). The demo reads them with a tiny OBJ reader, computes
// area-weighted normals per in-between once at load, and plays t 0 -> 1 -> 0 as a
// ping-pong loop, the rotation-aware sequence and the linear one side by side.
#pragma once

#include <glm/glm.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "../shaders/shared_layout.h"

// A triangle mesh from an OBJ file with `v x y z` and `f a b c` lines only (plus
// comments and blank lines). Anything else, a non-finite coordinate, an index out of
// range, a polygon or an `a/b/c` index is an error naming file and line.
bool read_obj_triangles(const std::string& path, std::vector<glm::vec3>& positions,
                        std::vector<uint32_t>& indices, std::string& error);

struct MorphClip {
  uint32_t copy_vertex_count = 0;  // vertices of one copy
  int copies = 0;                  // 1: rotation-aware only, 2: rotation-aware + linear
  std::vector<uint32_t> indices;  // copy c uses vertices [c * copy_vertex_count, (c + 1) * copy_vertex_count)
  std::vector<std::vector<gpu::DrawVertex>>
      frames;  // per in-between: positions (copies side by side) + normals
  glm::vec3 lo = glm::vec3(0), hi = glm::vec3(0);  // bounds over all frames and copies
  float period = 3.0f;                             // seconds for t = 0 -> 1 (the loop is twice as long)
  float t = 0.0f;                                  // this frame's morph parameter, set by morph_clip_animate
};

// Loads DIR/rotation_000.obj, rotation_001.obj, ... (at least 2) and, when present,
// the same number of DIR/linear_NNN.obj; every file must have the connectivity of
// rotation_000.obj. The linear copy is placed to the right (+x) of the rotation one.
bool load_morph_clip(MorphClip& clip, const std::string& dir, std::string& error);
// Time `seconds` -> t: ping-pong 0 -> 1 -> 0, eased at both ends (t(0) = 0).
void morph_clip_animate(MorphClip& clip, float seconds);
// Writes this frame's vertices (blend of the two in-betweens around t) into `out`.
bool morph_clip_pose(const MorphClip& clip, gpu::DrawVertex* out, size_t capacity);

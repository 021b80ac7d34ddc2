// GPU interface shared by C++ (demo/) and GLSL (shaders/*.glsl): the one place the
// push-constant block and the vertex layout are written. C++ sees glm types and
// static_asserts that pin the sizes/offsets std430/push-constant rules give GLSL.
#ifndef LRC_SHARED_LAYOUT_H
#define LRC_SHARED_LAYOUT_H

#ifdef __cplusplus
#include <cstddef>
#include <glm/glm.hpp>
namespace gpu {
using mat4 = glm::mat4;
using vec4 = glm::vec4;
#endif

// Vertex attribute locations. Binding 0: posed vertices written each frame by
// lrc::PoseJob (position xyz, normal xyz, interleaved). Binding 1: static surface
// attributes per vertex: a vec4, x = accent mix (1 on handle vertices), y = 1 on the
// ground, z = ground contact shadow, w = ground edge fade into the background; and
// a vec4 of texturing, xy = the asset's UV (set 0 or the material's set, as the
// file stores it: v down), z = 1 where the base-colour texture applies, w = 1 on
// a label (drawn flat, unlit).
#define LRC_LOCATION_POSITION 0
#define LRC_LOCATION_NORMAL 1
#define LRC_LOCATION_SURFACE 2
#define LRC_LOCATION_UV 3
// Descriptor set 0, binding 0: the character's base-colour texture (sRGB; a 1x1
// white texel when it has none).
#define LRC_BINDING_BASE_COLOR 0

// Background (clear) colour, linear; the ground fades into it.
#define LRC_BACKGROUND_R 0.184
#define LRC_BACKGROUND_G 0.195
#define LRC_BACKGROUND_B 0.223

// Push constants, 128 bytes (the minimum every device supports).
struct MeshConstants {
  mat4 view_projection;  // world -> clip (Vulkan clip space: y down, z in [0, 1])
  vec4 camera_position;  // xyz world position of the eye
  vec4 base_color;       // rgb linear albedo of the character (multiplies its texture); a unused
  vec4 accent_color;     // rgb linear albedo of handle vertices (tint = 1); a = wireframe darkening
  vec4 light_direction;  // xyz unit vector toward the key light; w = ambient strength
};

#ifdef __cplusplus
// One render vertex as PoseJob writes it (position_stride = normal_stride = 24).
struct DrawVertex {
  float position[3];
  float normal[3];
};
struct SurfaceVertex {
  float accent, ground, shadow, fade;
  float u = 0.0f, v = 0.0f, textured = 0.0f, label = 0.0f;
};
static_assert(sizeof(MeshConstants) == 128, "push constants must match GLSL");
static_assert(offsetof(MeshConstants, camera_position) == 64, "GLSL offset");
static_assert(offsetof(MeshConstants, base_color) == 80, "GLSL offset");
static_assert(offsetof(MeshConstants, accent_color) == 96, "GLSL offset");
static_assert(offsetof(MeshConstants, light_direction) == 112, "GLSL offset");
static_assert(sizeof(DrawVertex) == 24 && offsetof(DrawVertex, normal) == 12, "vertex layout");
static_assert(sizeof(SurfaceVertex) == 32 && offsetof(SurfaceVertex, u) == 16,
              "surface attributes are two vec4s");
}  // namespace gpu
#endif

#endif  // LRC_SHARED_LAYOUT_H

#version 450
#extension GL_GOOGLE_include_directive : require
#include "shared_layout.h"

layout(push_constant) uniform Push { MeshConstants pc; };

layout(location = 0) in vec3 in_world;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec4 in_surface;
layout(location = 3) in vec4 in_uv;
layout(set = 0, binding = LRC_BINDING_BASE_COLOR) uniform sampler2D base_color_texture;

layout(location = 0) out vec4 out_color;

// Key + fill + hemispheric ambient, Blinn-Phong highlight and a soft rim, in linear
// space; the sRGB render target does the encoding.
void main() {
  vec3 n = normalize(in_normal);
  vec3 v = normalize(pc.camera_position.xyz - in_world);
  if (dot(n, v) < 0.0) n = -n;  // wireframe / silhouettes: light the visible side
  vec3 l = normalize(pc.light_direction.xyz);
  vec3 background = vec3(LRC_BACKGROUND_R, LRC_BACKGROUND_G, LRC_BACKGROUND_B);
  if (in_surface.y > 0.5) {  // ground: soft-lit floor, contact shadow, fades into the background
    float lit = 0.55 + 0.45 * max(dot(vec3(0.0, 1.0, 0.0), l), 0.0);
    vec3 floor_color = vec3(0.28, 0.285, 0.30) * lit * (1.0 - 0.6 * clamp(in_surface.z, 0.0, 1.0));
    out_color = vec4(mix(floor_color, background, clamp(in_surface.w, 0.0, 1.0)), 1.0);
    return;
  }
  if (in_uv.w > 0.5) {  // a label: flat light grey, legible on any character and the background
    out_color = vec4(vec3(0.75) * (1.0 - pc.accent_color.a), 1.0);
    return;
  }
  // Textured (the glTF's baseColorTexture times baseColorFactor, sRGB decoded by the
  // sampler), or the scene's colours with the handle tint.
  vec3 albedo = in_uv.z > 0.5 ? texture(base_color_texture, in_uv.xy).rgb * pc.base_color.rgb
                              : mix(pc.base_color.rgb, pc.accent_color.rgb, clamp(in_surface.x, 0.0, 1.0));

  float key = max(dot(n, l), 0.0);
  vec3 fill_dir = normalize(vec3(-l.x, 0.35, -l.z));
  float fill = max(dot(n, fill_dir), 0.0) * 0.3;
  float hemi = 0.5 + 0.5 * n.y;
  vec3 ambient = mix(vec3(0.20, 0.18, 0.16), vec3(0.45, 0.50, 0.58), hemi) * pc.light_direction.w;
  vec3 h = normalize(l + v);
  float spec = pow(max(dot(n, h), 0.0), 48.0) * 0.25 * key;
  float rim = pow(1.0 - max(dot(n, v), 0.0), 3.0) * 0.25;

  vec3 color = albedo * (vec3(1.0, 0.96, 0.9) * key + vec3(0.7, 0.8, 1.0) * fill + ambient) + vec3(spec) + vec3(rim) * 0.6;
  color *= (1.0 - pc.accent_color.a);
  out_color = vec4(color, 1.0);
}

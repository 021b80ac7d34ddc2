#version 450
#extension GL_GOOGLE_include_directive : require
#include "shared_layout.h"

layout(push_constant) uniform Push { MeshConstants pc; };

layout(location = LRC_LOCATION_POSITION) in vec3 in_position;
layout(location = LRC_LOCATION_NORMAL) in vec3 in_normal;
layout(location = LRC_LOCATION_SURFACE) in vec4 in_surface;
layout(location = LRC_LOCATION_UV) in vec4 in_uv;

layout(location = 0) out vec3 out_world;
layout(location = 1) out vec3 out_normal;
layout(location = 2) out vec4 out_surface;
layout(location = 3) out vec4 out_uv;

void main() {
  out_world = in_position;
  out_normal = in_normal;
  out_surface = in_surface;
  out_uv = in_uv;
  gl_Position = pc.view_projection * vec4(in_position, 1.0);
}

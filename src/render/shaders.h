// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// GLSL 4.50 sources of the one program every pass uses, so that depth values are bit-identical
// between the label render and the visibility queries (`invariant gl_Position`).

namespace wsm::render::shaders {

inline constexpr const char* kVertex = R"(#version 450 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 color;
layout(location = 2) in vec2 uv;
layout(location = 3) in vec3 normal;
uniform mat4 camera_from_object;
uniform mat4 clip_from_camera;
out vec3 v_color;
out vec2 v_uv;
out vec3 v_normal;
out vec3 v_position;
invariant gl_Position;
void main() {
  vec4 p = camera_from_object * vec4(position, 1.0);
  v_position = p.xyz;
  v_normal = mat3(camera_from_object) * normal;
  v_color = color;
  v_uv = uv;
  gl_Position = clip_from_camera * p;
}
)";

inline constexpr const char* kFragment = R"(#version 450 core
in vec3 v_color;
in vec2 v_uv;
in vec3 v_normal;
in vec3 v_position;
uniform bool has_texture;
uniform bool shading;
uniform bool orthographic;
uniform sampler2D albedo;
uniform uint label;
// Depth groups (Renderer::render_depth_groups): per channel 0 (not this group), +1 (nearest:
// the depth) or -1 (farthest: the negated depth), blended with MIN.
uniform vec4 channel_sign;
layout(location = 0) out vec4 out_color;
layout(location = 1) out float out_depth;
layout(location = 2) out uint out_label;
layout(location = 3) out vec4 out_channels;
float channel(float sign_, float z) { return sign_ == 0.0 ? uintBitsToFloat(0x7f800000u) : sign_ * z; }
void main() {
  // Texture rows are uploaded top row first while uv has v up (OBJ/glTF): flip v.
  vec3 c = has_texture ? texture(albedo, vec2(v_uv.x, 1.0 - v_uv.y)).rgb : v_color;
  if (shading) {
    vec3 to_camera = orthographic ? vec3(0.0, 0.0, -1.0) : normalize(-v_position);
    float lambert = length(v_normal) > 0.0 ? abs(dot(normalize(v_normal), to_camera)) : 1.0;
    c *= 0.25 + 0.75 * lambert;
  }
  out_color = vec4(c, 1.0);
  out_depth = v_position.z;  // metric depth along +z, perspective-correct
  out_label = label;
  out_channels = vec4(channel(channel_sign.x, v_position.z), channel(channel_sign.y, v_position.z),
                      channel(channel_sign.z, v_position.z), channel(channel_sign.w, v_position.z));
}
)";

}  // namespace wsm::render::shaders

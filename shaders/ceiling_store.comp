#version 460
#extension GL_GOOGLE_include_directive : require
// Store-only ceiling: what the FK pass writes per character (its skin matrices, one invocation per
// character, joints in order as anim_fk.comp) and nothing else: no loads, no arithmetic beyond the
// pattern row r of joint k of character c = vec4(c, k, r, 1).
#include "shared/render_layout.h"
#include "shared/ceiling_layout.h"

layout(local_size_x = kCeilingWorkgroup) in;
layout(std430, set = 0, binding = kCeilingBindingOutput) writeonly buffer Skins { SkinMatrix skins[]; };
layout(push_constant) uniform Push { CeilingStorePush push; };

void main() {
  const uint c = gl_GlobalInvocationID.x;
  if (c >= push.characters) return;
  for (uint k = 0; k < push.joints; ++k) {
    SkinMatrix m;
    for (uint r = 0; r < 3; ++r) m.rows[r] = vec4(float(c), float(k), float(r), 1.0);
    skins[c * push.joints + k] = m;
  }
}

#version 460
#extension GL_GOOGLE_include_directive : require
// A character lit with its base-colour texture times its vertex colour (see character_shading.glsl).
#define CHARACTER_TEXTURED
#include "character_shading.glsl"

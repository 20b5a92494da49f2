#version 460
#extension GL_GOOGLE_include_directive : require
// A character lit with its vertex colours (see character_shading.glsl).
#include "character_shading.glsl"

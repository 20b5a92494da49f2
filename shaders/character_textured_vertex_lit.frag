#version 460
#extension GL_GOOGLE_include_directive : require
// A small character lit per vertex (character_gpu.vert, kVertexLit), with its base-colour texture.
#define CHARACTER_TEXTURED
#define CHARACTER_VERTEX_LIT
#include "character_shading.glsl"

#version 460
#extension GL_GOOGLE_include_directive : require
// A small character lit per vertex (character_gpu.vert, kVertexLit), with its vertex colours.
#define CHARACTER_VERTEX_LIT
#include "character_shading.glsl"

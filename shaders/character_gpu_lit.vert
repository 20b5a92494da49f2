#version 460
#extension GL_GOOGLE_include_directive : require
#define CHARACTER_VERTEX_LIT
#include "character_gpu.glsl"

#pragma once
// Procedural humanoid: a smooth, skinned body (torso, limbs, head, hands, feet) generated from
// any walking-capable skeleton, so the default character needs no third-party asset.
#include <string>

#include "anim/skeleton.h"
#include "anim/skinned_mesh.h"

namespace crowdsynth {

struct HumanoidMeshParams {
  int ring_segments = 12;    // vertices around each limb ring, 6..64
  float girth_scale = 1.0f;  // multiplies every limb, neck and torso radius, 0.25..4
  glm::vec4 skin_color{0.80f, 0.62f, 0.50f, 1.0f};
  // Light neutral clothing: the renderer multiplies it by per-character tints.
  glm::vec4 shirt_color{0.85f, 0.85f, 0.85f, 1.0f};
  glm::vec4 trouser_color{0.80f, 0.80f, 0.80f, 1.0f};
  glm::vec4 shoe_color{0.07f, 0.05f, 0.04f, 1.0f};
  glm::vec4 hair_color{0.10f, 0.07f, 0.05f, 1.0f};
};

// Builds the mesh in the skeleton's rest pose (metres, Y up). Recognises legs, arms, spine and
// head by joint names (common CMU / 100STYLE / cgspeed / DAZ spellings) with a geometric fallback
// (see humanoid_rig.h); sizes come from an estimated stature, so any length unit works.
//
// Parts, each a closed, outward-facing 2-manifold of its own (they interpenetrate at the joins):
// torso (elliptical tube, wider at hips and chest than at the waist), neck, head (ellipsoid from
// the chin to the crown, hair on the crown and back), two arms (shoulder cap, upper arm, forearm,
// flattened hand with a rounded tip), two legs (hip to ankle) and two shoes (boxy tubes from the
// heel to the toe tip). Sizes and ratios are documented at their constants in humanoid_mesh.cpp.
//
// Triangle count for ring_segments = r (T = 2r torso segments, H = even(4r/3) head segments):
// torso 24T, neck 8r, head 2H(r-3), each arm 28r, each leg 18r, each shoe 16r; for r = 12 that
// is 576 + 96 + 288 + 2*336 + 2*216 + 2*192 = 2448 triangles and 1242 vertices, for every
// skeleton with arms (1776 triangles without arms).
//
// Weights: linear blend along each chain (arc length for limbs, height for the spine) with a
// smoothstep across every joint, at most two influences per vertex; the head is rigid.
// inverse_bind[j] = translate(-rest position of j).
// Throws InputError when the skeleton has no recognisable legs and spine with a head or a limb
// that folds back onto itself (a hand pointing back along the forearm), and
// std::invalid_argument for parameters outside the ranges above or an invalid skeleton.
SkinnedMesh make_humanoid_mesh(const Skeleton& skeleton, const HumanoidMeshParams& params = {});
// The same with `source` (the BVH or model file the skeleton came from) in front of every
// InputError: "<source>: humanoid mesh: ...".
SkinnedMesh make_humanoid_mesh(const Skeleton& skeleton, const std::string& source,
                               const HumanoidMeshParams& params = {});

}  // namespace crowdsynth

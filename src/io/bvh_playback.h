#pragma once
// A BVH clip as looping playback poses (anim/clip_playback.h): the loader's half of clip
// playback, so that anim/ knows nothing of the BVH type.
#include "anim/clip_playback.h"
#include "io/bvh.h"

namespace crowdsynth {

// Converts a BVH clip (needs >= 2 frames; throws InputError naming clip.source otherwise) and
// normalizes it with normalize_clip.
ClipPoses clip_poses_from_bvh(const BvhClip& clip);

}  // namespace crowdsynth

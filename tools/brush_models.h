// The shipped brushes as glTF assets built from code: fish, butterfly, bird; and the dancer body.
#pragma once

#include <string>
#include <vector>

#include "core/io/gltf_asset.h"

namespace mstamp::tools {

/// A skinned fish along +Z (head forward) with a four-joint spine; clips `swim` (tail wave,
/// 1 s loop) and `turn` (1.5 s bend-and-turn, cubic spline). Rest radius 1.
core::GltfAsset make_fish();

/// A butterfly: body along +Z and two wings hinged at it; clips `spawn` (wings unfold while it
/// grows, 1 s), `idle` (slow flutter, 2 s loop) and `takeoff` (fast flapping while rising and
/// leaving, 1 s). Rest radius 1.
core::GltfAsset make_butterfly();

/// A bird: body and two hinged wings; clips `flap` (0.5 s loop, body bob as a cubic spline) and
/// `glide` (2 s loop). Rest radius 1.
core::GltfAsset make_bird();

/// A dancer at life size (1.75 tall, feet at y = 0, facing +Z; not normalised): node-animated
/// capsule parts hips → torso → head, shoulders and arms, hips → legs, and the 4 s looping clip
/// `dance` (hip sway with a bounce and tilt, a ±30° turn, each arm raised in turn). Not a brush:
/// the body that `butterfly_shirt`'s shirt is worn on (its colliders attach to these nodes).
core::GltfAsset make_dancer();

/// The shipped brush files and their builders, in the order make-brushes writes them.
struct ShippedBrush {
    const char* file;
    core::GltfAsset (*make)();
};
const std::vector<ShippedBrush>& shipped_brushes();

}  // namespace mstamp::tools

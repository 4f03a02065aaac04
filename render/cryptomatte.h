// Cryptomatte 1.2 ID layers: MurmurHash3 name hashes, ranked (id, coverage) channel pairs and
// the manifest in the metadata, so a compositor can isolate any stamp or brush.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "render/film.h"
#include "render/image_io.h"

namespace mstamp::render {

/// MurmurHash3_x86_32 of `data`.
uint32_t murmur3_32(std::string_view data, uint32_t seed = 0);

/// The Cryptomatte float id of `name`: its MurmurHash3 (seed 0) with bit 23 flipped when the
/// exponent would be 0 or 255 (no denormals, Inf or NaN), reinterpreted as a float.
float cryptomatte_id(std::string_view name);

/// Appends Cryptomatte layer `layer` ("CryptoStamp") to `image` from `coverage`
/// (kCryptomatteRanks entries per pixel, as in Film): channels LAYER00.R/G/B/A … (id, coverage
/// pairs, two ranks per RGBA), and the metadata cryptomatte/KEY/{name, hash, conversion,
/// manifest}, KEY the first 7 hex digits of the layer name's hash. `name_of` names an id
/// ("stamp 7", "fish"); the manifest maps every name present to its hash in 8 hex digits.
void add_cryptomatte(Image& image, const std::string& layer, const std::vector<IdCoverage>& coverage,
                     const std::function<std::string(int id)>& name_of);

}  // namespace mstamp::render

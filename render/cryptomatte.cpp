// MurmurHash3_x86_32, Cryptomatte ids, channels and manifest.
#include "render/cryptomatte.h"

#include <cstdio>
#include <cstring>
#include <map>

#include "core/error.h"

namespace mstamp::render {

namespace {
inline uint32_t rotl32(uint32_t x, int r) { return (x << r) | (x >> (32 - r)); }

std::string hex(uint32_t v, int digits) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "%08x", v);
    return std::string(buf).substr(0, size_t(digits));
}

// JSON string escaping for the manifest's names.
std::string json_string(const std::string& s) {
    std::string out = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') {
            out += '\\';
            out += c;
        } else if (static_cast<unsigned char>(c) < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", unsigned(static_cast<unsigned char>(c)));
            out += buf;
        } else {
            out += c;
        }
    }
    return out + "\"";
}
}  // namespace

uint32_t murmur3_32(std::string_view data, uint32_t seed) {
    const uint32_t c1 = 0xcc9e2d51u, c2 = 0x1b873593u;
    const size_t n = data.size(), blocks = n / 4;
    const auto* bytes = reinterpret_cast<const unsigned char*>(data.data());
    uint32_t h = seed;
    for (size_t i = 0; i < blocks; ++i) {
        uint32_t k = uint32_t(bytes[4 * i]) | uint32_t(bytes[4 * i + 1]) << 8 | uint32_t(bytes[4 * i + 2]) << 16 |
                     uint32_t(bytes[4 * i + 3]) << 24;
        k *= c1;
        k = rotl32(k, 15);
        k *= c2;
        h ^= k;
        h = rotl32(h, 13);
        h = h * 5 + 0xe6546b64u;
    }
    const unsigned char* tail = bytes + 4 * blocks;
    uint32_t k = 0;
    switch (n & 3) {
        case 3: k ^= uint32_t(tail[2]) << 16; [[fallthrough]];
        case 2: k ^= uint32_t(tail[1]) << 8; [[fallthrough]];
        case 1:
            k ^= uint32_t(tail[0]);
            k *= c1;
            k = rotl32(k, 15);
            k *= c2;
            h ^= k;
    }
    h ^= uint32_t(n);
    h ^= h >> 16;
    h *= 0x85ebca6bu;
    h ^= h >> 13;
    h *= 0xc2b2ae35u;
    h ^= h >> 16;
    return h;
}

namespace {
uint32_t id_bits(std::string_view name) {
    uint32_t h = murmur3_32(name);
    const uint32_t exponent = (h >> 23) & 0xffu;
    if (exponent == 0 || exponent == 255) h ^= 1u << 23;
    return h;
}
}  // namespace

float cryptomatte_id(std::string_view name) {
    const uint32_t h = id_bits(name);
    float f;
    std::memcpy(&f, &h, sizeof f);
    return f;
}

void add_cryptomatte(Image& image, const std::string& layer, const std::vector<IdCoverage>& coverage,
                     const std::function<std::string(int id)>& name_of) {
    const size_t n = size_t(image.width) * size_t(image.height);
    if (coverage.size() != n * kCryptomatteRanks)
        throw Error(layer, "coverage holds " + std::to_string(coverage.size()) + " entries for " + std::to_string(n) +
                               " pixels of " + std::to_string(kCryptomatteRanks) + " ranks (was the film rendered "
                               "with cryptomatte on?)");
    const size_t old_count = image.channels.size();
    const size_t layers = (kCryptomatteRanks + 1) / 2;
    for (size_t l = 0; l < layers; ++l) {
        char suffix[8];
        std::snprintf(suffix, sizeof suffix, "%02zu", l);
        for (const char* c : {".R", ".G", ".B", ".A"}) image.channels.push_back(layer + suffix + c);
    }
    const size_t new_count = image.channels.size();
    std::vector<float> pixels(n * new_count, 0.0f);
    std::map<int, std::string> names;  // id → name, for the manifest (ordered: deterministic)
    std::map<int, float> ids;
    for (size_t i = 0; i < n; ++i) {
        std::memcpy(&pixels[i * new_count], &image.pixels[i * old_count], old_count * sizeof(float));
        for (size_t r = 0; r < kCryptomatteRanks; ++r) {
            const IdCoverage& e = coverage[i * kCryptomatteRanks + r];
            if (e.id < 0 || e.coverage <= 0) continue;
            auto it = ids.find(e.id);
            if (it == ids.end()) {
                const std::string name = name_of(e.id);
                names[e.id] = name;
                it = ids.emplace(e.id, cryptomatte_id(name)).first;
            }
            pixels[i * new_count + old_count + 2 * r] = it->second;
            pixels[i * new_count + old_count + 2 * r + 1] = e.coverage;
        }
    }
    image.pixels = std::move(pixels);
    std::string manifest = "{";
    bool first = true;
    std::map<std::string, uint32_t> by_name;
    for (const auto& [id, name] : names) by_name[name] = id_bits(name);
    for (const auto& [name, bits] : by_name) {
        manifest += (first ? "" : ",") + json_string(name) + ":\"" + hex(bits, 8) + "\"";
        first = false;
    }
    manifest += "}";
    const std::string key = "cryptomatte/" + hex(murmur3_32(layer), 7) + "/";
    image.metadata.emplace_back(key + "name", layer);
    image.metadata.emplace_back(key + "hash", "MurmurHash3_32");
    image.metadata.emplace_back(key + "conversion", "uint32_to_float32");
    image.metadata.emplace_back(key + "manifest", manifest);
}

}  // namespace mstamp::render

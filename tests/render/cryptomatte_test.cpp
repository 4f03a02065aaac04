// Cryptomatte: MurmurHash3 against published vectors, ranked coverage, channels and manifest.
#include <cstring>
#include <map>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "core/error.h"
#include "render/cryptomatte.h"
#include "render/renderer.h"
#include "render/shot_frame.h"
#include "tests/render/test_scenes.h"

namespace mstamp::render {
namespace {

TEST(Cryptomatte, MurmurHash3MatchesReferenceVectors) {
    // SMHasher's MurmurHash3_x86_32 values.
    EXPECT_EQ(murmur3_32("", 0), 0u);
    EXPECT_EQ(murmur3_32("", 1), 0x514e28b7u);
    EXPECT_EQ(murmur3_32("hello", 0), 0x248bfa47u);
    EXPECT_EQ(murmur3_32("The quick brown fox jumps over the lazy dog", 0), 0x2e4ff723u);
}

TEST(Cryptomatte, IdsAreNormalFloatsOfTheHashBits) {
    for (int i = 0; i < 2000; ++i) {
        const std::string name = "stamp " + std::to_string(i);
        const float id = cryptomatte_id(name);
        EXPECT_TRUE(std::isnormal(id)) << name;
        uint32_t bits;
        std::memcpy(&bits, &id, sizeof bits);
        EXPECT_EQ(bits & ~(1u << 23), murmur3_32(name) & ~(1u << 23)) << name;
    }
}

class CardBrush final : public stamps::Brush {
public:
    explicit CardBrush(const std::string& name) : Brush(name) {}
    core::Mesh pose_shape(const stamps::PoseKey&) const override {
        core::Mesh m;
        m.positions = {{-0.4f, -0.4f, 0}, {0.4f, -0.4f, 0}, {0.4f, 0.4f, 0}, {-0.4f, 0.4f, 0}};
        m.triangles = {{0, 1, 2}, {0, 2, 3}};
        return m;
    }
};

TEST(Cryptomatte, StampsAndBrushesGetRankedCoverageAndAManifest) {
    CardBrush fish("fish"), bird("bird");
    ShotAssembler shot({&fish, &bird}, {}, test::lambert(glm::vec3(0.8f)));
    StampPlacement a, b;
    a.brush = 0;
    a.transform = glm::translate(glm::mat4(1.0f), {-0.7f, 0, 0});
    a.stamp_id = 7;
    b.brush = 1;
    b.transform = glm::translate(glm::mat4(1.0f), {0.7f, 0, 0});
    b.stamp_id = 8;
    b.opacity = 0.5f;
    SceneDesc desc;
    desc.camera.position = {0, 0, 4};
    desc.settings.width = 48;
    desc.settings.height = 24;
    desc.settings.samples = 64;
    desc.settings.cryptomatte = true;
    const Film film = render(*shot.assemble(desc, std::vector{a, b}, "frame 1"));
    const size_t w = 48, left = 12 * w + 18, right = 12 * w + 29, background = 2 * w + 2;
    const auto rank = [&](const std::vector<IdCoverage>& c, size_t p, size_t r) { return c[p * kCryptomatteRanks + r]; };
    EXPECT_EQ(rank(film.stamp_coverage, left, 0).id, 7);
    EXPECT_EQ(rank(film.stamp_coverage, left, 0).coverage, 1.0f);
    EXPECT_EQ(rank(film.stamp_coverage, left, 1).id, -1);
    EXPECT_EQ(rank(film.brush_coverage, left, 0).id, 0);
    EXPECT_EQ(film.brush_id[left], 0.0f);
    EXPECT_EQ(film.brush_id[right], 1.0f);
    EXPECT_EQ(rank(film.brush_coverage, right, 0).id, 1);
    EXPECT_NEAR(rank(film.stamp_coverage, right, 0).coverage, 0.5f, 0.2f);  // half the paths pass
    EXPECT_EQ(rank(film.stamp_coverage, background, 0).id, -1);
    // Every pixel: coverage decreasing over ranks and summing to at most 1.
    for (size_t p = 0; p < w * 24; ++p) {
        float sum = 0;
        for (size_t r = 0; r < kCryptomatteRanks; ++r) {
            sum += rank(film.stamp_coverage, p, r).coverage;
            if (r > 0) {
                EXPECT_LE(rank(film.stamp_coverage, p, r).coverage, rank(film.stamp_coverage, p, r - 1).coverage);
            }
        }
        EXPECT_LE(sum, 1.0f + 1e-6f);
    }

    Image image = film_to_image(film, RenderStats{}, 64, 1, 1);
    const size_t base_channels = image.channels.size();
    add_cryptomatte(image, "CryptoStamp", film.stamp_coverage, [](int id) { return "stamp " + std::to_string(id); });
    add_cryptomatte(image, "CryptoBrush", film.brush_coverage,
                    [&](int id) { return shot.brushes()[size_t(id)]->name(); });
    ASSERT_EQ(image.channels.size(), base_channels + 24);
    EXPECT_EQ(image.channels[base_channels], "CryptoStamp00.R");
    EXPECT_EQ(image.channels[base_channels + 11], "CryptoStamp02.A");
    EXPECT_EQ(image.channels[base_channels + 12], "CryptoBrush00.R");
    const int c = image.channel("CryptoStamp00.R");
    EXPECT_EQ(image.at(18, 12, c), cryptomatte_id("stamp 7"));
    EXPECT_EQ(image.at(18, 12, c + 1), 1.0f);
    EXPECT_EQ(image.at(29, 12, image.channel("CryptoBrush00.R")), cryptomatte_id("bird"));
    // Metadata under the layer's key: first 7 hex digits of the name's hash.
    char key[16];
    std::snprintf(key, sizeof key, "%08x", murmur3_32("CryptoStamp"));
    const std::string prefix = "cryptomatte/" + std::string(key).substr(0, 7) + "/";
    std::map<std::string, std::string> meta(image.metadata.begin(), image.metadata.end());
    EXPECT_EQ(meta[prefix + "name"], "CryptoStamp");
    EXPECT_EQ(meta[prefix + "hash"], "MurmurHash3_32");
    EXPECT_EQ(meta[prefix + "conversion"], "uint32_to_float32");
    uint32_t bits;
    const float id7 = cryptomatte_id("stamp 7");
    std::memcpy(&bits, &id7, sizeof bits);
    char hex[16];
    std::snprintf(hex, sizeof hex, "%08x", bits);
    EXPECT_NE(meta[prefix + "manifest"].find("\"stamp 7\":\"" + std::string(hex) + "\""), std::string::npos)
        << meta[prefix + "manifest"];
    EXPECT_NE(meta[prefix + "manifest"].find("\"stamp 8\":"), std::string::npos);
    // A film rendered without cryptomatte cannot give layers.
    desc.settings.cryptomatte = false;
    const Film plain = render(*shot.assemble(desc, std::vector{a, b}, "frame 1"));
    EXPECT_TRUE(plain.stamp_coverage.empty());
    Image other = film_to_image(plain, RenderStats{}, 64, 1, 1);
    EXPECT_THROW(add_cryptomatte(other, "CryptoStamp", plain.stamp_coverage, [](int) { return std::string(); }),
                 Error);
}

}  // namespace
}  // namespace mstamp::render

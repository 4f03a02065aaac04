// Bad input gives a clear mstamp::Error naming the thing; NaN radiance never reaches the film.
#include <gtest/gtest.h>
#include <pmmintrin.h>
#include <xmmintrin.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>

#include "render/camera.h"
#include "render/image_io.h"
#include "render/renderer.h"
#include "render/scene.h"
#include "render/texture.h"
#include "tests/render/test_scenes.h"
#include "tests/test_util.h"

namespace mstamp::render {
namespace {

SceneDesc small_box() { return test::cornell_box(8, 2); }

TEST(BadInput, MissingTextureNamesMaterialAndFile) {
    SceneDesc s = small_box();
    s.materials[0].type = MaterialDesc::Type::MetallicRoughness;
    s.materials[0].base_color_texture = "/nonexistent/wood.png";
    test::expect_error([&] { Scene scene(s); },
                       {"materials/0 (white)/base_color_texture", "/nonexistent/wood.png", "no such file"});
}

TEST(BadInput, MissingEnvironmentMap) {
    SceneDesc s = small_box();
    s.environment.type = EnvironmentDesc::Type::Map;
    s.environment.path = "/nonexistent/sky.exr";
    test::expect_error([&] { Scene scene(s); }, {"environment/path", "/nonexistent/sky.exr", "no such file"});
    s.environment.path.clear();
    test::expect_error([&] { Scene scene(s); }, {"environment/path", "needs an image path"});
}

TEST(BadInput, UnreadableExr) {
    test::ScratchDir dir;
    test::write_text(dir / "broken.exr", "this is not an EXR file at all");
    test::expect_error([&] { read_image(dir / "broken.exr"); }, {"broken.exr", "cannot read image"});
    SceneDesc s = small_box();
    s.environment.type = EnvironmentDesc::Type::Map;
    s.environment.path = dir / "broken.exr";
    test::expect_error([&] { Scene scene(s); }, {"environment/path", "broken.exr"});
}

TEST(BadInput, ExrHeaderClaimingMoreThanTheFileIsRefusedBeforeOpenExrReadsIt) {
    // A corrupt attribute size made OpenEXR allocate what the header claims (found by
    // tests/fuzz/exr_diff_fuzz.cpp): now an error naming the file, before any allocation.
    test::ScratchDir dir;
    Image image;
    image.width = image.height = 2;
    image.channels = {"R", "G", "B"};
    image.pixels.assign(12, 0.5f);
    write_exr(dir / "ok.exr", image);
    std::string bytes;
    {
        std::ifstream in(dir / "ok.exr", std::ios::binary);
        bytes.assign(std::istreambuf_iterator<char>(in), {});
    }
    const size_t size_at = bytes.find("chlist") + 7;  // the channel list's size field
    ASSERT_LT(size_at + 4, bytes.size());
    bytes.replace(size_at, 4, "\xff\xff\xff\x7f");
    test::write_text(dir / "bad.exr", bytes);
    test::expect_error(
        [&] { read_image(dir / "bad.exr"); },
        {dir / "bad.exr", "corrupt OpenEXR header: an attribute of 2147483647 bytes"});
    EXPECT_EQ(read_image(dir / "ok.exr").width, 2);  // the check passes a good file
}

TEST(BadInput, ExrWhosePixelsTheFileCannotHoldIsRefused) {
    // Found by the exr_diff fuzzer: a data window widened to 16,777,219 x 2 in a 3x2 file made
    // OpenImageIO's scanline reader allocate tens of gigabytes.
    test::ScratchDir dir;
    Image image;
    image.width = 3;
    image.height = 2;
    image.channels = {"R", "G", "B"};
    image.pixels.assign(18, 0.5f);
    write_exr(dir / "small.exr", image);
    std::string bytes;
    {
        std::ifstream in(dir / "small.exr", std::ios::binary);
        bytes.assign(std::istreambuf_iterator<char>(in), {});
    }
    // dataWindow: name, "box2i", size 16, then xmin ymin xmax ymax (little-endian int32).
    const size_t at = bytes.find("dataWindow");
    ASSERT_NE(at, std::string::npos);
    const size_t xmax = at + std::string("dataWindow").size() + 1 + std::string("box2i").size() + 1 + 4 + 8;
    const int32_t wide = 16777218;
    std::memcpy(&bytes[xmax], &wide, 4);
    {
        std::ofstream out(dir / "wide.exr", std::ios::binary);
        out << bytes;
    }
    // Compressed, OpenEXR refuses it itself; uncompressed (the fuzzer's input) it is ours.
    test::expect_error([&] { read_image(dir / "wide.exr"); }, {"wide.exr"});
    const std::string none = std::string(MSTAMP_SOURCE_DIR) + "/tests/fuzz/corpus/exr_diff/crash-data-window-beyond-file.exr";
    test::expect_error([&] { read_image(none); },
                       {"crash-data-window-beyond-file.exr", "16777219x2 pixels", "more than the file's 750 bytes"});
}

TEST(BadInput, ResolutionAndSamples) {
    for (auto [w, h] : {std::pair{0, 8}, std::pair{8, -1}}) {
        SceneDesc s = small_box();
        s.settings.width = w;
        s.settings.height = h;
        test::expect_error([&] { Scene scene(s); }, {"render/resolution", "must be positive"});
    }
    for (int n : {0, -4}) {
        SceneDesc s = small_box();
        s.settings.samples = n;
        test::expect_error([&] { Scene scene(s); }, {"render/samples", "must be >= 1"});
    }
}

TEST(BadInput, CameraUpParallelToView) {
    SceneDesc s = small_box();
    s.camera.position = {0, 5, 0};
    s.camera.look_at = {0, 0, 0};
    s.camera.up = {0, 1, 0};
    test::expect_error([&] { Scene scene(s); }, {"camera", "parallel to the view direction"});
    s.camera.up = {0, 0, 1};
    EXPECT_NO_THROW(Scene scene(s));
    CameraDesc c;
    c.look_at = c.position;
    test::expect_error([&] { Camera cam(c, 8, 8); }, {"camera", "equals position"});
    c = CameraDesc();
    c.fov_degrees = 180;
    test::expect_error([&] { Camera cam(c, 8, 8); }, {"camera", "fov"});
}

TEST(BadInput, NanMeshDataNamesMeshAndVertex) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    SceneDesc s = small_box();
    s.meshes[2].positions[3].y = nan;
    test::expect_error([&] { Scene scene(s); }, {"meshes/2 (quad)", "vertex 3", "not finite"});
    s = small_box();
    s.meshes[6].normals[10] = glm::vec3(nan);
    test::expect_error([&] { Scene scene(s); }, {"meshes/6 (sphere)", "vertex 10 normal"});
    s = small_box();
    s.meshes[0].triangles[1].z = 999;
    test::expect_error([&] { Scene scene(s); }, {"meshes/0", "triangle 1 uses vertex 999"});
    s = small_box();
    s.meshes[0].material = 17;
    test::expect_error([&] { Scene scene(s); }, {"meshes/0", "material 17 does not exist"});
    s = small_box();
    SphereSetDesc sph;
    sph.name = "drops";
    sph.centers = {{0, 0, 0}};
    sph.radii = {-1};
    s.spheres = {sph};
    test::expect_error([&] { Scene scene(s); }, {"spheres/0 (drops)", "radius"});
}

TEST(BadInput, MaterialAndLightParameters) {
    SceneDesc s = small_box();
    s.materials[1].roughness = 2;
    test::expect_error([&] { Scene scene(s); }, {"materials/1 (red)/roughness", "[0, 1]"});
    s = small_box();
    s.suns = {SunDesc{}};
    s.suns[0].direction = glm::vec3(0.0f);
    test::expect_error([&] { Scene scene(s); }, {"suns/0/direction"});
    s = small_box();
    s.instances = {InstanceDesc{}};
    test::expect_error([&] { Scene scene(s); }, {"instances/0", "prototype 0 does not exist"});
}

TEST(Film, NonFiniteRadianceIsCountedAndNeverWritten) {
    // Two emitters of near-float-max radiance add up to +inf on every camera path that sees
    // one in front of the other's light: those samples must be dropped and counted.
    SceneDesc s;
    MaterialDesc hot = test::lambert(vec3(0.5f), "hot");
    hot.emission = vec3(3e38f);
    s.materials = {hot};
    s.meshes = {test::quad_mesh({-5, -5, 0}, {10, 0, 0}, {0, 10, 0}, 0)};
    s.environment.type = EnvironmentDesc::Type::Constant;
    s.environment.color = vec3(3e38f);
    s.camera.position = {0, 0, 3};
    s.settings.width = s.settings.height = 8;
    s.settings.samples = 4;
    RenderStats stats;
    const Film film = render(Scene(s), &stats);
    EXPECT_GT(stats.nan_samples, 0u);
    for (float v : film.rgba) EXPECT_TRUE(std::isfinite(v));
}

TEST(Film, RenderingRestoresTheThreadsFloatingPointModes) {
    // The workers switch flush-to-zero and denormals-are-zero on for shading; the calling
    // thread (which runs tiles too) must get its own modes back.
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_OFF);
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_OFF);
    render(Scene(small_box()));
    EXPECT_EQ(_MM_GET_FLUSH_ZERO_MODE(), unsigned(_MM_FLUSH_ZERO_OFF));
    EXPECT_EQ(_MM_GET_DENORMALS_ZERO_MODE(), unsigned(_MM_DENORMALS_ZERO_OFF));
    volatile float tiny = 1e-39f;  // a denormal survives arithmetic again
    EXPECT_GT(tiny * 1.0f, 0.0f);
}

TEST(Film, BeautyBeyondHalfRangeIsWrittenAsItIs) {
    // A sun disk is far brighter than half's 65504: the EXR keeps the value, never Inf.
    Image image;
    image.width = image.height = 1;
    image.channels = {"R", "G", "B", "A"};
    image.pixels = {1.5e6f, 7e4f, 0.25f, 1.0f};
    test::ScratchDir dir;
    write_exr(dir / "bright.exr", image);
    const Image back = read_image(dir / "bright.exr");
    ASSERT_EQ(back.pixels.size(), 4u);
    EXPECT_EQ(back.pixels[0], 1.5e6f);
    EXPECT_EQ(back.pixels[1], 7e4f);
    EXPECT_EQ(back.pixels[2], 0.25f);
}

TEST(Texture, LatitudeLongitudeLookupsClampAtThePoles) {
    // Top row 1, bottom row 0: at the top pole (v = 0) a clamped lookup stays on the top row,
    // a wrapping one bleeds in the bottom row from across the pole. u still wraps.
    Texture t(2, 2, {glm::vec4(1), glm::vec4(1), glm::vec4(0), glm::vec4(0)});
    EXPECT_EQ(t.lookup({0.25f, 0.0f}, true).x, 1.0f);
    EXPECT_EQ(t.lookup({0.25f, 1.0f}, true).x, 0.0f);
    EXPECT_NEAR(t.lookup({0.25f, 0.0f}).x, 0.5f, 1e-6f);
    EXPECT_EQ(t.lookup({1.25f, 0.25f}, true).x, t.lookup({0.25f, 0.25f}, true).x);
}

TEST(Instances, IdsReachTheAovsAndTransformsApply) {
    // One prototype (a unit quad facing +z) placed twice with different ids and offsets.
    SceneDesc s;
    s.materials = {test::lambert(vec3(0.5f))};
    PrototypeDesc proto;
    proto.name = "card";
    proto.meshes = {test::quad_mesh({-0.5f, -0.5f, 0}, {1, 0, 0}, {0, 1, 0}, 0)};
    s.prototypes = {proto};
    InstanceDesc left, right;
    left.prototype = right.prototype = 0;
    left.transform = glm::translate(glm::mat4(1.0f), {-0.6f, 0, 0});
    right.transform = glm::rotate(glm::translate(glm::mat4(1.0f), {0.6f, 0, -1}), 0.5f, glm::vec3(0, 1, 0));
    left.stamp_id = 7;
    left.cluster_id = 70;
    right.stamp_id = 8;
    right.cluster_id = 80;
    s.instances = {left, right};
    s.environment.type = EnvironmentDesc::Type::Constant;
    s.camera.position = {0, 0, 4};
    s.camera.fov_degrees = 40;
    s.settings.width = 32;
    s.settings.height = 16;
    s.settings.samples = 2;
    const Film film = render(Scene(s));
    auto at = [&](const std::vector<float>& v, int x, int y) { return v[size_t(y) * 32 + size_t(x)]; };
    EXPECT_EQ(at(film.stamp_id, 12, 8), 7.0f);
    EXPECT_EQ(at(film.cluster_id, 12, 8), 70.0f);
    EXPECT_EQ(at(film.stamp_id, 19, 8), 8.0f);
    EXPECT_EQ(at(film.cluster_id, 19, 8), 80.0f);
    EXPECT_EQ(at(film.stamp_id, 1, 1), -1.0f);  // background
    EXPECT_TRUE(std::isinf(at(film.depth, 1, 1)));
    EXPECT_NEAR(at(film.depth, 12, 8), 4.0f, 1e-3f);  // the left card lies in the plane z = 0
    // The rotated card's normal is the rotated +z, turned by the instance transform.
    const size_t p = size_t(8) * 32 + 19;
    EXPECT_NEAR(film.normal[3 * p + 0], std::sin(0.5f), 1e-3f);
    EXPECT_NEAR(film.normal[3 * p + 2], std::cos(0.5f), 1e-3f);
}

}  // namespace
}  // namespace mstamp::render

#include "render/embree_device.h"

namespace mstamp::render {
namespace {

TEST(Embree, DeviceErrorsBecomeMstampErrors) {
    test::expect_error([] { EmbreeDevice device("verbose=x"); }, {"embree", "cannot create a device"});
    // Errors reported through the callback surface at the next check, with the place named.
    EmbreeDevice device;
    device.report(2, "negative vertex count");
    test::expect_error([&] { device.check("mesh 'floor'"); }, {"embree: mesh 'floor'", "invalid argument",
                                                               "negative vertex count"});
    EXPECT_NO_THROW(device.check("after"));
}

}  // namespace
}  // namespace mstamp::render

// Located JSON reading: pointers in messages, unknown keys with suggestions, all errors at once.
#include "core/io/json_reader.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "tests/test_util.h"

namespace mstamp::core {
namespace {

TEST(JsonReader, CollectsEveryErrorWithItsPointer) {
    JsonDocument doc(R"({
        // comments are allowed
        "layers": [{"cluster": {"radius": -1, "tolerence": 0.3, "velocity": "pionts"}}],
        "fps": "fast"
    })", "scene.json");
    JsonNode root = doc.root();
    root.number("fps", 24);
    for (JsonNode layer : root.require("layers")->elements()) {
        JsonNode cluster = *layer.require("cluster");
        const double r = cluster.number("radius", 0.1);
        if (r <= 0) cluster.error_at("radius", "must be > 0, got " + std::to_string(int(r)));
        cluster.number("tolerance", 0.3);
        cluster.choice("velocity", {"points", "cluster"}, "points");
        cluster.finish();
        layer.finish();
    }
    root.finish();
    ASSERT_EQ(doc.errors().size(), 4u);
    test::expect_error([&] { doc.throw_if_errors(); },
                       {"scene.json:/fps: must be a number, got a string",
                        "scene.json:/layers/0/cluster/radius: must be > 0, got -1",
                        "scene.json:/layers/0/cluster/velocity: unknown value 'pionts' (did you mean 'points'?)",
                        "scene.json:/layers/0/cluster/tolerence: unknown key 'tolerence' (did you mean 'tolerance'?)"});
}

TEST(JsonReader, SyntaxErrorNamesLineAndColumn) {
    test::expect_error([] { JsonDocument("{\n  \"a\": 1,\n  \"b\": }\n", "s.json"); }, {"s.json:3:", "invalid JSON"});
}

TEST(JsonReader, NumberBeyondADoubleIsAnErrorNamingTheFile) {
    // nlohmann-json throws out_of_range (not parse_error) for 1e400: still bad input.
    test::expect_error([] { JsonDocument("{\"a\": 1e400}", "s.json"); },
                       {"s.json: invalid JSON", "1e400"});
    // As a --set value it is no number: a plain string, which the scene check then reports.
    JsonDocument doc("{\"a\": 1}", "s.json");
    doc.set("/a", "1e400", "--set /a=1e400");
    EXPECT_TRUE(doc.root().json()["a"].is_string());
}

TEST(JsonReader, Vec3AndIntegers) {
    JsonDocument doc(R"({"p": [1, 2, 3], "q": [1, 2], "n": 2.5})", "v.json");
    JsonNode root = doc.root();
    EXPECT_EQ(root.vec3("p", glm::vec3(0)), glm::vec3(1, 2, 3));
    EXPECT_EQ(root.vec3("q", glm::vec3(7)), glm::vec3(7));
    EXPECT_EQ(root.integer("n", 4), 4);
    EXPECT_EQ(doc.errors().size(), 2u);
}

}  // namespace
}  // namespace mstamp::core

// A mutation fuzzer for the glTF loader and poser: random byte edits, deletions, token
// insertions and duplications of a seed file; every variant must load or throw mstamp::Error.
// Build with -DMSTAMP_SANITIZE=address,undefined and run:
//   gltf_mutate SEED_FILE RANDOM_SEED ITERATIONS
#include <cstdio>
#include <cstdlib>
#include <random>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/gltf_asset.h"
#include "core/gltf_pose.h"

int main(int argc, char** argv) {
    if (argc != 4) {
        std::fprintf(stderr, "usage: gltf_mutate SEED_FILE RANDOM_SEED ITERATIONS\n");
        return 2;
    }
    using namespace mstamp;
    const std::string base = core::read_file(argv[1]);
    if (base.empty()) return 2;
    std::mt19937 rng(unsigned(std::atoi(argv[2])));
    const int iterations = std::atoi(argv[3]);
    const char* tokens[] = {"-1", "0",  "99999999", "[",    "]",     "{",     "}",
                            ",",  "\"", "null",     "true", "1e400", "\"x\"", ":"};
    int loaded = 0, rejected = 0;
    for (int it = 0; it < iterations; ++it) {
        std::string s = base;
        const int edits = 1 + int(rng() % 4);
        for (int k = 0; k < edits && !s.empty(); ++k) {
            const size_t pos = rng() % s.size();
            switch (rng() % 4) {
                case 0:
                    s[pos] = char(rng());
                    break;
                case 1:
                    s.erase(pos, 1 + rng() % 8);
                    break;
                case 2:
                    s.insert(pos, tokens[rng() % (sizeof tokens / sizeof *tokens)]);
                    break;
                default:
                    s.insert(pos, s.substr(rng() % s.size(), rng() % 16));
                    break;
            }
        }
        try {
            const auto asset =
                std::make_shared<const core::GltfAsset>(core::parse_gltf(s, "mutant.gltf"));
            const core::GltfPoser poser(asset);
            for (size_t a = 0; a < asset->animations.size(); ++a) poser.pose(int(a), 0.3);
            poser.rest();
            ++loaded;
        } catch (const Error&) {
            ++rejected;
        }
    }
    std::printf("%d variants: %d loaded, %d rejected with mstamp::Error\n", iterations, loaded,
                rejected);
    return 0;
}

// Writes the Water Fish-sized river of cluster_bench as a binary PLY sequence (x y z vx vy vz
// id per point), the input of tests/bench/cluster_from_files.sh.
//
// usage: make_river_sequence DIR [FRAMES] [POINTS]   (defaults: 127 frames, 134,651 points)
// writes DIR/river.0001.ply .. DIR/river.FRAMES.ply
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "core/error.h"
#include "core/io/ply_io.h"
#include "tests/bench/river.h"

int main(int argc, char** argv) {
    using namespace mstamp;
    if (argc < 2 || argc > 4) {
        std::fprintf(stderr, "usage: make_river_sequence DIR [FRAMES] [POINTS]\n");
        return 2;
    }
    bench::River river = bench::kWaterFish;
    if (argc > 2) river.frames = std::atoi(argv[2]);
    if (argc > 3) river.points = size_t(std::atoll(argv[3]));
    if (river.frames < 1 || river.points < 1) {
        std::fprintf(stderr, "make_river_sequence: FRAMES and POINTS must be >= 1\n");
        return 2;
    }
    try {
        core::Frame frame;
        core::FeatureTable features;
        for (int f = 1; f <= river.frames; ++f) {
            river.frame(f, 24.0, frame, features);
            frame.ids.resize(frame.size());
            for (size_t i = 0; i < frame.size(); ++i) frame.ids[i] = int64_t(i);
            char name[32];
            std::snprintf(name, sizeof name, "/river.%04d.ply", f);
            core::write_ply(std::string(argv[1]) + name, frame);
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "make_river_sequence: %s\n", e.what());
        return 2;
    }
    return 0;
}

// Frame reader throughput on one thread: a Water Fish-sized frame (134,651 points, x y z vx vy
// vz id) read from the page cache as binary PLY (both byte orders), ascii PLY and OBJ. The
// figure to read is bytes_per_second (the file's size over the time of one read_frame_file).
//
// The files are written once to $TMPDIR (or /tmp) and read again and again, so after the first
// iteration they come from the page cache, as a sequence does when an artist reruns clustering.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/io/frame_reader.h"
#include "core/io/ply_io.h"
#include "tests/bench/river.h"

namespace {

using namespace mstamp;

core::Frame water_fish_frame() {
    core::Frame frame;
    core::FeatureTable features;
    bench::kWaterFish.frame(1, 24.0, frame, features);
    frame.ids.resize(frame.size());
    for (size_t i = 0; i < frame.size(); ++i) frame.ids[i] = int64_t(i);
    return frame;
}

/// A file in the temporary folder holding `bytes`, removed at exit.
class TempFile {
public:
    TempFile(const std::string& name, const std::string& bytes) {
        const char* dir = std::getenv("TMPDIR");
        m_path = std::string(dir && *dir ? dir : "/tmp") + "/mstamp_reader_bench_" +
                 std::to_string(::getpid()) + "_" + name;
        std::ofstream(m_path, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
        m_size = bytes.size();
    }
    ~TempFile() { std::filesystem::remove(m_path); }
    const std::string& path() const { return m_path; }
    size_t size() const { return m_size; }

private:
    std::string m_path;
    size_t m_size = 0;
};

std::string obj_text(const core::Frame& frame) {
    std::string text;
    char line[96];
    for (const glm::vec3& p : frame.positions) {
        const int n = std::snprintf(line, sizeof line, "v %.9g %.9g %.9g\n", double(p.x), double(p.y),
                                    double(p.z));
        text.append(line, size_t(n));
    }
    // A strip of triangles over the points, so faces are parsed too.
    for (size_t i = 0; i + 2 < frame.size(); i += 2) {
        const int n = std::snprintf(line, sizeof line, "f %zu %zu %zu\n", i + 1, i + 2, i + 3);
        text.append(line, size_t(n));
    }
    return text;
}

/// With `reuse`, each read refills the previous frame's memory (as `mstamp cluster` and
/// `mstamp info` do with the frames they are done with) instead of allocating and zeroing.
void read_file_bench(benchmark::State& state, const TempFile& file, bool reuse = false) {
    size_t points = 0;
    core::Frame frame;
    for (auto _ : state) {
        frame = core::read_frame_file(file.path(), reuse ? std::move(frame) : core::Frame{});
        points = frame.size();
        benchmark::DoNotOptimize(frame.positions.data());
    }
    state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(file.size()));
    state.counters["points"] = double(points);
    state.counters["file_MB"] = double(file.size()) / 1e6;
}

void BM_ReadPlyBinaryLittleEndian(benchmark::State& state) {
    static const TempFile file("le.ply", core::encode_ply(water_fish_frame()));
    read_file_bench(state, file, state.range(0) != 0);
}
void BM_ReadPlyBinaryBigEndian(benchmark::State& state) {
    static const TempFile file("be.ply", core::encode_ply(water_fish_frame(), {core::PlyFormat::BinaryBigEndian, {}}));
    read_file_bench(state, file);
}
void BM_ReadPlyAscii(benchmark::State& state) {
    static const TempFile file("ascii.ply", core::encode_ply(water_fish_frame(), {core::PlyFormat::Ascii, {}}));
    read_file_bench(state, file);
}
void BM_ReadObj(benchmark::State& state) {
    static const TempFile file("mesh.obj", obj_text(water_fish_frame()));
    read_file_bench(state, file);
}

BENCHMARK(BM_ReadPlyBinaryLittleEndian)->ArgName("reuse")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadPlyBinaryBigEndian)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadPlyAscii)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadObj)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

// libFuzzer target: the scene loader (mstamp.scene/1: every key checked, the render section
// included). Each input is written as shots/fuzz.json of a scratch folder whose brushes/,
// shaders/ and sims/ link to the repository's, so the shipped shots' relative paths resolve.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "scenes/scene_desc.h"
#include "tests/fuzz/fuzz_util.h"

namespace {

namespace fs = std::filesystem;

fs::path g_root;

void remove_root() {
    std::error_code ec;
    fs::remove_all(g_root, ec);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    g_root = fs::temp_directory_path() / ("mstamp_scene_fuzz_" + std::to_string(::getpid()));
    fs::create_directories(g_root / "shots");
    for (const char* dir : {"brushes", "shaders", "sims", "demo"})
        fs::create_directory_symlink(fs::path(MSTAMP_SOURCE_DIR) / "scenes" / dir, g_root / dir);
    std::atexit(remove_root);
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace mstamp;
    const fs::path path = g_root / "shots" / "fuzz.json";
    {
        std::ofstream out(path, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
    }
    fuzz::expect_loaded_or_error([&] { (void)scenes::load_scene(path.string()); });
    return 0;
}

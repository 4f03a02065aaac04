// mstamp report --html in a real browser: headless Chromium loads the page, every chart draws
// (coloured pixels inside its box on a screenshot) and the console stays silent.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "core/atomic_file.h"
#include "render/image_io.h"
#include "tests/cli_util.h"
#include "tests/test_util.h"

namespace mstamp {
namespace {

namespace fs = std::filesystem;

const std::string kScenes = std::string(MSTAMP_SOURCE_DIR) + "/scenes/";

std::string chromium() {
    for (const char* p : {"/usr/bin/chromium", "/usr/bin/chromium-browser"})
        if (fs::exists(p)) return p;
    return "";
}

/// Headless Chromium on a local file, the way the machine allows it (no sandbox as root, no
/// network services), with console messages logged to stderr. `what` is e.g. "--dump-dom".
test::CliResult browse(const test::ScratchDir& dir, const std::string& what,
                       const std::string& file) {
    return test::shell("timeout 120 " + chromium() +
                 " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
                 " --disable-background-networking --disable-component-update --disable-sync"
                 " --enable-logging=stderr --v=0 --hide-scrollbars --window-size=1000,3200 "
                 "--user-data-dir=" +
                 (dir / "profile") + " " + what + " file://" + file);
}

/// Console lines Chromium logged for the page (messages, errors, uncaught exceptions).
std::vector<std::string> console_lines(const std::string& output) {
    std::vector<std::string> lines;
    size_t at = 0;
    while (at < output.size()) {
        const size_t end = std::min(output.find('\n', at), output.size());
        const std::string line = output.substr(at, end - at);
        if (line.find(":CONSOLE(") != std::string::npos ||
            line.find("Uncaught") != std::string::npos)
            lines.push_back(line);
        at = end + 1;
    }
    return lines;
}

TEST(ReportHtml, EveryChartDrawsInChromiumWithASilentConsole) {
    if (chromium().empty())
        GTEST_SKIP() << "chromium is not installed (tools/setup.sh installs it)";
    test::ScratchDir dir;
    // The README's example scene, rendered tiny: frames with render figures and a contact sheet.
    const std::string page = core::read_file(kScenes + "README.md");
    const size_t open = page.find("```json\n", page.find("<!-- example-scene -->"));
    const std::string scene = page.substr(open + 8, page.find("\n```", open + 8) - open - 8);
    for (const char* folder : {"demo", "brushes", "shaders"})
        fs::create_directory_symlink(kScenes + folder, dir / folder);
    test::write_text(dir / "example.json", scene);
    test::CliResult r =
        test::mstamp_cli("render " + (dir / "example.json") + " --resolution 48x27 --spp 1");
    ASSERT_EQ(r.code, 0) << r.output;
    ASSERT_TRUE(fs::exists(dir / "out/example/example.contact.png"));
    ASSERT_TRUE(fs::exists(dir / "out/example/example.0006.render.json"));

    r = test::mstamp_cli("report " + (dir / "example.json") + " --html " + (dir / "report"));
    ASSERT_EQ(r.code, 0) << r.output;
    const std::string html = dir / "report/index.html";
    const std::string text = core::read_file(html);
    EXPECT_EQ(text.find("http://"), text.find("http://www.w3.org/2000/svg"))
        << "the page fetches nothing";
    EXPECT_NE(text.find("data:image/png;base64,"), std::string::npos)
        << "the contact sheet is inline";

    // The charts' boxes, as the page's own script measured them after layout.
    r = browse(dir, "--dump-dom", html);
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_TRUE(console_lines(r.output).empty()) << r.output;
    const size_t attr = r.output.find("data-layout=\"");
    ASSERT_NE(attr, std::string::npos) << "the layout script did not run:\n"
                                       << r.output.substr(0, 2000);
    std::string layout = r.output.substr(attr + 13, r.output.find('"', attr + 13) - attr - 13);
    for (size_t q; (q = layout.find("&quot;")) != std::string::npos;) layout.replace(q, 6, "\"");
    const nlohmann::json boxes = nlohmann::json::parse(layout);
    for (const char* id :
         {"layer0-clusters", "layer0-lives", "layer0-timeline", "layer0-pops", "render-seconds"})
        EXPECT_TRUE(boxes.contains(id)) << id << " missing from " << layout;

    r = browse(dir, "--screenshot=" + (dir / "shot.png"), html);
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_TRUE(console_lines(r.output).empty()) << r.output;
    const render::Image shot = render::read_image(dir / "shot.png");
    for (const auto& [id, box] : boxes.items()) {
        const int x0 = box[0], y0 = box[1], w = box[2], h = box[3];
        ASSERT_GT(w, 100) << id;
        ASSERT_LE(y0 + h, shot.height) << id << " lies below the screenshot";
        // Coloured pixels (lines and bars; text and grid lines are grey) inside the chart.
        size_t coloured = 0;
        for (int y = y0; y < y0 + h; ++y)
            for (int x = x0; x < std::min(x0 + w, shot.width); ++x) {
                const float r8 = shot.at(x, y, 0), g8 = shot.at(x, y, 1), b8 = shot.at(x, y, 2);
                if (std::max({r8, g8, b8}) - std::min({r8, g8, b8}) > 0.25f) ++coloured;
            }
        EXPECT_GT(coloured, 100u) << id << " drew nothing";
    }
}

TEST(ReportHtml, ABrokenRenderSidecarIsAnErrorNamingItsPlace) {
    test::ScratchDir dir;
    const std::string page = core::read_file(kScenes + "README.md");
    const size_t open = page.find("```json\n", page.find("<!-- example-scene -->"));
    for (const char* folder : {"demo", "brushes", "shaders"}) fs::create_directory_symlink(kScenes + folder, dir / folder);
    test::write_text(dir / "example.json", page.substr(open + 8, page.find("\n```", open + 8) - open - 8));
    fs::create_directories(dir / "out/example");
    test::write_text(dir / "out/example/example.0003.render.json",
                     R"({"format": "mstamp.frame_stats/1", "frame": 3, "stamps": 4, "hidden": 0,
                        "poses": {"built": 1, "reused": 2, "evicted": 0}, "seconds": {"assembly": 0.1, "base": -1, "render": 2}})");
    const test::CliResult r = test::mstamp_cli("report " + (dir / "example.json") + " --html " + (dir / "report"));
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("example.0003.render.json:/seconds/base: expected seconds >= 0"), std::string::npos)
        << r.output;
    EXPECT_FALSE(fs::exists(dir / "report/index.html"));
}

TEST(ReportHtml, TheConsoleCheckSeesAnError) {
    if (chromium().empty())
        GTEST_SKIP() << "chromium is not installed (tools/setup.sh installs it)";
    // The check above is only worth something if a page's script error shows up here.
    test::ScratchDir dir;
    test::write_text(
        dir / "bad.html",
        "<!DOCTYPE html><html><body><script>undefined_function();</script></body></html>");
    const test::CliResult r = browse(dir, "--dump-dom", dir / "bad.html");
    EXPECT_FALSE(console_lines(r.output).empty()) << r.output;
}

}  // namespace
}  // namespace mstamp

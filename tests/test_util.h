// Helpers shared by the tests: scratch folders and small file writers.
#pragma once

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <gtest/gtest.h>

namespace mstamp::test {

/// A fresh empty folder under the system temp dir, named after the running test; removed at exit.
class ScratchDir {
public:
    ScratchDir() {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        std::string name = std::string("mstamp_") + (info ? info->test_suite_name() : "t") + "_" +
                           (info ? info->name() : "x") + "_" + std::to_string(std::random_device{}());
        m_path = std::filesystem::temp_directory_path() / name;
        std::filesystem::remove_all(m_path);
        std::filesystem::create_directories(m_path);
    }
    ~ScratchDir() {
        std::error_code ec;
        std::filesystem::remove_all(m_path, ec);
    }
    std::string operator/(const std::string& name) const { return (m_path / name).string(); }
    const std::filesystem::path& path() const { return m_path; }

private:
    std::filesystem::path m_path;
};

inline void write_text(const std::string& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
}

/// Writes an OpenColorIO config to `path`: display `monitor` with the view `sqrt` (display value
/// = linear^0.5, colour space sqrt_encoded) and, with `raw_view`, a second view `raw` (linear).
inline std::string write_sqrt_ocio_config(const std::string& path, bool raw_view) {
    write_text(path, std::string(R"(ocio_profile_version: 2
roles:
  default: linear
  scene_linear: linear
file_rules:
  - !<Rule> {name: Default, colorspace: default}
displays:
  monitor:
    - !<View> {name: sqrt, colorspace: sqrt_encoded}
)") + (raw_view ? "    - !<View> {name: raw, colorspace: linear}\n" : "") +
                         "active_displays: [monitor]\nactive_views: [" + (raw_view ? "sqrt, raw" : "sqrt") + R"(]
colorspaces:
  - !<ColorSpace>
    name: linear
  - !<ColorSpace>
    name: sqrt_encoded
    from_scene_reference: !<ExponentTransform> {value: [2, 2, 2, 1], direction: inverse}
)");
    return path;
}

/// Runs `fn` expecting mstamp::Error whose what() contains every given fragment.
template <typename Fn>
void expect_error(Fn&& fn, std::initializer_list<std::string> fragments) {
    try {
        fn();
        ADD_FAILURE() << "expected an mstamp::Error";
    } catch (const std::runtime_error& e) {
        const std::string what = e.what();
        for (const std::string& f : fragments)
            EXPECT_NE(what.find(f), std::string::npos) << "message '" << what << "' lacks '" << f << "'";
    }
}

}  // namespace mstamp::test

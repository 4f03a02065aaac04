// Golden images compared channel by channel, and the rule for updating goldens: beauty by RMSE
// on the unclamped linear values plus FLIP, id and Cryptomatte channels (and manifests) exactly,
// albedo / N / Z within a tight tolerance; a golden is rewritten only with MSTAMP_UPDATE_GOLDEN=1
// (see tests/golden/README.md for the rule and for how the thresholds were measured).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "render/image_diff.h"
#include "render/image_io.h"

namespace mstamp::test {

/// True only when MSTAMP_UPDATE_GOLDEN is exactly "1": any other value (even "0", "yes" or
/// empty) compares, and says once that it was ignored.
inline bool is_golden_update_mode() {
    const char* v = std::getenv("MSTAMP_UPDATE_GOLDEN");
    if (!v) return false;
    if (std::strcmp(v, "1") == 0) return true;
    static bool warned = false;
    if (!warned)
        std::printf(
            "MSTAMP_UPDATE_GOLDEN='%s' ignored: only MSTAMP_UPDATE_GOLDEN=1 rewrites goldens\n", v);
    warned = true;
    return false;
}

/// The limits one golden comparison allows (tests/golden/README.md gives the measurements).
struct GoldenTolerances {
    /// RMSE of the unclamped linear R, G, B, A values over the RMS of the reference's R, G, B
    /// values (so one number serves dim and bright scenes).
    double beauty_relative_rmse = 0.0;
    /// Mean LDR-FLIP of R, G, B.
    double beauty_flip = 0.0;
    /// albedo / N / Z: every value within abs + rel·|reference|.
    double aov_abs = 1e-4;
    double aov_rel = 1e-3;
};

/// How a channel is compared.
enum class ChannelKind { Beauty, Exact, Near };

/// R G B A are beauty; stamp_id, cluster_id, brush and Cryptomatte layers (Crypto*) are ids,
/// compared exactly; everything else (albedo.*, N.*, Z) is compared within a tolerance.
inline ChannelKind channel_kind(const std::string& name) {
    if (name == "R" || name == "G" || name == "B" || name == "A") return ChannelKind::Beauty;
    if (name == "stamp_id" || name == "cluster_id" || name == "brush" ||
        name.rfind("Crypto", 0) == 0)
        return ChannelKind::Exact;
    return ChannelKind::Near;
}

/// The outcome of comparing a test image with its golden: `failures` is empty when it passes;
/// `figures` is one line of the measured numbers (what an update prints as old vs new).
struct GoldenReport {
    std::vector<std::string> failures;
    std::string figures;
    double relative_rmse = 0.0;
    double flip = 0.0;
    bool passed() const { return failures.empty(); }
};

namespace detail {

inline bool same_value(float a, float b) {
    return std::memcmp(&a, &b, sizeof a) == 0 || a == b || (std::isnan(a) && std::isnan(b));
}

inline std::string format(const char* fmt, double a, double b = 0.0) {
    char buf[160];
    std::snprintf(buf, sizeof buf, fmt, a, b);
    return buf;
}

inline std::vector<std::pair<std::string, std::string>> cryptomatte_metadata(
    const render::Image& image) {
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto& kv : image.metadata)
        if (kv.first.rfind("cryptomatte/", 0) == 0) out.push_back(kv);
    std::sort(out.begin(), out.end());
    return out;
}

}  // namespace detail

/// Compares `test` with `reference` under `tol`: the same size and channel set, every channel
/// (of those both have) by its kind, and the Cryptomatte metadata (names, hashes, manifests)
/// exactly.
inline GoldenReport compare_golden_images(const render::Image& reference, const render::Image& test,
                                          const GoldenTolerances& tol) {
    GoldenReport report;
    if (reference.width != test.width || reference.height != test.height) {
        report.failures.push_back(
            "size " + std::to_string(test.width) + "x" + std::to_string(test.height) + ", golden " +
            std::to_string(reference.width) + "x" + std::to_string(reference.height));
        report.figures = report.failures.back();
        return report;
    }
    std::vector<std::string> ref_channels = reference.channels, test_channels = test.channels;
    std::sort(ref_channels.begin(), ref_channels.end());
    std::sort(test_channels.begin(), test_channels.end());
    if (ref_channels != test_channels) {
        std::string a, b;
        for (const std::string& c : ref_channels) a += " " + c;
        for (const std::string& c : test_channels) b += " " + c;
        report.failures.push_back("channels differ: golden" + a + "; test" + b);
    }
    const size_t pixels = size_t(reference.width) * size_t(reference.height);
    std::ostringstream figures;

    // Beauty: RMSE of the unclamped linear values relative to the reference's RMS, and FLIP.
    const std::vector<std::string> rgb = {"R", "G", "B"};
    auto in_both = [&](const std::string& c) {
        return reference.channel(c) >= 0 && test.channel(c) >= 0;
    };
    const bool has_rgb = in_both("R") && in_both("G") && in_both("B");
    if (has_rgb) {
        std::vector<std::string> beauty = rgb;
        if (in_both("A")) beauty.push_back("A");
        const std::vector<float> a = render::select_channels(reference, beauty, "golden");
        const std::vector<float> b = render::select_channels(test, beauty, "test");
        const std::vector<float> ref_rgb = render::select_channels(reference, rgb, "golden");
        double sum_sq = 0;
        for (float v : ref_rgb) sum_sq += std::isfinite(v) ? double(v) * double(v) : 0.0;
        const double rms = std::sqrt(sum_sq / double(std::max<size_t>(1, ref_rgb.size())));
        const double rmse = render::rmse(a, b);
        report.relative_rmse = rms > 0 ? rmse / rms : rmse;
        const std::vector<float> errors = render::flip_error_map(
            ref_rgb, render::select_channels(test, rgb, "test"), test.width, test.height);
        double mean = 0;
        for (float e : errors) mean += double(e);
        report.flip = mean / double(std::max<size_t>(1, errors.size()));
        figures << detail::format("beauty relative RMSE %.3g (max %.3g)", report.relative_rmse,
                                  tol.beauty_relative_rmse)
                << detail::format(", FLIP %.3g (max %.3g)", report.flip, tol.beauty_flip);
        if (!(report.relative_rmse <= tol.beauty_relative_rmse))
            report.failures.push_back(detail::format("beauty relative RMSE %.4g > %.4g",
                                                     report.relative_rmse,
                                                     tol.beauty_relative_rmse));
        if (!(report.flip <= tol.beauty_flip))
            report.failures.push_back(
                detail::format("beauty mean FLIP %.4g > %.4g", report.flip, tol.beauty_flip));
    }

    // Every other channel both have, by its kind.
    int exact_same = 0;
    for (const std::string& name : reference.channels) {
        const ChannelKind kind = channel_kind(name);
        if ((kind == ChannelKind::Beauty && has_rgb) || !in_both(name)) continue;
        const int ca = reference.channel(name), cb = test.channel(name);
        const size_t na = reference.channels.size(), nb = test.channels.size();
        size_t differing = 0;
        double max_excess = 0, max_diff = 0;
        for (size_t p = 0; p < pixels; ++p) {
            const float a = reference.pixels[p * na + size_t(ca)],
                        b = test.pixels[p * nb + size_t(cb)];
            if (detail::same_value(a, b)) continue;
            if (kind == ChannelKind::Exact || !std::isfinite(a) || !std::isfinite(b)) {
                ++differing;
                max_diff = std::numeric_limits<double>::infinity();
                continue;
            }
            const double d = std::abs(double(a) - double(b));
            const double allowed = tol.aov_abs + tol.aov_rel * std::abs(double(a));
            max_diff = std::max(max_diff, d);
            if (d > allowed) {
                ++differing;
                max_excess = std::max(max_excess, d / allowed);
            }
        }
        if (differing) {
            if (kind == ChannelKind::Exact)
                report.failures.push_back(name + ": " + std::to_string(differing) + " of " +
                                          std::to_string(pixels) +
                                          " pixels differ (compared exactly)");
            else
                report.failures.push_back(
                    name + ": " + std::to_string(differing) + " of " + std::to_string(pixels) +
                    detail::format(" pixels beyond %g + %g·|golden|", tol.aov_abs, tol.aov_rel) +
                    detail::format(" (largest difference %.3g)", max_diff));
        }
        if (kind == ChannelKind::Near)
            figures << ", " << name << detail::format(" max diff %.3g", max_diff);
        else if (differing)
            figures << ", " << name << " " << differing << " px differ";
        else
            ++exact_same;
    }
    if (exact_same) figures << ", " << exact_same << " id/Cryptomatte channel(s) identical";
    if (detail::cryptomatte_metadata(reference) != detail::cryptomatte_metadata(test))
        report.failures.push_back("the Cryptomatte metadata (names, hashes or manifests) differ");
    report.figures = figures.str();
    return report;
}

}  // namespace mstamp::test

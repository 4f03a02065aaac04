// Every BSDF's sampling against its evaluated density: chi-square on a sphere histogram,
// the density's integral, sample/eval agreement, reciprocity and the GGX visible-normal identity.
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "render/bsdf.h"
#include "render/microfacet.h"

namespace mstamp::render {
namespace {

constexpr int kThetaBins = 10;
constexpr int kPhiBins = 20;

vec3 direction(float theta, float phi) {
    return vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
}

vec3 outgoing(float theta_degrees) {
    const float t = theta_degrees * kPi / 180.0f;
    return vec3(std::sin(t), 0.0f, std::cos(t));
}

// Regularised upper incomplete gamma Q(a, x) (series / continued fraction, Numerical Recipes).
double gamma_q(double a, double x) {
    if (x <= 0) return 1.0;
    const double gln = std::lgamma(a);
    if (x < a + 1) {
        double sum = 1.0 / a, del = sum, ap = a;
        for (int n = 0; n < 1000; ++n) {
            ap += 1;
            del *= x / ap;
            sum += del;
            if (std::abs(del) < std::abs(sum) * 1e-14) break;
        }
        return 1.0 - sum * std::exp(-x + a * std::log(x) - gln);
    }
    double b = x + 1 - a, c = 1e300, d = 1 / b, h = d;
    for (int i = 1; i < 1000; ++i) {
        const double an = -i * (i - a);
        b += 2;
        d = an * d + b;
        if (std::abs(d) < 1e-300) d = 1e-300;
        c = b + an / c;
        if (std::abs(c) < 1e-300) c = 1e-300;
        d = 1 / d;
        const double del = d * c;
        h *= del;
        if (std::abs(del - 1) < 1e-14) break;
    }
    return std::exp(-x + a * std::log(x) - gln) * h;
}

// Integral of the BSDF's pdf over one (theta, phi) bin by a midpoint rule.
double integrate_bin(const Bsdf& bsdf, const vec3& wo, int ti, int pi, int res = 24) {
    const double dt = double(kPi) / kThetaBins / res, dp = 2 * double(kPi) / kPhiBins / res;
    double sum = 0;
    for (int a = 0; a < res; ++a)
        for (int b = 0; b < res; ++b) {
            const double theta = (ti * res + a + 0.5) * dt, phi = (pi * res + b + 0.5) * dp;
            sum += double(bsdf.pdf(wo, direction(float(theta), float(phi)))) * std::sin(theta) * dt * dp;
        }
    return sum;
}

struct ChiSquareResult {
    double p_value;
    double pdf_integral;
    double accepted_fraction;
};

ChiSquareResult chi_square(const Bsdf& bsdf, const vec3& wo, int samples, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> uni(0.0f, 1.0f);
    std::vector<double> observed(kThetaBins * kPhiBins, 0.0), expected(observed.size(), 0.0);
    int accepted = 0;
    for (int i = 0; i < samples; ++i) {
        BsdfSample s;
        const float uc = uni(rng);
        const vec2 u(uni(rng), uni(rng));
        if (!bsdf.sample(wo, uc, u, s)) continue;
        ++accepted;
        // The sample's value and density agree with eval and pdf.
        const vec3 f = bsdf.eval(wo, s.wi);
        const float pdf = bsdf.pdf(wo, s.wi);
        EXPECT_NEAR(s.pdf, pdf, 1e-3f * std::max(1.0f, pdf));
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(s.f[c], f[c], 1e-3f * std::max(1.0f, f[c])) << "channel " << c;
        const float theta = std::acos(std::clamp(s.wi.z, -1.0f, 1.0f));
        float phi = std::atan2(s.wi.y, s.wi.x);
        if (phi < 0) phi += 2 * kPi;
        const int ti = std::min(kThetaBins - 1, int(theta / kPi * kThetaBins));
        const int pi = std::min(kPhiBins - 1, int(phi / (2 * kPi) * kPhiBins));
        observed[size_t(ti * kPhiBins + pi)] += 1;
    }
    double integral = 0;
    for (int ti = 0; ti < kThetaBins; ++ti)
        for (int pi = 0; pi < kPhiBins; ++pi) {
            const double e = integrate_bin(bsdf, wo, ti, pi);
            integral += e;
            expected[size_t(ti * kPhiBins + pi)] = e * samples;
        }
    // Pool bins with small expectations (the chi-square approximation needs >= 5 per bin).
    double chi2 = 0, pooled_obs = 0, pooled_exp = 0;
    int dof = -1;
    for (size_t i = 0; i < observed.size(); ++i) {
        if (expected[i] < 5) {
            pooled_obs += observed[i];
            pooled_exp += expected[i];
            continue;
        }
        chi2 += (observed[i] - expected[i]) * (observed[i] - expected[i]) / expected[i];
        ++dof;
    }
    if (pooled_exp >= 5) {
        chi2 += (pooled_obs - pooled_exp) * (pooled_obs - pooled_exp) / pooled_exp;
        ++dof;
    } else {
        EXPECT_LT(pooled_obs, 5 + 5 * pooled_exp) << "samples where the pdf is ~0";
    }
    return {gamma_q(dof / 2.0, chi2 / 2.0), integral, double(accepted) / samples};
}

struct Case {
    std::string name;
    Bsdf bsdf;
    float theta_o;
};

std::vector<Case> cases() {
    return {
        {"lambert", Bsdf::lambert(vec3(0.8f)), 30},
        {"gltf_dielectric_r0.5", Bsdf::metallic_roughness(vec3(0.6f, 0.3f, 0.2f), 0.0f, 0.5f), 20},
        {"gltf_metal_r0.3", Bsdf::metallic_roughness(vec3(0.9f, 0.7f, 0.4f), 1.0f, 0.3f), 45},
        {"gltf_half_metal_r0.8", Bsdf::metallic_roughness(vec3(0.5f), 0.5f, 0.8f), 70},
        {"rough_glass_outside", Bsdf::dielectric(1.5f, 0.5f), 35},
        {"rough_glass_inside", Bsdf::dielectric(1.5f, 0.6f), 160},
        {"rough_water", Bsdf::dielectric(1.33f, 0.45f), 10},
    };
}

TEST(Bsdf, SamplingMatchesPdfByChiSquare) {
    const std::vector<Case> all = cases();
    // Šidák-style correction for several tests at a 1% overall significance.
    const double significance = 1.0 - std::pow(0.99, 1.0 / double(all.size()));
    uint32_t seed = 7;
    for (const Case& c : all) {
        const ChiSquareResult r = chi_square(c.bsdf, outgoing(c.theta_o), 200000, seed++);
        EXPECT_GT(r.p_value, significance) << c.name;
        // The density integrates to the fraction of samples it accepts (1 unless a sampled
        // microfacet reflects below the surface), and never above 1.
        EXPECT_LE(r.pdf_integral, 1.005) << c.name;
        EXPECT_NEAR(r.pdf_integral, r.accepted_fraction, 0.01) << c.name;
    }
}

TEST(Bsdf, SampleWeightsAverageToTheIntegratedReflectanceInEveryChannel) {
    // E[f·|cos θi| / pdf] over sample() (a failed sample contributes 0) is the directional
    // reflectance ∫ f·|cos θi| dωi, channel by channel: sampling and evaluation agree on every
    // colour channel and on every lobe (diffuse, specular, transmission), not only on red.
    const int n = 200000;
    uint32_t seed = 21;
    for (const Case& c : cases()) {
        const vec3 wo = outgoing(c.theta_o);
        std::mt19937 rng(seed++);
        std::uniform_real_distribution<float> uni(0.0f, 1.0f);
        double sum[3] = {0, 0, 0}, sum_sq[3] = {0, 0, 0};
        for (int i = 0; i < n; ++i) {
            BsdfSample s;
            const float uc = uni(rng);
            const vec2 u(uni(rng), uni(rng));
            if (!c.bsdf.sample(wo, uc, u, s) || !(s.pdf > 0)) continue;
            for (int ch = 0; ch < 3; ++ch) {
                const double w = double(s.f[ch]) * std::abs(double(s.wi.z)) / double(s.pdf);
                sum[ch] += w;
                sum_sq[ch] += w * w;
            }
        }
        // The reflectance by a midpoint rule over the whole sphere (fine enough for the
        // narrowest lobe here, GGX alpha 0.09).
        const int nt = 600, np = 1200;
        const double dt = double(kPi) / nt, dp = 2 * double(kPi) / np;
        double integral[3] = {0, 0, 0};
        for (int a = 0; a < nt; ++a)
            for (int b = 0; b < np; ++b) {
                const double theta = (a + 0.5) * dt, phi = (b + 0.5) * dp;
                const vec3 wi = direction(float(theta), float(phi));
                const vec3 f = c.bsdf.eval(wo, wi);
                for (int ch = 0; ch < 3; ++ch)
                    integral[ch] +=
                        double(f[ch]) * std::abs(std::cos(theta)) * std::sin(theta) * dt * dp;
            }
        for (int ch = 0; ch < 3; ++ch) {
            const double mean = sum[ch] / n;
            const double stderr_mean = std::sqrt(std::max(0.0, sum_sq[ch] / n - mean * mean) / n);
            EXPECT_NEAR(mean, integral[ch], 5 * stderr_mean + 0.005 * integral[ch] + 1e-4)
                << c.name << " channel " << ch;
        }
    }
}

TEST(Bsdf, PdfIntegratesToOneOrToTheAcceptedFraction) {
    // Lambert's density integrates to exactly 1. Microfacet lobes lose the samples whose
    // microfacet sends them below (or, refracting, above) the surface: there the density must
    // integrate to the fraction of sample() calls that succeed, measured independently.
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> uni(0.0f, 1.0f);
    for (const Bsdf& b : {Bsdf::lambert(vec3(0.5f)), Bsdf::dielectric(1.5f, 0.5f), Bsdf::dielectric(1.33f, 0.4f),
                          Bsdf::metallic_roughness(vec3(0.7f), 1.0f, 0.5f)})
        for (float theta : {5.0f, 45.0f, 80.0f}) {
            double integral = 0;
            for (int ti = 0; ti < kThetaBins; ++ti)
                for (int pi = 0; pi < kPhiBins; ++pi) integral += integrate_bin(b, outgoing(theta), ti, pi, 60);
            const int n = 400000;
            int accepted = 0;
            BsdfSample s;
            for (int i = 0; i < n; ++i) accepted += b.sample(outgoing(theta), uni(rng), vec2(uni(rng), uni(rng)), s);
            EXPECT_NEAR(integral, double(accepted) / n, 0.004) << "theta " << theta;
            if (b.kind() == Bsdf::Kind::Lambert) {
                EXPECT_NEAR(integral, 1.0, 0.002);
            }
        }
}

TEST(Bsdf, Reciprocity) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> uni(0.0f, 1.0f);
    auto upper = [&] { return direction(std::acos(uni(rng)), 2 * kPi * uni(rng)); };
    for (const Bsdf& b : {Bsdf::lambert(vec3(0.3f, 0.5f, 0.7f)), Bsdf::metallic_roughness(vec3(0.8f), 0.0f, 0.4f),
                          Bsdf::metallic_roughness(vec3(0.9f, 0.6f, 0.3f), 1.0f, 0.6f), Bsdf::dielectric(1.5f, 0.4f)})
        for (int i = 0; i < 200; ++i) {
            const vec3 a = upper(), c = upper();
            const vec3 f1 = b.eval(a, c), f2 = b.eval(c, a);
            for (int ch = 0; ch < 3; ++ch)
                EXPECT_NEAR(f1[ch], f2[ch], 1e-4f * std::max(1.0f, f1[ch])) << "channel " << ch;
        }
    // Refraction carries radiance: f(inside → outside) = η² f(outside → inside).
    const float eta = 1.5f;
    const Bsdf glass = Bsdf::dielectric(eta, 0.5f);
    int nonzero = 0;
    for (int i = 0; i < 200; ++i) {
        const vec3 out = upper();
        vec3 in = upper();
        in.z = -in.z;
        const vec3 f_out_in = glass.eval(out, in), f_in_out = glass.eval(in, out);
        if (f_out_in.x > 0) ++nonzero;
        for (int ch = 0; ch < 3; ++ch)
            EXPECT_NEAR(f_in_out[ch], eta * eta * f_out_in[ch],
                        1e-3f * std::max(1.0f, f_in_out[ch]))
                << "channel " << ch;
    }
    EXPECT_GT(nonzero, 30);
}

TEST(Bsdf, GgxVisibleNormalsIntegrateToOne) {
    // ∫ G1(wo) max(0, wo·wm) D(wm) / cos θo dwm = 1 for every wo (Heitz 2014): D and G1 agree.
    for (float alpha : {0.05f, 0.3f, 1.0f})
        for (float theta : {0.0f, 40.0f, 75.0f}) {
            const Ggx ggx(alpha);
            const vec3 wo = outgoing(theta);
            const int nt = 2000, np = 200;
            double sum = 0;
            for (int a = 0; a < nt; ++a)
                for (int b = 0; b < np; ++b) {
                    const double t = (a + 0.5) * (double(kPi) / 2) / nt, p = (b + 0.5) * 2 * double(kPi) / np;
                    const vec3 wm = direction(float(t), float(p));
                    if (glm::dot(wo, wm) <= 0) continue;
                    sum += double(ggx.d_visible(wo, wm)) * std::sin(t) * (double(kPi) / 2 / nt) * (2 * double(kPi) / np);
                }
            EXPECT_NEAR(sum, 1.0, 0.01) << "alpha " << alpha << " theta " << theta;
        }
}

TEST(Bsdf, SmoothDielectricSplitsByFresnel) {
    const Bsdf glass = Bsdf::dielectric(1.5f, 0.0f);
    EXPECT_TRUE(glass.is_delta());
    // Normal incidence: R = ((1.5 - 1) / (1.5 + 1))² = 0.04.
    BsdfSample s;
    ASSERT_TRUE(glass.sample(vec3(0, 0, 1), 0.01f, vec2(0.5f), s));
    EXPECT_FALSE(s.is_transmission);
    EXPECT_NEAR(s.pdf, 0.04f, 1e-5f);
    ASSERT_TRUE(glass.sample(vec3(0, 0, 1), 0.5f, vec2(0.5f), s));
    EXPECT_TRUE(s.is_transmission);
    EXPECT_NEAR(s.pdf, 0.96f, 1e-5f);
    EXPECT_NEAR(s.wi.z, -1.0f, 1e-6f);
    // Snell: sin θt = sin θi / 1.5 for 60° incidence.
    const vec3 wo = outgoing(60);
    ASSERT_TRUE(glass.sample(wo, 0.99f, vec2(0.5f), s));
    ASSERT_TRUE(s.is_transmission);
    EXPECT_NEAR(std::sqrt(s.wi.x * s.wi.x + s.wi.y * s.wi.y), std::sin(60.0f * kPi / 180.0f) / 1.5f, 1e-5f);
    // Beyond the critical angle from inside: total internal reflection.
    ASSERT_TRUE(glass.sample(vec3(std::sin(1.0f), 0, -std::cos(1.0f)), 0.99f, vec2(0.5f), s));
    EXPECT_FALSE(s.is_transmission);
    EXPECT_NEAR(s.pdf, 1.0f, 1e-6f);
}

}  // namespace
}  // namespace mstamp::render

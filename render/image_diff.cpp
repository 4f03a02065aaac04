// FLIP from the paper's description: colour pipeline (CSF filtering in YCxCz, Hunt-adjusted
// HyAB distance, error redistribution) and feature pipeline (edges and points on luminance).
#include "render/image_diff.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "render/math.h"

namespace mstamp::render {

namespace {

struct Rgb {
    float r, g, b;
};

// Linear sRGB (D65) ↔ XYZ.
vec3 linrgb_to_xyz(const vec3& c) {
    return vec3(0.4124564f * c.x + 0.3575761f * c.y + 0.1804375f * c.z,
                0.2126729f * c.x + 0.7151522f * c.y + 0.0721750f * c.z,
                0.0193339f * c.x + 0.1191920f * c.y + 0.9503041f * c.z);
}
vec3 xyz_to_linrgb(const vec3& c) {
    return vec3(3.2404542f * c.x - 1.5371385f * c.y - 0.4985314f * c.z,
                -0.9692660f * c.x + 1.8760108f * c.y + 0.0415560f * c.z,
                0.0556434f * c.x - 0.2040259f * c.y + 1.0572252f * c.z);
}
const vec3 kWhite = linrgb_to_xyz(vec3(1.0f));  // the reference illuminant

vec3 xyz_to_ycxcz(const vec3& c) {
    const vec3 n = c / kWhite;
    return vec3(116.0f * n.y - 16.0f, 500.0f * (n.x - n.y), 200.0f * (n.y - n.z));
}
vec3 ycxcz_to_xyz(const vec3& c) {
    const float y = (c.x + 16.0f) / 116.0f;
    const float x = c.y / 500.0f + y;
    const float z = y - c.z / 200.0f;
    return vec3(x, y, z) * kWhite;
}
vec3 xyz_to_lab(const vec3& c) {
    const vec3 n = c / kWhite;
    const float delta = 6.0f / 29.0f;
    auto f = [delta](float t) {
        return t > delta * delta * delta ? std::cbrt(t) : t / (3.0f * delta * delta) + 4.0f / 29.0f;
    };
    const float fx = f(n.x), fy = f(n.y), fz = f(n.z);
    return vec3(116.0f * fy - 16.0f, 500.0f * (fx - fy), 200.0f * (fy - fz));
}
// Hunt effect: chroma scaled by lightness.
vec3 hunt(const vec3& lab) { return vec3(lab.x, 0.01f * lab.x * lab.y, 0.01f * lab.x * lab.z); }
float hyab(const vec3& a, const vec3& b) {
    const vec3 d = a - b;
    return std::abs(d.x) + std::sqrt(d.y * d.y + d.z * d.z);
}

// Mirror-extend index i into [0, n).
int mirror(int i, int n) {
    while (i < 0 || i >= n) i = i < 0 ? -i - 1 : 2 * n - i - 1;
    return i;
}

// Separable convolution of one channel (w × h) with kernels kx (along x) and ky (along y).
std::vector<float> convolve(const std::vector<float>& src, int w, int h, const std::vector<float>& kx,
                            const std::vector<float>& ky) {
    const int rx = int(kx.size() / 2), ry = int(ky.size() / 2);
    std::vector<float> tmp(src.size()), dst(src.size());
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            float s = 0;
            for (int k = -rx; k <= rx; ++k) s += kx[size_t(k + rx)] * src[size_t(y) * size_t(w) + size_t(mirror(x + k, w))];
            tmp[size_t(y) * size_t(w) + size_t(x)] = s;
        }
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            float s = 0;
            for (int k = -ry; k <= ry; ++k) s += ky[size_t(k + ry)] * tmp[size_t(mirror(y + k, h)) * size_t(w) + size_t(x)];
            dst[size_t(y) * size_t(w) + size_t(x)] = s;
        }
    return dst;
}

// The contrast sensitivity filter of one opponent channel: a sum of two Gaussians
// a_i sqrt(π/b_i) exp(-π² r² / b_i) (r in degrees), normalised to unit sum; each term is
// separable, so the filter is applied as a sum of separable convolutions.
std::vector<float> csf_filter(const std::vector<float>& channel, int w, int h, float a1, float b1, float a2, float b2,
                              float ppd) {
    const float max_b = 0.04f;  // largest scale parameter over all three channels (the paper's)
    const int radius = int(std::ceil(3.0f * std::sqrt(max_b / (2.0f * kPi * kPi)) * ppd));
    const float dx = 1.0f / ppd;
    std::vector<float> g1(size_t(2 * radius + 1)), g2(g1.size());
    for (int i = -radius; i <= radius; ++i) {
        const float x2 = sqr(float(i) * dx);
        g1[size_t(i + radius)] = std::exp(-kPi * kPi * x2 / b1);
        g2[size_t(i + radius)] = std::exp(-kPi * kPi * x2 / b2);
    }
    // 2D kernel = c1 g1(x) g1(y) + c2 g2(x) g2(y), normalised over the full square.
    double s1 = 0, s2 = 0;
    for (float v : g1) s1 += double(v);
    for (float v : g2) s2 += double(v);
    const double c1 = double(a1) * std::sqrt(double(kPi) / double(b1));
    const double c2 = double(a2) * std::sqrt(double(kPi) / double(b2));
    const double total = c1 * s1 * s1 + c2 * s2 * s2;
    std::vector<float> out = convolve(channel, w, h, g1, g1);
    const float w1 = float(c1 / total);
    for (float& v : out) v *= w1;
    if (a2 != 0) {
        const std::vector<float> second = convolve(channel, w, h, g2, g2);
        const float w2 = float(c2 / total);
        for (size_t i = 0; i < out.size(); ++i) out[i] += w2 * second[i];
    }
    return out;
}

// Edge (first derivative) and point (second derivative) responses of luminance, as the
// magnitude of the x and y responses of Gaussian-derivative kernels whose positive and
// negative weights each sum to ±1.
struct Features {
    std::vector<float> edges, points;
};

Features feature_detection(const std::vector<float>& y, int w, int h, float ppd) {
    const float sd = 0.5f * 0.082f * ppd;
    const int radius = int(std::ceil(3.0f * sd));
    const int n = 2 * radius + 1;
    std::vector<float> gauss(static_cast<size_t>(n)), d1(gauss.size()), d2(gauss.size());
    for (int i = -radius; i <= radius; ++i) {
        const float x = float(i);
        const float g = std::exp(-x * x / (2.0f * sd * sd));
        gauss[size_t(i + radius)] = g;
        d1[size_t(i + radius)] = -x * g;
        d2[size_t(i + radius)] = (x * x / (sd * sd) - 1.0f) * g;
    }
    // The 2D kernels are separable: derivative along one axis × Gaussian along the other. The
    // positive/negative normalisation of the 2D kernel divides by sums of the 2D weights.
    auto normalise = [&](std::vector<float> d) {
        double pos = 0, neg = 0, gs = 0;
        for (float v : d) (v > 0 ? pos : neg) += double(v);
        for (float v : gauss) gs += double(v);
        for (float& v : d) v = float(double(v) / ((v > 0 ? pos : -neg) * gs));
        return d;
    };
    const std::vector<float> e = normalise(d1), p = normalise(d2);
    const std::vector<float> ex = convolve(y, w, h, e, gauss), ey = convolve(y, w, h, gauss, e);
    const std::vector<float> px = convolve(y, w, h, p, gauss), py = convolve(y, w, h, gauss, p);
    Features f;
    f.edges.resize(y.size());
    f.points.resize(y.size());
    for (size_t i = 0; i < y.size(); ++i) {
        f.edges[i] = std::hypot(ex[i], ey[i]);
        f.points[i] = std::hypot(px[i], py[i]);
    }
    return f;
}

struct Prepared {
    std::vector<vec3> lab;   // Hunt-adjusted L*a*b* of the CSF-filtered image
    std::vector<float> y;    // normalised luminance for the feature pipeline
};

Prepared prepare(const std::vector<float>& rgb, int w, int h, float ppd) {
    const size_t n = size_t(w) * size_t(h);
    std::vector<float> c[3];
    for (auto& v : c) v.resize(n);
    Prepared out;
    out.y.resize(n);
    for (size_t i = 0; i < n; ++i) {
        vec3 lin(rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2]);
        for (int k = 0; k < 3; ++k) lin[k] = std::isfinite(lin[k]) ? std::clamp(lin[k], 0.0f, 1.0f) : 0.0f;
        const vec3 o = xyz_to_ycxcz(linrgb_to_xyz(lin));
        for (int k = 0; k < 3; ++k) c[k][i] = o[k];
        out.y[i] = (o.x + 16.0f) / 116.0f;
    }
    const std::vector<float> fa = csf_filter(c[0], w, h, 1.0f, 0.0047f, 0.0f, 1e-5f, ppd);
    const std::vector<float> frg = csf_filter(c[1], w, h, 1.0f, 0.0053f, 0.0f, 1e-5f, ppd);
    const std::vector<float> fby = csf_filter(c[2], w, h, 34.1f, 0.04f, 13.5f, 0.025f, ppd);
    out.lab.resize(n);
    for (size_t i = 0; i < n; ++i) {
        vec3 lin = xyz_to_linrgb(ycxcz_to_xyz(vec3(fa[i], frg[i], fby[i])));
        lin = glm::clamp(lin, vec3(0.0f), vec3(1.0f));
        out.lab[i] = hunt(xyz_to_lab(linrgb_to_xyz(lin)));
    }
    return out;
}

}  // namespace

std::vector<float> flip_error_map(const std::vector<float>& reference, const std::vector<float>& test, int w, int h,
                                  const FlipOptions& options) {
    const size_t n = size_t(w) * size_t(h);
    if (reference.size() != 3 * n || test.size() != 3 * n) throw Error("flip", "images differ in size");
    const float ppd = options.pixels_per_degree;
    const Prepared a = prepare(reference, w, h, ppd);
    const Prepared b = prepare(test, w, h, ppd);
    const Features fa = feature_detection(a.y, w, h, ppd);
    const Features fb = feature_detection(b.y, w, h, ppd);

    constexpr float qc = 0.7f, pc = 0.4f, pt = 0.95f, qf = 0.5f;
    const vec3 green = hunt(xyz_to_lab(linrgb_to_xyz(vec3(0, 1, 0))));
    const vec3 blue = hunt(xyz_to_lab(linrgb_to_xyz(vec3(0, 0, 1))));
    const float cmax = std::pow(hyab(green, blue), qc);
    const float pccmax = pc * cmax;
    std::vector<float> error(n);
    for (size_t i = 0; i < n; ++i) {
        const float de = std::pow(hyab(a.lab[i], b.lab[i]), qc);
        // Small colour differences are compressed into [0, pt), large ones into [pt, 1].
        const float dc = de < pccmax ? pt / pccmax * de : pt + (de - pccmax) / (cmax - pccmax) * (1.0f - pt);
        const float de_edge = std::abs(fa.edges[i] - fb.edges[i]);
        const float de_point = std::abs(fa.points[i] - fb.points[i]);
        const float df = std::pow(std::max(de_edge, de_point) / std::sqrt(2.0f), qf);
        error[i] = std::clamp(std::pow(dc, 1.0f - df), 0.0f, 1.0f);
    }
    return error;
}

std::vector<float> select_channels(const Image& image, const std::vector<std::string>& channels,
                                   const std::string& where) {
    std::vector<int> idx;
    for (const std::string& c : channels) {
        const int i = image.channel(c);
        if (i < 0) {
            std::string have;
            for (const std::string& h : image.channels) have += (have.empty() ? "" : " ") + h;
            throw Error(where, "has no channel '" + c + "' (channels: " + have + ")");
        }
        idx.push_back(i);
    }
    const size_t n = size_t(image.width) * size_t(image.height);
    std::vector<float> out(n * idx.size());
    for (size_t p = 0; p < n; ++p)
        for (size_t k = 0; k < idx.size(); ++k)
            out[p * idx.size() + k] = image.pixels[p * image.channels.size() + size_t(idx[k])];
    return out;
}

double rmse(const std::vector<float>& a, const std::vector<float>& b) {
    double sum = 0;
    for (size_t i = 0; i < a.size(); ++i) {
        if (a[i] == b[i]) continue;  // also equal infinities
        const double d = double(a[i]) - double(b[i]);
        sum += std::isfinite(d) ? d * d : 1e30;
    }
    return a.empty() ? 0.0 : std::sqrt(sum / double(a.size()));
}

double psnr(const std::vector<float>& a, const std::vector<float>& b) {
    const double e = rmse(a, b);
    return e == 0 ? std::numeric_limits<double>::infinity() : -20.0 * std::log10(e);
}

Image error_heatmap(const std::vector<float>& errors, int width, int height) {
    // Control points of a magma-like perceptual ramp (black → purple → orange → pale yellow).
    static const vec3 ramp[] = {{0.001f, 0.000f, 0.014f}, {0.231f, 0.059f, 0.439f}, {0.549f, 0.161f, 0.506f},
                                {0.871f, 0.288f, 0.409f}, {0.996f, 0.624f, 0.427f}, {0.987f, 0.991f, 0.750f}};
    constexpr int kSegments = 5;
    Image image;
    image.width = width;
    image.height = height;
    image.channels = {"R", "G", "B"};
    image.pixels.resize(errors.size() * 3);
    for (size_t i = 0; i < errors.size(); ++i) {
        const float e = std::clamp(errors[i], 0.0f, 1.0f) * kSegments;
        const int k = std::min(kSegments - 1, int(e));
        const vec3 srgb = ramp[k] + (ramp[k + 1] - ramp[k]) * (e - float(k));
        for (int c = 0; c < 3; ++c) image.pixels[3 * i + size_t(c)] = srgb_to_linear(srgb[c]);
    }
    return image;
}

}  // namespace mstamp::render

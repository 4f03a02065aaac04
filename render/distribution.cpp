// Piecewise-constant distributions: CDF inversion by binary search.
#include "render/distribution.h"

#include <algorithm>

namespace mstamp::render {

Distribution1D::Distribution1D(std::vector<float> weights) : m_func(std::move(weights)) {
    const size_t n = m_func.size();
    m_cdf.assign(n + 1, 0.0);
    for (size_t i = 0; i < n; ++i) m_cdf[i + 1] = m_cdf[i] + double(std::max(0.0f, m_func[i])) / double(n);
    m_integral = float(m_cdf[n]);
    if (m_cdf[n] == 0) {
        // All zero: fall back to uniform so sampling stays defined.
        for (size_t i = 0; i <= n; ++i) m_cdf[i] = double(i) / double(n);
        std::fill(m_func.begin(), m_func.end(), 1.0f);
        m_integral = 0;
    } else {
        for (size_t i = 0; i <= n; ++i) m_cdf[i] /= m_cdf[n];
    }
}

float Distribution1D::sample_continuous(float u, float& pdf, size_t& index) const {
    const size_t n = m_func.size();
    const auto it = std::upper_bound(m_cdf.begin(), m_cdf.end(), double(u));
    index = std::min(n - 1, size_t(std::max<ptrdiff_t>(0, it - m_cdf.begin() - 1)));
    const double width = m_cdf[index + 1] - m_cdf[index];
    double du = double(u) - m_cdf[index];
    if (width > 0) du /= width;
    pdf = float(width * double(n));
    return std::min(float((double(index) + du) / double(n)), 0.99999994f);
}

size_t Distribution1D::sample_discrete(float u, float& probability) const {
    float pdf;
    size_t index;
    sample_continuous(u, pdf, index);
    probability = discrete_probability(index);
    return index;
}

float Distribution1D::discrete_probability(size_t i) const { return float(m_cdf[i + 1] - m_cdf[i]); }

float Distribution1D::density(float x) const {
    const size_t n = m_func.size();
    const size_t i = std::min(n - 1, size_t(std::max(0.0f, x) * float(n)));
    return discrete_probability(i) * float(n);
}

Distribution2D::Distribution2D(const std::vector<float>& weights, int nu, int nv) {
    std::vector<float> marginal(static_cast<size_t>(nv));
    m_conditional.reserve(size_t(nv));
    for (int v = 0; v < nv; ++v) {
        std::vector<float> row(weights.begin() + ptrdiff_t(v) * nu, weights.begin() + ptrdiff_t(v + 1) * nu);
        double sum = 0;
        for (float w : row) sum += double(std::max(0.0f, w));
        marginal[size_t(v)] = float(sum / double(nu));
        m_conditional.emplace_back(std::move(row));
    }
    m_marginal = Distribution1D(std::move(marginal));
}

vec2 Distribution2D::sample(const vec2& u, float& pdf) const {
    float pdf_v, pdf_u;
    size_t v, iu;
    const float y = m_marginal.sample_continuous(u.y, pdf_v, v);
    const float x = m_conditional[v].sample_continuous(u.x, pdf_u, iu);
    pdf = pdf_v * pdf_u;
    return vec2(x, y);
}

float Distribution2D::density(const vec2& p) const {
    const size_t nv = m_conditional.size();
    const size_t v = std::min(nv - 1, size_t(std::max(0.0f, p.y) * float(nv)));
    return m_marginal.density(p.y) * m_conditional[v].density(p.x);
}

}  // namespace mstamp::render

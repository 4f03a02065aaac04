// Piecewise-constant 1D and 2D distributions for importance sampling (lights, environment).
#pragma once

#include <vector>

#include "render/math.h"

namespace mstamp::render {

/// A piecewise-constant density on [0, 1) proportional to non-negative `weights`.
class Distribution1D {
public:
    Distribution1D() = default;
    explicit Distribution1D(std::vector<float> weights);
    size_t size() const { return m_func.size(); }
    float integral() const { return m_integral; }
    /// Samples a continuous x in [0,1); `pdf` is its density, `index` its bin.
    float sample_continuous(float u, float& pdf, size_t& index) const;
    /// Samples a bin with probability weight/sum.
    size_t sample_discrete(float u, float& probability) const;
    float discrete_probability(size_t i) const;
    float density(float x) const;

private:
    std::vector<float> m_func;
    std::vector<double> m_cdf;
    float m_integral = 0;
};

/// A piecewise-constant density on [0,1)² from a row-major nu × nv grid of weights.
class Distribution2D {
public:
    Distribution2D() = default;
    Distribution2D(const std::vector<float>& weights, int nu, int nv);
    vec2 sample(const vec2& u, float& pdf) const;
    float density(const vec2& p) const;

private:
    std::vector<Distribution1D> m_conditional;
    Distribution1D m_marginal;
};

}  // namespace mstamp::render

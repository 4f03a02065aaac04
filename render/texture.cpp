// Texture loading and bilinear lookups.
#include "render/texture.h"

#include <algorithm>

#include <glm/vec4.hpp>

#include "core/error.h"
#include "render/image_io.h"

namespace mstamp::render {

Texture::Texture(const std::string& path, bool is_srgb) {
    const Image image = read_image(path);
    m_width = image.width;
    m_height = image.height;
    const int n = image.channel_count();
    const bool decode = is_srgb && !image.is_float_source;
    m_texels.resize(size_t(m_width) * size_t(m_height));
    for (int y = 0; y < m_height; ++y)
        for (int x = 0; x < m_width; ++x) {
            glm::vec4 t(0, 0, 0, 1);
            for (int c = 0; c < std::min(n, 4); ++c) t[c] = image.at(x, y, c);
            if (n == 1) t = glm::vec4(t.x, t.x, t.x, 1);
            if (n == 2) t = glm::vec4(t.x, t.x, t.x, t.y);
            if (decode)
                for (int c = 0; c < 3; ++c) t[c] = srgb_to_linear(t[c]);
            m_texels[size_t(y) * size_t(m_width) + size_t(x)] = t;
        }
}

Texture::Texture(int width, int height, std::vector<glm::vec4> texels)
    : m_width(width), m_height(height), m_texels(std::move(texels)) {
    if (width <= 0 || height <= 0 || m_texels.size() != size_t(width) * size_t(height))
        throw Error("texture", "texel count does not match " + std::to_string(width) + "x" + std::to_string(height));
}

glm::vec4 Texture::lookup(const vec2& uv, bool clamp_v) const {
    const float fx = uv.x * float(m_width) - 0.5f;
    const float fy = uv.y * float(m_height) - 0.5f;
    const float x0f = std::floor(fx), y0f = std::floor(fy);
    const float tx = fx - x0f, ty = fy - y0f;
    auto wrap = [](int i, int n) {
        const int m = i % n;
        return m < 0 ? m + n : m;
    };
    const int x0 = wrap(int(x0f), m_width), x1 = wrap(int(x0f) + 1, m_width);
    const int y0 = clamp_v ? std::clamp(int(y0f), 0, m_height - 1) : wrap(int(y0f), m_height);
    const int y1 = clamp_v ? std::clamp(int(y0f) + 1, 0, m_height - 1) : wrap(int(y0f) + 1, m_height);
    auto at = [&](int x, int y) { return m_texels[size_t(y) * size_t(m_width) + size_t(x)]; };
    return (1 - ty) * ((1 - tx) * at(x0, y0) + tx * at(x1, y0)) + ty * ((1 - tx) * at(x0, y1) + tx * at(x1, y1));
}

const Texture* TextureCache::add(const std::string& path, bool is_srgb, std::unique_ptr<Texture> texture) {
    const std::string key = (is_srgb ? "s:" : "l:") + path;
    std::unique_ptr<Texture>& slot = m_textures[key];
    slot = std::move(texture);
    return slot.get();
}

const Texture* TextureCache::get(const std::string& path, bool is_srgb, const std::string& where) {
    const std::string key = (is_srgb ? "s:" : "l:") + path;
    auto it = m_textures.find(key);
    if (it != m_textures.end()) return it->second.get();
    try {
        auto texture = std::make_unique<Texture>(path, is_srgb);
        return m_textures.emplace(key, std::move(texture)).first->second.get();
    } catch (const Error& e) {
        rethrow_with_context(e, where);
    }
}

}  // namespace mstamp::render

// Image textures with bilinear filtered lookups (loaded through OpenImageIO).
#pragma once

#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include <glm/vec4.hpp>

#include "render/math.h"

namespace mstamp::render {

/// An RGBA float texture in linear colour, repeated outside [0,1]². v = 0 is the top row
/// (glTF convention). Integer files read as sRGB when `is_srgb` is set; float files are linear.
class Texture {
public:
    /// Throws mstamp::Error naming `path` when the file is missing or unreadable.
    Texture(const std::string& path, bool is_srgb);
    /// A texture from linear RGBA pixels (row-major, top row first).
    Texture(int width, int height, std::vector<glm::vec4> texels);

    /// Bilinear lookup at uv; u always wraps, v wraps too unless `clamp_v` (a latitude-longitude
    /// map, whose rows do not continue across the poles).
    glm::vec4 lookup(const vec2& uv, bool clamp_v = false) const;
    int width() const { return m_width; }
    int height() const { return m_height; }
    const std::vector<glm::vec4>& texels() const { return m_texels; }

private:
    int m_width = 0, m_height = 0;
    std::vector<glm::vec4> m_texels;
};

/// Textures loaded once per (path, colour space) and shared by materials.
class TextureCache {
public:
    /// The texture for `path`; `where` locates the reference in error messages.
    const Texture* get(const std::string& path, bool is_srgb, const std::string& where);
    /// Stores a texture made in memory under `path` (an invented name such as
    /// "fish.glb#image/0") so that materials naming that path with this colour space use it.
    const Texture* add(const std::string& path, bool is_srgb, std::unique_ptr<Texture> texture);

private:
    std::unordered_map<std::string, std::unique_ptr<Texture>> m_textures;
};

}  // namespace mstamp::render

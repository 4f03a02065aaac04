// Light sources: emissive triangles, suns with an angular size, and the environment.
#pragma once

#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "render/distribution.h"
#include "render/math.h"
#include "render/motion.h"
#include "render/scene_desc.h"
#include "render/texture.h"

namespace mstamp::render {

class Material;

/// A direction towards a light with the radiance arriving along it and the solid-angle density
/// of the sample (for delta lights `pdf` is 1 and `is_delta` set).
struct LightSample {
    vec3 wi{0.0f};
    vec3 radiance{0.0f};
    float pdf = 0;
    float distance = std::numeric_limits<float>::infinity();
    bool is_delta = false;
};

/// One emitting triangle. Its corners are in world space at shutter open (`p*`), and at
/// shutter close (`c*`) when it deforms; on an instance that moves they are in the
/// prototype's space and `motion` indexes the instance's shutter transforms.
struct EmissiveTriangle {
    vec3 p0, p1, p2;
    vec3 c0{0.0f}, c1{0.0f}, c2{0.0f};
    bool deforms = false;
    int motion = -1;
    vec2 uv0, uv1, uv2;
    vec3 normal;  ///< unit; the emitting side (at shutter open)
    float side = 1;  ///< the emitting side: +1 along cross(p1 − p0, p2 − p0) in the world, −1 against
    float area;   ///< at shutter open
    float opacity = 1;  ///< the instance's: a ray stops on it (and sees its light) this often
    const Material* material;
};

/// All emissive triangles as one light, sampled by area × emitted luminance (at shutter open:
/// the choice of triangle is fixed, its point is found at the ray's time).
class AreaLights {
public:
    /// `motions` are the shutter-open and -close transforms the triangles' `motion` index.
    explicit AreaLights(std::vector<EmissiveTriangle> triangles,
                        std::vector<std::pair<TrsTransform, TrsTransform>> motions = {});
    bool is_empty() const { return m_triangles.empty(); }
    bool sample(const vec3& p, float time, float u_select, const vec2& u, LightSample& out) const;
    /// Solid-angle density at `p` of sampling point `x` on triangle `index` at `time`.
    float pdf(size_t index, const vec3& p, const vec3& x, float time) const;
    size_t size() const { return m_triangles.size(); }

private:
    struct Placed {
        vec3 p0, p1, p2, normal;
        float area;
    };
    /// The triangle's corners, unit normal and area in the world at `time`.
    Placed place(const EmissiveTriangle& t, float time) const;

    std::vector<EmissiveTriangle> m_triangles;
    std::vector<std::pair<TrsTransform, TrsTransform>> m_motions;
    Distribution1D m_distribution;
};

/// A distant disk light (or a delta direction when its angular diameter is 0).
class SunLight {
public:
    /// Throws mstamp::Error at `where` for a zero direction, negative irradiance or a diameter
    /// outside [0, 90) degrees.
    SunLight(const SunDesc& desc, const std::string& where);
    bool sample(const vec2& u, LightSample& out) const;
    /// Radiance seen along `dir` (zero outside the disk or for a delta sun).
    vec3 radiance(const vec3& dir) const;
    float pdf(const vec3& dir) const;
    bool is_delta() const { return m_cos_max >= 1; }

private:
    vec3 m_to_sun;
    ShadingFrame m_frame;
    float m_cos_max;
    vec3 m_radiance;   ///< for a disk
    vec3 m_irradiance; ///< for a delta sun
};

/// Light from infinitely far: constant, procedural sky gradient or lat-long map, sampled by
/// luminance × sin θ over a lat-long grid (uniformly for a constant colour).
class EnvironmentLight {
public:
    /// Loads the map (throws mstamp::Error naming the file) and builds the sampling distribution.
    EnvironmentLight(const EnvironmentDesc& desc, const std::string& where);
    bool is_black() const { return m_desc.type == EnvironmentDesc::Type::None; }
    vec3 radiance(const vec3& dir) const;
    bool sample(const vec2& u, LightSample& out) const;
    float pdf(const vec3& dir) const;

    /// Lat-long mapping: u along azimuth from -x through +z, v from +y (0) to -y (1).
    static vec2 direction_to_uv(const vec3& dir);
    static vec3 uv_to_direction(const vec2& uv);

private:
    vec3 sky(const vec3& dir) const;
    float rotation_u() const;

    EnvironmentDesc m_desc;
    std::unique_ptr<Texture> m_map;
    Distribution2D m_distribution;
};

}  // namespace mstamp::render

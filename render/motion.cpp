// TRS decomposition and interpolation for motion blur.
#include "render/motion.h"

#include <cmath>

#include "core/error.h"

namespace mstamp::render {

TrsTransform decompose_trs(const glm::mat4& m, const std::string& where) {
    if (std::abs(m[0][3]) > 1e-6f || std::abs(m[1][3]) > 1e-6f || std::abs(m[2][3]) > 1e-6f ||
        std::abs(m[3][3] - 1.0f) > 1e-6f)
        throw Error(where, "motion blur needs affine transforms (bottom row 0 0 0 1)");
    TrsTransform trs;
    trs.translation = vec3(m[3]);
    vec3 c[3] = {vec3(m[0]), vec3(m[1]), vec3(m[2])};
    for (int i = 0; i < 3; ++i) {
        trs.scale[i] = glm::length(c[i]);
        if (!(trs.scale[i] > 0)) throw Error(where, "transform is singular");
        c[i] /= trs.scale[i];
    }
    for (int i = 0; i < 3; ++i)
        if (std::abs(glm::dot(c[i], c[(i + 1) % 3])) > 1e-3f)
            throw Error(where, "motion blur needs scale-rotate-translate transforms, this one is skewed");
    if (glm::dot(glm::cross(c[0], c[1]), c[2]) < 0) {
        trs.scale.x = -trs.scale.x;
        c[0] = -c[0];
    }
    trs.rotation = glm::normalize(glm::quat_cast(glm::mat3(c[0], c[1], c[2])));
    return trs;
}

TrsTransform same_hemisphere(const TrsTransform& a, TrsTransform b) {
    if (glm::dot(a.rotation, b.rotation) < 0) b.rotation = -b.rotation;
    return b;
}

glm::mat4 interpolate_trs(const TrsTransform& a, const TrsTransform& b_in, float t) {
    const TrsTransform b = same_hemisphere(a, b_in);
    const vec3 s = glm::mix(a.scale, b.scale, t);
    const glm::quat q = glm::normalize(glm::slerp(a.rotation, b.rotation, t));
    const glm::mat3 r = glm::mat3_cast(q);
    glm::mat4 m(1.0f);
    for (int i = 0; i < 3; ++i) m[i] = glm::vec4(r[i] * s[i], 0.0f);
    m[3] = glm::vec4(glm::mix(a.translation, b.translation, t), 1.0f);
    return m;
}

}  // namespace mstamp::render

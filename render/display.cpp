// The built-in view (sRGB with a highlight shoulder) and the choice between it and OpenColorIO.
#include "render/display.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "render/image_io.h"

namespace mstamp::render {

namespace {

class BuiltinDisplay final : public DisplayTransform {
  public:
    void apply(float* rgb, size_t count) const override {
        for (size_t i = 0; i < 3 * count; ++i) rgb[i] = builtin_view(rgb[i]);
    }
    std::string name() const override {
        return "built-in (sRGB, highlight shoulder above 0.6 linear)";
    }
};

class SrgbDecoder final : public TextureDecoder {
  public:
    void decode(float* rgb, size_t count) const override {
        for (size_t i = 0; i < 3 * count; ++i) rgb[i] = srgb_to_linear(rgb[i]);
    }
};

}  // namespace

std::shared_ptr<const TextureDecoder> make_texture_decoder(const DisplayDesc& desc) {
    if (desc.texture_space.empty()) return std::make_shared<SrgbDecoder>();
    if (desc.config.empty())
        throw Error(desc.where,
                    "a texture colour space needs an OpenColorIO config (a path, or $OCIO)");
    return make_ocio_texture_decoder(desc);
}

float builtin_view(float x) {
    if (!(x > 0.0f)) return 0.0f;  // negative and NaN
    if (std::isinf(x)) return 1.0f;
    constexpr float k = kBuiltinKnee, room = 1.0f - kBuiltinKnee;
    const float s = x <= k ? x : k + room * (x - k) / ((x - k) + room);
    return std::clamp(linear_to_srgb(s), 0.0f, 1.0f);
}

std::unique_ptr<DisplayTransform> builtin_display() { return std::make_unique<BuiltinDisplay>(); }

std::unique_ptr<DisplayTransform> make_display(const DisplayDesc& desc) {
    if (desc.config.empty()) {
        if (!desc.display.empty() || !desc.view.empty())
            throw Error(desc.where,
                        "a display or view needs an OpenColorIO config (a path, or $OCIO)");
        return builtin_display();
    }
    return make_ocio_display(desc);
}

}  // namespace mstamp::render

// Scene-linear RGB to display code values for 8-bit outputs: the built-in view, or an
// OpenColorIO display/view. OpenColorIO itself stays inside render/ocio_display.cpp.
#pragma once

#include <cstddef>
#include <memory>
#include <string>

namespace mstamp::render {

/// Which view 8-bit outputs (contact sheets, heat maps) use.
struct DisplayDesc {
    /// An OpenColorIO config file; "$OCIO" reads the environment variable; empty: the built-in
    /// view.
    std::string config;
    std::string display;  ///< empty: the config's default display
    std::string view;     ///< empty: the display's default view
    std::string where;  ///< where it was given ("scene.json:/render/color", "--ocio"), for messages
    /// The config's colour space of 8-bit colour textures (base colour, emission); empty: sRGB by
    /// its formula (what glTF specifies for base colour textures).
    std::string texture_space;
};

/// A view transform from scene-linear Rec.709 RGB to display-encoded values. Immutable after
/// construction, so it can be applied from several threads at once.
class DisplayTransform {
  public:
    virtual ~DisplayTransform() = default;
    /// Maps `count` interleaved RGB triples in place; results are clamped to [0, 1].
    virtual void apply(float* rgb, size_t count) const = 0;
    /// "built-in (sRGB, shoulder above 0.6)" or "OCIO config.ocio: sRGB / Film".
    virtual std::string name() const = 0;
};

/// Decodes 8-bit colour texture values to scene-linear RGB. Immutable, so thread safe.
class TextureDecoder {
  public:
    virtual ~TextureDecoder() = default;
    /// Maps `count` interleaved RGB triples (values in [0, 1]) in place to scene-linear.
    virtual void decode(float* rgb, size_t count) const = 0;
};

/// The sRGB decoding when `desc.texture_space` is empty, else the OpenColorIO conversion from that
/// colour space of `desc.config` to its scene_linear role. Throws mstamp::Error at `desc.where`
/// for a config that cannot be read or an unknown colour space (listing the known ones).
std::shared_ptr<const TextureDecoder> make_texture_decoder(const DisplayDesc& desc);

/// make_texture_decoder for a texture space of an OpenColorIO config (render/ocio_display.cpp).
std::shared_ptr<const TextureDecoder> make_ocio_texture_decoder(const DisplayDesc& desc);

/// Linear values at or below this are encoded exactly as the plain sRGB curve does.
constexpr float kBuiltinKnee = 0.6f;

/// The built-in view on one linear value: the sRGB transfer function of
/// s(x) = x for x <= k, else k + (1 - k)·(x - k)/((x - k) + (1 - k)), k = kBuiltinKnee. s is
/// continuous with slope 1 at the knee, increasing, and tends to 1 without reaching it, so
/// highlights roll off instead of clipping; below the knee (about 80% of display white) it is
/// today's sRGB encoding. Negative and non-finite values give 0.
float builtin_view(float linear);

/// The built-in view as a transform.
std::unique_ptr<DisplayTransform> builtin_display();

/// The built-in view when `desc.config` is empty, else the OpenColorIO display/view of the
/// config, from the config's scene_linear role. Throws mstamp::Error at `desc.where` for a
/// config that cannot be read, an unset $OCIO, or an unknown display or view (listing the
/// known ones).
std::unique_ptr<DisplayTransform> make_display(const DisplayDesc& desc);

/// make_display for an OpenColorIO config (render/ocio_display.cpp).
std::unique_ptr<DisplayTransform> make_ocio_display(const DisplayDesc& desc);

}  // namespace mstamp::render

// OpenColorIO display/view transforms: the only file that includes OpenColorIO.
#include <OpenColorIO/OpenColorIO.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>

#include "core/error.h"
#include "render/display.h"

namespace OCIO = OCIO_NAMESPACE;

namespace mstamp::render {

namespace {

class OcioDisplay final : public DisplayTransform {
  public:
    OcioDisplay(OCIO::ConstCPUProcessorRcPtr cpu, std::string name)
        : m_cpu(std::move(cpu)), m_name(std::move(name)) {}

    void apply(float* rgb, size_t count) const override {
        // One row at a time keeps each PackedImageDesc small; OCIO's CPU processor is const and
        // thread safe.
        constexpr size_t kRow = 4096;
        for (size_t first = 0; first < count; first += kRow) {
            const size_t n = std::min(kRow, count - first);
            OCIO::PackedImageDesc image(rgb + 3 * first, long(n), 1, 3);
            m_cpu->apply(image);
        }
        for (size_t i = 0; i < 3 * count; ++i)
            rgb[i] = std::isfinite(rgb[i]) ? std::clamp(rgb[i], 0.0f, 1.0f) : 0.0f;
    }
    std::string name() const override { return m_name; }

  private:
    OCIO::ConstCPUProcessorRcPtr m_cpu;
    std::string m_name;
};

class OcioTextureDecoder final : public TextureDecoder {
  public:
    explicit OcioTextureDecoder(OCIO::ConstCPUProcessorRcPtr cpu) : m_cpu(std::move(cpu)) {}
    void decode(float* rgb, size_t count) const override {
        constexpr size_t kRow = 4096;
        for (size_t first = 0; first < count; first += kRow) {
            OCIO::PackedImageDesc image(rgb + 3 * first, long(std::min(kRow, count - first)), 1, 3);
            m_cpu->apply(image);
        }
    }

  private:
    OCIO::ConstCPUProcessorRcPtr m_cpu;
};

/// The config `desc` names ($OCIO resolved).
OCIO::ConstConfigRcPtr open_config(const DisplayDesc& desc, std::string* path);

std::string list_of(int count, const std::function<const char*(int)>& name) {
    std::string out;
    for (int i = 0; i < count; ++i) out += (i ? ", " : "") + std::string(name(i));
    return out.empty() ? "(none)" : out;
}

OCIO::ConstConfigRcPtr open_config(const DisplayDesc& desc, std::string* path) {
    *path = desc.config;
    if (*path == "$OCIO") {
        const char* env = std::getenv("OCIO");
        if (!env || !*env)
            throw Error(desc.where,
                        "the config is $OCIO, but the OCIO environment variable is not set");
        *path = env;
    }
    OCIO::ConstConfigRcPtr config = OCIO::Config::CreateFromFile(path->c_str());
    config->validate();
    return config;
}

}  // namespace

std::shared_ptr<const TextureDecoder> make_ocio_texture_decoder(const DisplayDesc& desc) {
    std::string path = desc.config;
    try {
        OCIO::ConstConfigRcPtr config = open_config(desc, &path);
        if (!config->getColorSpace(desc.texture_space.c_str()))
            throw Error(desc.where,
                        path + ": no colour space '" + desc.texture_space +
                            "'; colour spaces: " + list_of(config->getNumColorSpaces(), [&](int i) {
                                return config->getColorSpaceNameByIndex(i);
                            }));
        OCIO::ConstProcessorRcPtr processor =
            config->getProcessor(desc.texture_space.c_str(), OCIO::ROLE_SCENE_LINEAR);
        return std::make_shared<OcioTextureDecoder>(processor->getDefaultCPUProcessor());
    } catch (const OCIO::Exception& e) {
        throw Error(desc.where, path + ": " + e.what());
    }
}

std::unique_ptr<DisplayTransform> make_ocio_display(const DisplayDesc& desc) {
    std::string path = desc.config;
    try {
        OCIO::ConstConfigRcPtr config = open_config(desc, &path);
        std::string display = desc.display.empty() ? config->getDefaultDisplay() : desc.display;
        bool known = false;
        for (int i = 0; i < config->getNumDisplays(); ++i)
            known = known || display == config->getDisplay(i);
        if (!known)
            throw Error(desc.where, path + ": no display '" + display + "'; displays: " +
                                        list_of(config->getNumDisplays(),
                                                [&](int i) { return config->getDisplay(i); }));
        std::string view = desc.view.empty() ? config->getDefaultView(display.c_str()) : desc.view;
        known = false;
        const int views = config->getNumViews(display.c_str());
        for (int i = 0; i < views; ++i)
            known = known || view == config->getView(display.c_str(), i);
        if (!known)
            throw Error(desc.where, path + ": display '" + display + "' has no view '" + view +
                                        "'; views: " + list_of(views, [&](int i) {
                                            return config->getView(display.c_str(), i);
                                        }));
        OCIO::ConstProcessorRcPtr processor = config->getProcessor(
            OCIO::ROLE_SCENE_LINEAR, display.c_str(), view.c_str(), OCIO::TRANSFORM_DIR_FORWARD);
        return std::make_unique<OcioDisplay>(processor->getDefaultCPUProcessor(),
                                             "OCIO " + path + ": " + display + " / " + view);
    } catch (const OCIO::Exception& e) {
        throw Error(desc.where, path + ": " + e.what());
    }
}

}  // namespace mstamp::render

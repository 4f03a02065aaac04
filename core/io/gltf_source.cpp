// The glTF frame source: one posed mesh per frame of the chosen animation.
#include "core/io/gltf_source.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "core/io/gltf_asset.h"
#include "core/io/gltf_pose.h"

namespace mstamp::core {

namespace {

class GltfSource final : public FrameSource {
  public:
    GltfSource(const std::string& path, const std::string& clip, double fps)
        : m_path(path), m_fps(fps), m_poser(std::make_shared<const GltfAsset>(load_gltf(path))) {
        const GltfAsset& a = m_poser.asset();
        if (!clip.empty())
            m_animation = a.animation_index(clip);
        else if (!a.animations.empty())
            m_animation = 0;
        if (m_animation >= 0) {
            m_duration = a.animations[m_animation].duration;
            // A tiny epsilon keeps a duration that is an exact multiple of the frame time from
            // gaining a frame through rounding (1.0 s at 24 fps is 25 frames, not 26).
            m_last = int(std::ceil(m_duration * fps - 1e-6)) + 1;
        }
    }

    int first_frame() const override { return 1; }
    int last_frame() const override { return m_last; }
    std::vector<int> missing_frames() const override { return {}; }
    Frame read(int frame, Frame /*reuse: a pose is new memory*/) const override {
        const double t = std::clamp((frame - 1) / m_fps, 0.0, m_duration);
        Mesh mesh = m_poser.pose(m_animation, t);
        Frame f;
        f.frame = frame;
        f.positions = std::move(mesh.positions);
        f.normals = std::move(mesh.normals);
        f.triangles = std::move(mesh.triangles);
        f.validate(where(frame));
        return f;
    }
    std::string where(int frame) const override {
        return m_path + " (frame " + std::to_string(frame) + ")";
    }

  private:
    std::string m_path;
    double m_fps;
    GltfPoser m_poser;
    int m_animation = -1;
    double m_duration = 0.0;
    int m_last = 1;
};

}  // namespace

bool is_gltf_path(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    return ext == ".gltf" || ext == ".glb";
}

std::unique_ptr<FrameSource> open_gltf_source(const std::string& path, const std::string& clip,
                                              double fps) {
    if (!(fps > 0.0)) throw Error(path, "fps must be > 0");
    return std::make_unique<GltfSource>(path, clip, fps);
}

}  // namespace mstamp::core

// A brush backed by a glTF asset: its animations are the clips.
#pragma once

#include <memory>
#include <string>

#include "core/io/gltf_asset.h"
#include "core/io/gltf_pose.h"
#include "stamps/brush.h"

namespace mstamp::stamps {

/// A glTF brush. The frame comes from the rest pose; forward, up and pivot from the default
/// scene's extras when present, otherwise +Z, +Y and the origin. Errors name the file.
class GltfBrush final : public Brush {
  public:
    /// Loads `path` (.gltf/.glb); the brush is named after the file ("fish.glb").
    explicit GltfBrush(const std::string& path);
    /// Wraps an asset already in memory, named `name`.
    GltfBrush(std::shared_ptr<const core::GltfAsset> asset, const std::string& name);

    std::vector<ClipInfo> clips() const override;
    /// Target k: the name the first mesh with a k-th target gives it (glTF mesh extras
    /// `targetNames`), over every mesh of the asset.
    std::vector<std::string> morph_targets() const override;
    core::Mesh pose_shape(const PoseKey& key) const override;

    const core::GltfAsset& asset() const { return m_poser.asset(); }
    const core::GltfPoser& poser() const { return m_poser; }

  protected:
    double clip_duration(int clip) const override;

  private:
    core::GltfPoser m_poser;
};

}  // namespace mstamp::stamps

// mstamp info: describes what a file or file pattern holds.
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>

#include <glm/geometric.hpp>

#include "core/error.h"
#include "core/frame_pattern.h"
#include "core/sequence.h"
#include "render/image_io.h"
#include "tools/commands.h"

namespace mstamp::tools {

const char* const kInfoHelp =
    "usage: mstamp info FILE|PATTERN\n\n"
    "Describes a PLY/OBJ/VDB frame or a sequence named by a pattern (water.####.ply or\n"
    "water.%04d.ply): frame range, missing frames, point and face counts, channels and\n"
    "attributes with their ranges over the sequence, and bounds. For an EXR image: resolution,\n"
    "channels with their value ranges, and metadata.\n";

namespace {

struct Range {
    double min = std::numeric_limits<double>::infinity();
    double max = -std::numeric_limits<double>::infinity();
    void add(double v) {
        min = std::min(min, v);
        max = std::max(max, v);
    }
};

void print_range(const char* name, const Range& r) {
    std::printf("    %-16s %12.6g .. %-12.6g\n", name, r.min, r.max);
}

int info_sequence(const std::string& path) {
    core::Sequence seq = core::Sequence::open(path);
    const std::vector<int> missing = seq.missing_frames();
    if (!missing.empty()) {
        std::string list;
        for (size_t i = 0; i < missing.size() && i < 10; ++i) list += (i ? ", " : "") + std::to_string(missing[i]);
        if (missing.size() > 10) list += ", ...";
        throw Error(seq.where(missing.front()), std::to_string(missing.size()) +
                                                    " frame(s) missing from the sequence: " + list);
    }
    size_t min_points = std::numeric_limits<size_t>::max(), max_points = 0;
    size_t min_faces = std::numeric_limits<size_t>::max(), max_faces = 0;
    std::map<std::string, Range> channels;
    std::vector<std::string> order;
    auto add = [&](const std::string& name, double v) {
        auto [it, inserted] = channels.try_emplace(name);
        if (inserted) order.push_back(name);
        it->second.add(v);
    };
    core::Bounds bounds;
    const core::Frame first = seq.raw(seq.first_frame());
    for (int f = seq.first_frame(); f <= seq.last_frame(); ++f) {
        const core::Frame& frame = seq.raw(f);
        min_points = std::min(min_points, frame.size());
        max_points = std::max(max_points, frame.size());
        min_faces = std::min(min_faces, frame.triangles.size());
        max_faces = std::max(max_faces, frame.triangles.size());
        for (const glm::vec3& p : frame.positions) bounds.extend(p);
        for (const glm::vec3& v : frame.velocities) add("speed", double(glm::length(v)));
        for (int64_t id : frame.ids) add("id", double(id));
        for (const core::Attribute& a : frame.attributes)
            for (float v : a.values) add(a.name, double(v));
    }
    std::printf("%s\n", path.c_str());
    if (seq.frame_count() > 1)
        std::printf("  frames     %d-%d (%d)\n", seq.first_frame(), seq.last_frame(), seq.frame_count());
    if (min_points == max_points) std::printf("  points     %zu\n", max_points);
    else std::printf("  points     %zu..%zu per frame\n", min_points, max_points);
    if (max_faces > 0) {
        if (min_faces == max_faces) std::printf("  triangles  %zu\n", max_faces);
        else std::printf("  triangles  %zu..%zu per frame\n", min_faces, max_faces);
    }
    std::printf("  channels   position%s%s%s\n", first.has_velocities() ? ", velocity" : "",
                first.has_normals() ? ", normal" : "", first.has_ids() ? ", id" : "");
    if (!bounds.is_empty)
        std::printf("  bounds     (%g, %g, %g) .. (%g, %g, %g)\n", double(bounds.min.x), double(bounds.min.y),
                    double(bounds.min.z), double(bounds.max.x), double(bounds.max.y), double(bounds.max.z));
    if (!order.empty()) {
        std::printf("  attributes (min .. max over all frames)\n");
        for (const std::string& name : order) print_range(name.c_str(), channels[name]);
    }
    return 0;
}

int info_image(const std::string& path) {
    const render::Image image = render::read_image(path);
    std::printf("%s\n", path.c_str());
    std::printf("  resolution %dx%d\n", image.width, image.height);
    std::printf("  channels   %d (min .. max)\n", image.channel_count());
    for (int c = 0; c < image.channel_count(); ++c) {
        Range r;
        size_t non_finite = 0;
        for (int y = 0; y < image.height; ++y)
            for (int x = 0; x < image.width; ++x) {
                const float v = image.at(x, y, c);
                if (std::isfinite(v)) r.add(double(v));
                else ++non_finite;
            }
        print_range(image.channels[size_t(c)].c_str(), r);
        if (non_finite) std::printf("    %-16s %zu non-finite values\n", "", non_finite);
    }
    if (!image.metadata.empty()) {
        std::printf("  metadata\n");
        for (const auto& [key, value] : image.metadata) std::printf("    %-24s %s\n", key.c_str(), value.c_str());
    }
    return 0;
}

bool has_image_extension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& ch : ext) ch = char(std::tolower(static_cast<unsigned char>(ch)));
    return ext == ".exr" || ext == ".png" || ext == ".hdr" || ext == ".jpg" || ext == ".tif" || ext == ".tiff";
}

}  // namespace

int run_info(Args& args) {
    const std::string path = args.positional(0, "FILE");
    args.finish(1);
    if (has_image_extension(path)) return info_image(path);
    return info_sequence(path);
}

}  // namespace mstamp::tools

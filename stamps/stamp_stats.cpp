// Stamp figures: lives, pops (appear or vanish at full opacity and size) and clip use.
#include "stamps/stamp_stats.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace mstamp::stamps {

namespace {

double size_of(const StampInstance& s) {
    return std::max(
        {std::fabs(double(s.scale.x)), std::fabs(double(s.scale.y)), std::fabs(double(s.scale.z))});
}

double median(std::vector<double>& v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

std::vector<StampFigures> stamp_figures(const StampSet& set, int first, int last, const BrushRadii* radii) {
    const size_t frames = last >= first ? size_t(last - first + 1) : 0;
    // Per (layer, stamp id): its instances in frame order (frames are ascending in the set).
    std::vector<NameId> layer_order;
    std::map<NameId, std::map<int, std::vector<std::pair<int, const StampInstance*>>>> by_layer;
    std::map<NameId, std::map<NameId, size_t>> clips;
    for (const StampFrame& f : set.frames) {
        if (f.frame < first || f.frame > last) continue;
        for (const StampInstance& s : set.stamps_of(f)) {
            if (!by_layer.count(s.layer)) layer_order.push_back(s.layer);
            by_layer[s.layer][s.id].push_back({f.frame, &s});
            ++clips[s.layer][s.clip];
        }
    }
    std::vector<StampFigures> out;
    for (NameId layer : layer_order) {
        StampFigures fig;
        fig.layer = set.name(layer);
        fig.drawn.assign(frames, 0);
        fig.pops.assign(frames, 0);
        std::vector<double> lives;
        for (const auto& [id, seq] : by_layer[layer]) {
            ++fig.stamps;
            fig.stamp_frames += seq.size();
            lives.push_back(double(seq.size()));
            std::vector<double> sizes;
            for (const auto& [frame, s] : seq) {
                sizes.push_back(size_of(*s));
                ++fig.drawn[size_t(frame - first)];
            }
            const double usual = median(sizes);
            auto is_full = [&](const StampInstance& s) {
                return double(s.opacity) >= kPopOpacity && size_of(s) >= kPopScale * usual;
            };
            // Each run of consecutive frames: its first frame appears, its last disappears.
            for (size_t i = 0; i < seq.size(); ++i) {
                const int frame = seq[i].first;
                const bool starts = i == 0 || seq[i - 1].first != frame - 1;
                const bool ends = i + 1 == seq.size() || seq[i + 1].first != frame + 1;
                if (starts && frame > first && is_full(*seq[i].second)) {
                    ++fig.pops_in;
                    ++fig.pops[size_t(frame - first)];
                }
                if (ends && frame < last && is_full(*seq[i].second)) {
                    ++fig.pops_out;
                    ++fig.pops[size_t(frame - first)];
                }
            }
        }
        fig.life_median = median(lives);
        if (radii) {
            fig.has_overlaps = true;
            fig.overlaps_per_frame.assign(frames, 0);
            std::vector<std::pair<glm::vec3, double>> spheres;
            for (const StampFrame& f : set.frames) {
                if (f.frame < first || f.frame > last) continue;
                spheres.clear();
                for (const StampInstance& s : set.stamps_of(f)) {
                    if (s.layer != layer) continue;
                    const auto it = radii->find(set.name(layer) + "/" + set.name(s.brush));
                    spheres.push_back({s.position, size_of(s) * (it == radii->end() ? 0.0 : it->second)});
                }
                int n = 0;
                for (size_t i = 0; i < spheres.size(); ++i)
                    for (size_t j = i + 1; j < spheres.size(); ++j) {
                        const glm::dvec3 d = glm::dvec3(spheres[i].first) - glm::dvec3(spheres[j].first);
                        const double reach = spheres[i].second + spheres[j].second;
                        n += d.x * d.x + d.y * d.y + d.z * d.z < reach * reach;
                    }
                fig.overlaps_per_frame[size_t(f.frame - first)] = n;
                fig.overlaps += size_t(n);
            }
        }
        for (const auto& [clip, n] : clips[layer]) fig.clips.push_back({set.name(clip), n});
        std::sort(fig.clips.begin(), fig.clips.end());
        out.push_back(std::move(fig));
    }
    return out;
}

}  // namespace mstamp::stamps

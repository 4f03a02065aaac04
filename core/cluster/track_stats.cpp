// Coherence figures of cluster tracks: lives, births, events, per-frame series.
#include "core/cluster/track_stats.h"

#include <algorithm>

namespace mstamp::core {

double median_of(std::vector<double>& values) {
    if (values.empty()) return 0.0;
    std::sort(values.begin(), values.end());
    const size_t n = values.size();
    return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

TrackFigures track_figures(const Tracks& tracks) {
    TrackFigures f;
    f.clusters = tracks.clusters.size();
    const int first = tracks.first_frame, last = tracks.last_frame;
    const size_t frames = last >= first ? size_t(last - first + 1) : 0;
    for (std::vector<int>* series : {&f.alive, &f.born, &f.ended, &f.split, &f.merged})
        series->assign(frames, 0);
    auto bump = [&](std::vector<int>& series, int frame) {
        if (frame >= first && frame <= last) ++series[size_t(frame - first)];
    };
    std::vector<double> lives;
    double radius_sum = 0.0;
    size_t radius_count = 0;
    for (const ClusterTrack& t : tracks.clusters) {
        const int life = t.death - t.birth + 1;
        lives.push_back(double(life));
        f.one_frame += life == 1;
        f.live_cluster_frames += size_t(life);
        if (t.birth > first) {
            ++f.births;
            bump(f.born, t.birth);
        }
        if (t.death < last) {
            ++f.deaths;
            bump(f.ended, t.death);
        }
        if (t.split_from) {
            ++f.splits;
            bump(f.split, t.birth);
        }
        if (t.merge_into) {
            ++f.merges;
            bump(f.merged, t.death);
        }
        for (const ClusterSample& s : t.samples) {
            bump(f.alive, s.frame);
            if (s.grace) {
                ++f.grace_samples;
            } else {
                radius_sum += double(s.radius);
                ++radius_count;
            }
        }
    }
    f.life_mean = lives.empty() ? 0.0 : double(f.live_cluster_frames) / double(lives.size());
    f.life_median = median_of(lives);
    f.births_per_live_cluster_frame =
        f.live_cluster_frames ? double(f.births) / double(f.live_cluster_frames) : 0.0;
    f.mean_radius = radius_count ? radius_sum / double(radius_count) : 0.0;
    return f;
}

}  // namespace mstamp::core

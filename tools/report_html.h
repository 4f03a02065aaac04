// The HTML shot report of `mstamp report --html`: one self-contained page (no network, images
// and charts inline) showing how a shot behaves over time, layer by layer.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/cluster/track_stats.h"
#include "core/tracks.h"
#include "scenes/shot.h"
#include "stamps/stamp.h"
#include "stamps/stamp_stats.h"

namespace mstamp::tools {

/// One layer of the page: its clusters and its stamps (either may be missing).
struct HtmlLayer {
    std::string name;
    const core::Tracks* tracks = nullptr;
    std::optional<core::TrackFigures> clusters;
    std::optional<stamps::StampFigures> stamps;
};

/// Everything the page shows.
struct HtmlReport {
    std::string title;  ///< the scene (or file) the report is of
    int first = 0, last = -1;
    std::vector<HtmlLayer> layers;
    const stamps::StampSet* stamps = nullptr;  ///< for the stamp timelines (clips per frame)
    std::string contact_sheet;                 ///< PNG path, empty when there is none
    std::vector<scenes::FrameReport> frames;   ///< render figures per frame, when frames carry them
};

/// Writes the page to `dir`/index.html (atomically, the folder made when missing) and returns
/// its path. Per layer: clusters alive, births, deaths, splits and merges per frame; the
/// histogram of cluster lives; the stamp timeline (stamps × frames, coloured by clip); pops
/// per frame. Then render seconds per frame when `frames` is not empty, and the contact sheet
/// (inlined) when there is one. Every chart is an inline SVG in a `figure.chart` with an id;
/// on load a small script records their boxes in `body[data-layout]` (for tests).
std::string write_html_report(const HtmlReport& report, const std::string& dir);

}  // namespace mstamp::tools

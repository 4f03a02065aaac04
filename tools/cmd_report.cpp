// mstamp report: the coherence figures of a shot, per layer (cluster lives, births, pops).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/cluster/track_stats.h"
#include "core/io/tracks_io.h"
#include "render/contact_sheet.h"
#include "scenes/frame_stats.h"
#include "scenes/pipeline.h"
#include "scenes/scene_desc.h"
#include "stamps/stamp_stats.h"
#include "stamps/stamps_io.h"
#include "tools/commands.h"
#include "tools/report_html.h"
#include "tools/scene_input.h"

namespace mstamp::tools {

const char* const kReportHelp =
    "usage: mstamp report SCENE [--frames A-B] [--set POINTER=VALUE]... [--tracks tracks.json]\n"
    "                     [--stamps stamps.json] [--json] [--html DIR [--renders DIR]]\n"
    "       mstamp report [--tracks tracks.json [--layer NAME]] [--stamps stamps.json] [--json]\n"
    "                     [--html DIR]\n\n"
    "Prints how coherent a shot is over time, per layer: clusters, their life (median and mean,\n"
    "frames), one-frame clusters, births per live cluster-frame, deaths, splits, merges and\n"
    "grace samples; stamps, their life (frames drawn, median) and pops; the clips that play.\n"
    "A pop is a stamp that appears or disappears inside the frame range at an opacity of at\n"
    "least 0.99 and at least half its own median size (the largest component of its scale),\n"
    "whatever clip it plays: bring stamps in and out by scale or opacity. From a scene it also\n"
    "counts overlaps: pairs of a layer's stamps closer than the sum of their bounding radii\n"
    "(largest scale component times the brush's radius), per frame.\n\n"
    "From a scene, its layers are clustered and shaded (or read from --tracks, as `mstamp\n"
    "stamps` names them, and --stamps). From files, --tracks gives one layer's clusters (named\n"
    "by --layer, else by the stamps' only layer, else \"tracks\") and --stamps the stamps of\n"
    "every layer. --json prints one JSON object (format mstamp.report/1) instead of text.\n\n"
    "--html DIR also writes DIR/index.html, one self-contained page (no network, images inline):\n"
    "per layer, clusters alive, births, deaths, splits and merges per frame, the histogram of\n"
    "cluster lives, a stamp timeline (stamps x frames, coloured by clip) and pops per frame;\n"
    "with a scene, its contact sheet and the render seconds per frame that `mstamp render`\n"
    "keeps beside each frame (NAME.####.render.json), looked for in the scene's output folder\n"
    "or in --renders DIR (the --out the frames were rendered with).\n";

namespace {

namespace fs = std::filesystem;

struct LayerReport {
    std::string name;
    std::optional<core::TrackFigures> clusters;
    std::optional<stamps::StampFigures> stamps;
};

nlohmann::ordered_json to_json(const LayerReport& l) {
    nlohmann::ordered_json j;
    j["name"] = l.name;
    if (l.clusters) {
        const core::TrackFigures& f = *l.clusters;
        j["clusters"] = f.clusters;
        j["cluster_life_median"] = f.life_median;
        j["cluster_life_mean"] = f.life_mean;
        j["one_frame_clusters"] = f.one_frame;
        j["births"] = f.births;
        j["live_cluster_frames"] = f.live_cluster_frames;
        j["births_per_live_cluster_frame"] = f.births_per_live_cluster_frame;
        j["deaths"] = f.deaths;
        j["splits"] = f.splits;
        j["merges"] = f.merges;
        j["grace_samples"] = f.grace_samples;
    }
    if (l.stamps) {
        const stamps::StampFigures& s = *l.stamps;
        j["stamps"] = s.stamps;
        j["stamp_frames"] = s.stamp_frames;
        j["stamp_life_median"] = s.life_median;
        j["pops"] = s.popped();
        j["pops_in"] = s.pops_in;
        j["pops_out"] = s.pops_out;
        nlohmann::ordered_json clips = nlohmann::ordered_json::object();
        for (const auto& [clip, n] : s.clips) clips[clip.empty() ? "(rest)" : clip] = n;
        j["clips"] = clips;
        if (s.has_overlaps) {
            j["overlapping_pairs"] = s.overlaps;
            j["overlapping_pairs_per_frame"] = s.overlaps_mean();
        }
    }
    return j;
}

void print_text(const LayerReport& l, int first, int last) {
    std::printf("layer %s (frames %d-%d)\n", l.name.c_str(), first, last);
    if (l.clusters) {
        const core::TrackFigures& f = *l.clusters;
        std::printf("  clusters  %zu; life median %g, mean %.1f frames; %zu one-frame\n",
                    f.clusters, f.life_median, f.life_mean, f.one_frame);
        std::printf(
            "  events    %zu births (%.4f per live cluster-frame), %zu deaths, %zu splits, %zu "
            "merges, "
            "%zu grace samples\n",
            f.births, f.births_per_live_cluster_frame, f.deaths, f.splits, f.merges,
            f.grace_samples);
    }
    if (l.stamps) {
        const stamps::StampFigures& s = *l.stamps;
        std::printf("  stamps    %zu; life median %g frames; %zu pops (%zu in, %zu out)\n",
                    s.stamps, s.life_median, s.popped(), s.pops_in, s.pops_out);
        std::string clips;
        for (const auto& [clip, n] : s.clips)
            clips += (clips.empty() ? "" : ", ") + (clip.empty() ? std::string("(rest)") : clip) +
                     " " + std::to_string(n);
        std::printf("  clips     %s\n", clips.empty() ? "none" : clips.c_str());
        if (s.has_overlaps)
            std::printf("  overlaps  %.1f pairs of stamps per frame closer than the sum of their bounding radii\n",
                        s.overlaps_mean());
    }
}

/// The HTML page of the layers, when --html asked for one.
void write_html(const std::string& dir, const std::string& title, const std::vector<LayerReport>& layers,
                const std::vector<const core::Tracks*>& tracks, const stamps::StampSet* set, int first, int last,
                const std::string& contact_sheet, std::vector<scenes::FrameReport> frames) {
    HtmlReport page;
    page.title = title;
    page.first = first;
    page.last = last;
    page.stamps = set;
    page.contact_sheet = contact_sheet;
    page.frames = std::move(frames);
    for (size_t i = 0; i < layers.size(); ++i)
        page.layers.push_back({layers[i].name, i < tracks.size() ? tracks[i] : nullptr, layers[i].clusters,
                               layers[i].stamps});
    const std::string path = write_html_report(page, dir);
    std::fprintf(stderr, "report: %s\n", path.c_str());
}

int print_report(std::vector<LayerReport>& layers, int first, int last, bool json) {
    if (json) {
        nlohmann::ordered_json j;
        j["format"] = "mstamp.report/1";
        j["frames"] = {first, last};
        j["layers"] = nlohmann::ordered_json::array();
        for (const LayerReport& l : layers) j["layers"].push_back(to_json(l));
        std::printf("%s\n", j.dump(2).c_str());
    } else {
        for (const LayerReport& l : layers) print_text(l, first, last);
    }
    return 0;
}

/// Attaches stamp figures to the layer of the same name, adding layers the stamps name alone.
void add_stamp_figures(std::vector<LayerReport>& layers, const stamps::StampSet& set, int first,
                       int last, const stamps::BrushRadii* radii = nullptr) {
    for (stamps::StampFigures& s : stamps::stamp_figures(set, first, last, radii)) {
        LayerReport* into = nullptr;
        for (LayerReport& l : layers)
            if (l.name == s.layer) into = &l;
        if (!into) {
            layers.push_back({s.layer, std::nullopt, std::nullopt});
            into = &layers.back();
        }
        into->stamps = std::move(s);
    }
}

int report_scene(Args& args, const std::string& scene_path) {
    const auto range_override = args.frame_range("frames");
    const std::optional<std::string> tracks_path = args.get("tracks");
    const std::optional<std::string> stamps_path = args.get("stamps");
    const std::vector<std::string> overrides = args.all("set");
    const bool json = args.flag("json");
    const std::optional<std::string> html = args.get("html");
    const std::optional<std::string> renders = args.get("renders");
    args.finish(1);
    if (renders && !html) args.fail("--renders names where --html finds the rendered frames");
    const scenes::SceneDesc scene = load_scene_with_warnings(scene_path, overrides);
    const scenes::FrameRange range = scenes::frame_range(scene, range_override);
    std::vector<core::Tracks> tracks;
    for (size_t i = 0; i < scene.layers.size(); ++i) {
        if (tracks_path) {
            tracks.push_back(core::read_tracks(scenes::layer_tracks_path(*tracks_path, scene, i)));
            continue;
        }
        ensure_scene_input(scene, range);
        core::Sequence input = scenes::open_input(scene, range);
        tracks.push_back(scenes::cluster_layer(scene.layers[i], input));
    }
    // The brushes give the bounding radii of the overlap figure (and shade, without --stamps).
    std::vector<std::unique_ptr<scenes::LayerBrushes>> brushes;
    stamps::BrushRadii radii;
    for (const scenes::LayerDesc& layer : scene.layers) {
        brushes.push_back(scenes::load_brushes(layer));
        for (const std::string& name : brushes.back()->catalog.names())
            radii[layer.name + "/" + name] = brushes.back()->catalog.find(name)->radius;
    }
    const stamps::StampSet set =
        stamps_path ? stamps::read_stamps(*stamps_path) : scenes::shade_layers(scene, tracks, brushes);
    std::vector<LayerReport> layers;
    for (size_t i = 0; i < scene.layers.size(); ++i)
        layers.push_back({scene.layers[i].name, core::track_figures(tracks[i]), std::nullopt});
    add_stamp_figures(layers, set, range.first, range.second, &radii);
    if (html) {
        std::string sheet;
        std::vector<scenes::FrameReport> frames;
        if (scene.render) {
            const std::string out_dir = renders.value_or("");
            const std::string& pattern = scene.render->output;
            sheet = render::contact_sheet_path(
                out_dir.empty() ? pattern : (fs::path(out_dir) / fs::path(pattern).filename()).string());
            std::error_code ec;
            if (!fs::is_regular_file(sheet, ec)) sheet.clear();
            for (int f = range.first; f <= range.second; ++f)
                if (auto r = scenes::read_frame_stats(scenes::frame_output_path(*scene.render, out_dir, f)))
                    frames.push_back(*r);
        }
        std::vector<const core::Tracks*> layer_tracks;
        for (const core::Tracks& t : tracks) layer_tracks.push_back(&t);
        write_html(*html, fs::path(scene_path).filename().string(), layers, layer_tracks, &set, range.first,
                   range.second, sheet, std::move(frames));
    }
    return print_report(layers, range.first, range.second, json);
}

int report_files(Args& args) {
    const std::optional<std::string> tracks_path = args.get("tracks");
    const std::optional<std::string> stamps_path = args.get("stamps");
    const std::optional<std::string> layer = args.get("layer");
    const bool json = args.flag("json");
    const std::optional<std::string> html = args.get("html");
    args.finish(0);
    if (!tracks_path && !stamps_path) args.fail("give a SCENE, or --tracks and/or --stamps files");
    if (layer && !tracks_path) args.fail("--layer names the layer of --tracks");
    std::optional<core::Tracks> tracks;
    if (tracks_path) tracks = core::read_tracks(*tracks_path);
    std::optional<stamps::StampSet> set;
    if (stamps_path) set = stamps::read_stamps(*stamps_path);
    int first = 0, last = -1;
    if (tracks) {
        first = tracks->first_frame;
        last = tracks->last_frame;
    } else if (set && !set->frames.empty()) {
        first = set->frames.front().frame;
        last = set->frames.back().frame;
    }
    std::vector<LayerReport> layers;
    if (tracks) {
        std::string name = layer.value_or("tracks");
        if (!layer && set && set->names.size() > 1) {
            // The stamps' only layer, when they have one.
            std::vector<std::string> seen;
            for (const stamps::StampInstance& s : set->stamps)
                if (std::find(seen.begin(), seen.end(), set->name(s.layer)) == seen.end())
                    seen.push_back(set->name(s.layer));
            if (seen.size() == 1) name = seen.front();
        }
        layers.push_back({name, core::track_figures(*tracks), std::nullopt});
    }
    if (set) add_stamp_figures(layers, *set, first, last);
    if (html)
        write_html(*html, fs::path(tracks_path.value_or(stamps_path.value_or(""))).filename().string(), layers,
                   {tracks ? &*tracks : nullptr}, set ? &*set : nullptr, first, last, "", {});
    return print_report(layers, first, last, json);
}

}  // namespace

int run_report(Args& args) {
    if (!args.positional().empty()) return report_scene(args, args.positional(0, "SCENE"));
    return report_files(args);
}

}  // namespace mstamp::tools

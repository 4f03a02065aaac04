// The HTML shot report: inline SVG charts per layer, the contact sheet as a data URI.
#include "tools/report_html.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"

namespace mstamp::tools {

namespace {

namespace fs = std::filesystem;

constexpr int kWidth = 960;                                      // chart width, px
constexpr int kLeft = 56, kRight = 16, kTop = 34, kBottom = 28;  // plot margins, px
const char* const kPalette[] = {"#2f6fb3", "#e07b28", "#3a9a4a", "#c2413b", "#8a5fb5",
                                "#8c6d31", "#d16ba5", "#5f6b73", "#b8b820", "#2bb2c0"};

std::string escape(const std::string& s) {
    std::string out;
    for (char c : s) {
        switch (c) {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '"':
                out += "&quot;";
                break;
            default:
                out += c;
        }
    }
    return out;
}

std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", v);
    return buf;
}

std::string base64(const std::string& bytes) {
    static const char* const kDigits =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((bytes.size() + 2) / 3 * 4);
    for (size_t i = 0; i < bytes.size(); i += 3) {
        const uint32_t a = uint8_t(bytes[i]), b = i + 1 < bytes.size() ? uint8_t(bytes[i + 1]) : 0,
                       c = i + 2 < bytes.size() ? uint8_t(bytes[i + 2]) : 0;
        const uint32_t n = a << 16 | b << 8 | c;
        out += kDigits[n >> 18 & 63];
        out += kDigits[n >> 12 & 63];
        out += i + 1 < bytes.size() ? kDigits[n >> 6 & 63] : '=';
        out += i + 2 < bytes.size() ? kDigits[n & 63] : '=';
    }
    return out;
}

/// A nice upper bound for an axis (1, 2 or 5 times a power of ten), at least 1.
double axis_top(double max) {
    if (!(max > 1)) return 1;
    const double p = std::pow(10.0, std::floor(std::log10(max)));
    for (double m : {1.0, 2.0, 5.0, 10.0})
        if (m * p >= max) return m * p;
    return 10 * p;
}

/// One named series over the frames of a chart, drawn as a line or as bars.
struct Series {
    std::string name;
    std::vector<double> values;  ///< one per frame (index 0 = the chart's first frame)
    bool bars = false;
};

/// A chart's frame: title, axes with ticks, legend; `plot` draws inside [x0, x1] × [y0, y1].
class Chart {
  public:
    /// `y_max` <= 0: no value axis (a chart of rows, like the timeline).
    Chart(std::string id, std::string title, int height, double y_max, std::string x_label)
        : m_id(std::move(id)),
          m_height(height),
          m_top(axis_top(y_max)),
          m_legend_x(kLeft + 7.5 * double(title.size()) + 24) {
        m_svg << "<figure class=\"chart\" id=\"" << escape(m_id)
              << "\"><svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kWidth << "\" height=\""
              << height << "\" viewBox=\"0 0 " << kWidth << " " << height << "\">";
        m_svg << "<rect width=\"100%\" height=\"100%\" fill=\"#fff\"/>";
        m_svg << "<text x=\"" << kLeft << "\" y=\"16\" class=\"title\">" << escape(title)
              << "</text>";
        for (int k = 0; k <= 4 && y_max > 0; ++k) {
            const double v = m_top * k / 4, y = y_of(v);
            m_svg << "<line x1=\"" << kLeft << "\" x2=\"" << kWidth - kRight << "\" y1=\"" << y
                  << "\" y2=\"" << y << "\" stroke=\"#ddd\"/><text x=\"" << kLeft - 6 << "\" y=\""
                  << y + 4 << "\" text-anchor=\"end\">" << num(v) << "</text>";
        }
        m_svg << "<text x=\"" << kWidth - kRight << "\" y=\"" << height - 6
              << "\" text-anchor=\"end\">" << escape(x_label) << "</text>";
    }
    double x0() const { return kLeft; }
    double x1() const { return kWidth - kRight; }
    double y_of(double v) const { return kTop + (m_height - kTop - kBottom) * (1.0 - v / m_top); }
    double y_bottom() const { return m_height - kBottom; }
    std::ostringstream& svg() { return m_svg; }
    void legend(const std::vector<std::pair<std::string, std::string>>& entries) {
        double x = m_legend_x;
        for (const auto& [name, color] : entries) {
            m_svg << "<rect x=\"" << x << "\" y=\"7\" width=\"10\" height=\"10\" fill=\"" << color
                  << "\"/><text x=\"" << x + 14 << "\" y=\"16\">" << escape(name) << "</text>";
            x += 22 + 7.5 * double(name.size());
        }
    }
    /// Ticks under the plot for the frames [first, last].
    void frame_ticks(int first, int last) {
        const int span = std::max(1, last - first);
        const int step = std::max(1, int(axis_top(span / 8.0)));
        for (int f = (first + step - 1) / step * step; f <= last; f += step) {
            const double x = x0() + (x1() - x0()) * (f - first) / span;
            m_svg << "<text x=\"" << x << "\" y=\"" << y_bottom() + 14
                  << "\" text-anchor=\"middle\">" << f << "</text>";
        }
    }
    std::string finish() {
        m_svg << "<line x1=\"" << kLeft << "\" x2=\"" << kWidth - kRight << "\" y1=\"" << y_bottom()
              << "\" y2=\"" << y_bottom() << "\" stroke=\"#333\"/></svg></figure>\n";
        return m_svg.str();
    }

  private:
    std::string m_id;
    int m_height;
    double m_top;
    double m_legend_x;
    std::ostringstream m_svg;
};

/// Lines and bars over frames [first, last], one slot per frame.
std::string series_chart(const std::string& id, const std::string& title, int first, int last,
                         const std::vector<Series>& series) {
    double max = 0;
    for (const Series& s : series)
        for (double v : s.values) max = std::max(max, v);
    Chart c(id, title, 220, max, "frame");
    const int n = std::max(1, last - first + 1);
    const double slot = (c.x1() - c.x0()) / n;
    std::vector<std::pair<std::string, std::string>> legend;
    size_t bar_series = 0, bar_index = 0;
    for (const Series& s : series) bar_series += s.bars;
    for (size_t k = 0; k < series.size(); ++k) {
        const Series& s = series[k];
        const std::string color = kPalette[k % std::size(kPalette)];
        legend.push_back({s.name, color});
        if (s.bars) {
            const double w = std::max(1.0, slot / double(bar_series));
            for (size_t i = 0; i < s.values.size(); ++i) {
                if (s.values[i] <= 0) continue;
                const double x = c.x0() + slot * double(i) + w * double(bar_index),
                             y = c.y_of(s.values[i]);
                c.svg() << "<rect x=\"" << num(x) << "\" y=\"" << num(y) << "\" width=\"" << num(w)
                        << "\" height=\"" << num(c.y_bottom() - y) << "\" fill=\"" << color
                        << "\"/>";
            }
            ++bar_index;
        } else {
            c.svg() << "<polyline fill=\"none\" stroke-width=\"2\" stroke=\"" << color
                    << "\" points=\"";
            for (size_t i = 0; i < s.values.size(); ++i)
                c.svg() << num(c.x0() + slot * (double(i) + 0.5)) << "," << num(c.y_of(s.values[i]))
                        << " ";
            c.svg() << "\"/>";
        }
    }
    c.legend(legend);
    c.frame_ticks(first, last);
    return c.finish();
}

std::vector<double> as_doubles(const std::vector<int>& v) {
    return std::vector<double>(v.begin(), v.end());
}

/// The histogram of cluster lives: up to 30 bins of equal width in frames.
std::string life_histogram(const std::string& id, const core::Tracks& tracks) {
    int longest = 1;
    for (const core::ClusterTrack& t : tracks.clusters)
        longest = std::max(longest, t.death - t.birth + 1);
    const int width = std::max(1, (longest + 29) / 30);
    const int bins = (longest + width - 1) / width;
    std::vector<double> counts(size_t(bins), 0.0);
    for (const core::ClusterTrack& t : tracks.clusters)
        counts[size_t((t.death - t.birth) / width)] += 1;
    Chart c(id, "cluster life (frames), " + std::to_string(tracks.clusters.size()) + " clusters",
            200, *std::max_element(counts.begin(), counts.end()), "life, frames");
    const double slot = (c.x1() - c.x0()) / bins;
    for (int b = 0; b < bins; ++b) {
        const double y = c.y_of(counts[size_t(b)]);
        if (counts[size_t(b)] > 0)
            c.svg() << "<rect x=\"" << num(c.x0() + slot * b + 1) << "\" y=\"" << num(y)
                    << "\" width=\"" << num(std::max(1.0, slot - 2)) << "\" height=\""
                    << num(c.y_bottom() - y) << "\" fill=\"" << kPalette[0] << "\"><title>"
                    << b * width + 1 << "–" << (b + 1) * width << " frames: " << counts[size_t(b)]
                    << "</title></rect>";
        if (bins <= 15 || b % 3 == 0)
            c.svg() << "<text x=\"" << num(c.x0() + slot * (b + 0.5)) << "\" y=\""
                    << c.y_bottom() + 14 << "\" text-anchor=\"middle\">" << b * width + 1
                    << "</text>";
    }
    return c.finish();
}

/// Stamps × frames: one row per stamp of the layer (in order of appearance), coloured by clip.
std::string stamp_timeline(const std::string& id, const stamps::StampSet& set,
                           const std::string& layer, int first, int last) {
    struct Run {
        int from, to;
        stamps::NameId clip;
    };
    std::map<int, std::vector<Run>> rows;  // stamp id → runs of one clip on consecutive frames
    std::vector<int> order;
    std::map<stamps::NameId, size_t> clip_color;
    for (const stamps::StampFrame& f : set.frames) {
        if (f.frame < first || f.frame > last) continue;
        for (const stamps::StampInstance& s : set.stamps_of(f)) {
            if (set.name(s.layer) != layer) continue;
            std::vector<Run>& runs = rows[s.id];
            if (runs.empty()) order.push_back(s.id);
            clip_color.try_emplace(s.clip, clip_color.size());
            if (!runs.empty() && runs.back().to == f.frame - 1 && runs.back().clip == s.clip)
                runs.back().to = f.frame;
            else
                runs.push_back({f.frame, f.frame, s.clip});
        }
    }
    const int n = int(order.size());
    const double row = n > 0 ? std::clamp(360.0 / n, 1.0, 8.0) : 8.0;
    const int height = kTop + kBottom + int(std::ceil(row * std::max(n, 1)));
    Chart c(id, "stamp timeline: " + std::to_string(n) + " stamps × frames, coloured by clip",
            height, 0.0, "frame");
    const double span = std::max(1, last - first + 1), frame_w = (c.x1() - c.x0()) / span;
    for (int r = 0; r < n; ++r)
        for (const Run& run : rows[order[size_t(r)]])
            c.svg() << "<rect x=\"" << num(c.x0() + frame_w * (run.from - first)) << "\" y=\""
                    << num(kTop + row * r) << "\" width=\""
                    << num(frame_w * (run.to - run.from + 1)) << "\" height=\""
                    << num(std::max(1.0, row - (row > 3 ? 1 : 0))) << "\" fill=\""
                    << kPalette[clip_color[run.clip] % std::size(kPalette)] << "\"/>";
    std::vector<std::pair<std::string, std::string>> legend;
    for (const auto& [clip, k] : clip_color)
        legend.push_back({set.name(clip).empty() ? "(rest pose)" : set.name(clip),
                          kPalette[k % std::size(kPalette)]});
    std::sort(legend.begin(), legend.end());
    c.legend(legend);
    c.frame_ticks(first, last);
    return c.finish();
}

std::string figures_table(const HtmlLayer& l) {
    std::ostringstream t;
    t << "<table>";
    auto row = [&](const std::string& k, const std::string& v) {
        t << "<tr><th>" << escape(k) << "</th><td>" << escape(v) << "</td></tr>";
    };
    if (l.clusters) {
        const core::TrackFigures& f = *l.clusters;
        row("clusters", std::to_string(f.clusters));
        row("cluster life", "median " + num(f.life_median) + ", mean " + num(f.life_mean) +
                                " frames; " + std::to_string(f.one_frame) + " one-frame");
        row("events", std::to_string(f.births) + " births (" +
                          num(f.births_per_live_cluster_frame) + " per live cluster-frame), " +
                          std::to_string(f.deaths) + " deaths, " + std::to_string(f.splits) +
                          " splits, " + std::to_string(f.merges) + " merges, " +
                          std::to_string(f.grace_samples) + " grace samples");
    }
    if (l.stamps) {
        const stamps::StampFigures& s = *l.stamps;
        row("stamps", std::to_string(s.stamps) + "; life median " + num(s.life_median) + " frames");
        row("pops", std::to_string(s.popped()) + " (" + std::to_string(s.pops_in) + " in, " +
                        std::to_string(s.pops_out) + " out)");
        std::string clips;
        for (const auto& [clip, n] : s.clips)
            clips += (clips.empty() ? "" : ", ") +
                     (clip.empty() ? std::string("(rest pose)") : clip) + " " + std::to_string(n);
        row("clips (stamp-frames)", clips.empty() ? "none" : clips);
    }
    t << "</table>\n";
    return t.str();
}

const char* const kStyle =
    "body{font:14px/1.4 sans-serif;margin:24px;color:#222;background:#f4f4f4}"
    "h1{font-size:20px}h2{font-size:17px;margin-top:28px}"
    "figure{margin:10px 0}svg text{font:11px sans-serif;fill:#333}svg "
    "text.title{font-size:13px;font-weight:bold}"
    "table{border-collapse:collapse;margin:6px 0}th,td{text-align:left;padding:2px 10px 2px "
    "0}th{color:#555}"
    "img.sheet{max-width:960px;border:1px solid #ccc}";

// Records every chart's box in body[data-layout] once the page has laid out (read by tests).
const char* const kLayoutScript =
    "<script>window.addEventListener('load',function(){var out={};"
    "document.querySelectorAll('figure.chart').forEach(function(f){var r=f.getBoundingClientRect();"
    "out[f.id]=[Math.round(r.left),Math.round(r.top),Math.round(r.width),Math.round(r.height)];});"
    "document.body.setAttribute('data-layout',JSON.stringify(out));});</script>";

}  // namespace

std::string write_html_report(const HtmlReport& report, const std::string& dir) {
    std::ostringstream page;
    page
        << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>mstamp report: "
        << escape(report.title) << "</title><style>" << kStyle << "</style></head><body>\n";
    page << "<h1>mstamp report: " << escape(report.title) << "</h1><p>frames " << report.first
         << "–" << report.last << ", " << report.layers.size() << " layer(s)</p>\n";
    if (!report.contact_sheet.empty()) {
        page << "<h2>contact sheet</h2><img class=\"sheet\" alt=\"contact sheet\" "
                "src=\"data:image/png;base64,"
             << base64(core::read_file(report.contact_sheet)) << "\">\n";
    }
    for (size_t i = 0; i < report.layers.size(); ++i) {
        const HtmlLayer& l = report.layers[i];
        const std::string id = "layer" + std::to_string(i);
        page << "<h2>layer " << escape(l.name) << "</h2>\n" << figures_table(l);
        if (l.clusters) {
            const core::TrackFigures& f = *l.clusters;
            page << series_chart(id + "-clusters", "clusters alive and events per frame",
                                 report.first, report.last,
                                 {{"alive", as_doubles(f.alive), false},
                                  {"births", as_doubles(f.born), true},
                                  {"deaths", as_doubles(f.ended), true},
                                  {"splits", as_doubles(f.split), true},
                                  {"merges", as_doubles(f.merged), true}});
            if (l.tracks && !l.tracks->clusters.empty())
                page << life_histogram(id + "-lives", *l.tracks);
        }
        if (l.stamps && report.stamps) {
            page << stamp_timeline(id + "-timeline", *report.stamps, l.name, report.first,
                                   report.last);
            page << series_chart(id + "-pops", "stamps drawn and pops per frame", report.first,
                                 report.last,
                                 {{"stamps drawn", as_doubles(l.stamps->drawn), false},
                                  {"pops", as_doubles(l.stamps->pops), true}});
        }
    }
    if (!report.frames.empty()) {
        std::vector<double> assembly(size_t(report.last - report.first + 1), 0.0),
            base = assembly, render = assembly;
        for (const scenes::FrameReport& r : report.frames) {
            if (r.frame < report.first || r.frame > report.last) continue;
            const size_t k = size_t(r.frame - report.first);
            assembly[k] = r.assembly_seconds;
            base[k] = r.surfacing_seconds;
            render[k] = r.render_seconds;
        }
        page << "<h2>render cost</h2><p>" << report.frames.size()
             << " frame(s) carry render figures</p>\n";
        page << series_chart("render-seconds", "seconds per frame", report.first, report.last,
                             {{"render", render, true},
                              {"base geometry", base, true},
                              {"assembly", assembly, true}});
    }
    page << kLayoutScript << "\n</body></html>\n";

    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw Error(dir, "cannot make the folder: " + ec.message());
    const std::string path = (fs::path(dir) / "index.html").string();
    const std::string text = page.str();
    core::write_file_atomically(path, [&](std::ostream& os) { os << text; });
    return path;
}

}  // namespace mstamp::tools

// Farm plans: chunking missing frames, writing the batch scripts, keeping the submission record.
#include "tools/farm_plan.h"

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/io/frame_pattern.h"
#include "render/contact_sheet.h"
#include "scenes/shot.h"
#include "tools/slurm.h"

namespace mstamp::tools {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

std::vector<FarmChunk> plan_chunks(const std::vector<int>& frames, int chunk) {
    MSTAMP_CHECK(chunk >= 1);
    std::vector<FarmChunk> chunks;
    for (size_t i = 0; i < frames.size();) {
        FarmChunk c;
        c.task = int(chunks.size()) + 1;
        c.first = c.last = frames[i++];
        while (i < frames.size() && frames[i] == c.last + 1 && c.last - c.first + 1 < chunk)
            c.last = frames[i++];
        chunks.push_back(c);
    }
    return chunks;
}

std::string format_frames(const std::vector<int>& frames) {
    std::string s;
    for (size_t i = 0; i < frames.size();) {
        size_t j = i;
        while (j + 1 < frames.size() && frames[j + 1] == frames[j] + 1) ++j;
        if (!s.empty()) s += ", ";
        s += std::to_string(frames[i]);
        if (j > i) s += "-" + std::to_string(frames[j]);
        i = j + 1;
    }
    return s;
}

std::string FarmRecord::frame_path(int frame) const {
    return core::FramePattern(output_pattern).path(frame);
}

std::string FarmRecord::task_log(const std::string& job, int task) const {
    return log_dir() + "/render-" + job + "_" + std::to_string(task) + ".log";
}

std::string FarmRecord::job_log(const std::string& kind, const std::string& job) const {
    return log_dir() + "/" + kind + "-" + job + ".log";
}

std::string farm_record_path(const std::string& out_dir) {
    return out_dir + "/farm/submission.json";
}

FarmRecord read_farm_record(const std::string& path) {
    std::error_code ec;
    if (!fs::exists(path, ec))
        throw Error(path, "no farm submission here (run mstamp farm submit first)");
    FarmRecord r;
    try {
        const json j = json::parse(core::read_file(path));
        if (j.value("format", "") != "mstamp.farm/1")
            throw Error(path, "not an mstamp.farm/1 record");
        r.scene = j.at("scene").get<std::string>();
        r.mstamp = j.at("mstamp").get<std::string>();
        r.out_dir = j.at("out").get<std::string>();
        r.output_pattern = j.at("output").get<std::string>();
        r.first = j.at("frames").at(0).get<int>();
        r.last = j.at("frames").at(1).get<int>();
        r.chunk = j.at("chunk").get<int>();
        if (j.contains("spp")) r.spp = j.at("spp").get<int>();
        r.resolution = j.value("resolution", "");
        r.partition = j.value("partition", "");
        r.cpus = j.value("cpus", 0);
        for (const json& s : j.at("submissions")) {
            FarmSubmission sub;
            sub.number = s.at("number").get<int>();
            sub.submitted_at = s.value("submitted", "");
            sub.prepare_job = s.value("prepare_job", "");
            sub.render_job = s.value("render_job", "");
            sub.finish_job = s.value("finish_job", "");
            for (const json& c : s.at("chunks"))
                sub.chunks.push_back({c.at("task").get<int>(), c.at("frames").at(0).get<int>(),
                                      c.at("frames").at(1).get<int>()});
            r.submissions.push_back(std::move(sub));
        }
    } catch (const json::exception& e) {
        throw Error(path, std::string("malformed farm record: ") + e.what());
    }
    if (r.first > r.last || r.chunk < 1)
        throw Error(path, "malformed farm record: bad frames or chunk");
    return r;
}

void write_farm_record(const FarmRecord& r) {
    json j;
    j["format"] = "mstamp.farm/1";
    j["scene"] = r.scene;
    j["mstamp"] = r.mstamp;
    j["out"] = r.out_dir;
    j["output"] = r.output_pattern;
    j["frames"] = {r.first, r.last};
    j["chunk"] = r.chunk;
    if (r.spp) j["spp"] = *r.spp;
    if (!r.resolution.empty()) j["resolution"] = r.resolution;
    if (!r.partition.empty()) j["partition"] = r.partition;
    if (r.cpus > 0) j["cpus"] = r.cpus;
    j["submissions"] = json::array();
    for (const FarmSubmission& s : r.submissions) {
        json js;
        js["number"] = s.number;
        js["submitted"] = s.submitted_at;
        if (!s.prepare_job.empty()) js["prepare_job"] = s.prepare_job;
        js["render_job"] = s.render_job;
        js["finish_job"] = s.finish_job;
        js["chunks"] = json::array();
        for (const FarmChunk& c : s.chunks)
            js["chunks"].push_back({{"task", c.task}, {"frames", {c.first, c.last}}});
        j["submissions"].push_back(js);
    }
    const std::string text = j.dump(2) + "\n";
    core::write_file_atomically(r.record_path(), [&](std::ostream& out) { out << text; });
}

bool frame_complete(const std::string& path) { return scenes::is_complete_frame(path); }

std::vector<int> missing_frames(const FarmRecord& record) {
    std::vector<int> missing;
    for (int f = record.first; f <= record.last; ++f)
        if (!frame_complete(record.frame_path(f))) missing.push_back(f);
    return missing;
}

namespace {

std::string header(const FarmRecord& r, const std::string& kind, const std::string& log) {
    const std::string stem =
        fs::path(render::contact_sheet_path(r.output_pattern)).stem().stem().string();
    std::ostringstream s;
    s << "#!/bin/bash\n";
    s << "#SBATCH --job-name=mstamp-" << kind << "-" << stem << "\n";
    s << "#SBATCH --output=" << log << "\n";
    if (!r.partition.empty()) s << "#SBATCH --partition=" << r.partition << "\n";
    return s.str();
}

}  // namespace

FarmScripts farm_scripts(const FarmRecord& r, const FarmSubmission& sub, bool prepare) {
    const std::string note =
        "# mstamp farm submission " + std::to_string(sub.number) + " of " + r.scene + "\n";
    const std::string bin = shell_quote(r.mstamp);
    FarmScripts scripts;
    if (prepare) {
        std::ostringstream s;
        s << header(r, "prepare", r.log_dir() + "/prepare-%j.log") << note;
        s << "# Clustering and motion shaders once over the scene's whole range; the render tasks "
             "read the cache.\n";
        s << "set -euo pipefail\n";
        s << "exec " << bin << " prepare " << shell_quote(r.scene) << " --out "
          << shell_quote(r.cache_dir()) << "\n";
        scripts.prepare = s.str();
    }
    {
        std::ostringstream s;
        s << header(r, "render", r.log_dir() + "/render-%A_%a.log");
        s << "#SBATCH --array=1-" << sub.chunks.size() << "\n";
        if (r.cpus > 0) s << "#SBATCH --cpus-per-task=" << r.cpus << "\n";
        s << note << "# Array task i renders chunk i; --resume skips frames already complete.\n";
        s << "set -euo pipefail\n";
        s << "case \"${SLURM_ARRAY_TASK_ID:?this script runs as a Slurm array task}\" in\n";
        for (const FarmChunk& c : sub.chunks)
            s << "    " << c.task << ") frames=" << c.first << "-" << c.last << " ;;\n";
        s << "    *) echo \"mstamp farm: error: no chunk for array task $SLURM_ARRAY_TASK_ID\" "
             ">&2; exit 2 ;;\n";
        s << "esac\n";
        s << "threads=()\n";
        s << "if [ -n \"${SLURM_CPUS_PER_TASK:-}\" ]; then threads=(--threads "
             "\"$SLURM_CPUS_PER_TASK\"); fi\n";
        s << "echo \"mstamp farm: task $SLURM_ARRAY_TASK_ID renders frames $frames on "
             "$(hostname)\"\n";
        s << "exec " << bin << " render " << shell_quote(r.scene) << " --from "
          << shell_quote(r.cache_dir()) << " --frames \"$frames\" --out " << shell_quote(r.out_dir)
          << " --resume";
        if (r.spp) s << " --spp " << *r.spp;
        if (!r.resolution.empty()) s << " --resolution " << r.resolution;
        s << " \"${threads[@]}\"\n";
        scripts.render = s.str();
    }
    {
        std::ostringstream s;
        s << header(r, "finish", r.log_dir() + "/finish-%j.log") << note;
        s << "# Checks every frame of the shot and writes the contact sheet.\n";
        s << "set -euo pipefail\n";
        s << "exec " << bin << " farm finish " << shell_quote(r.out_dir) << "\n";
        scripts.finish = s.str();
    }
    return scripts;
}

}  // namespace mstamp::tools

// mstamp farm: renders a shot on a Slurm cluster (prepare once, frame chunks as a job array,
// a final check that writes the contact sheet), and reports how far it got.
#include <sys/stat.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>

#include "core/atomic_file.h"
#include "core/error.h"
#include "render/contact_sheet.h"
#include "render/display.h"
#include "scenes/render_limits.h"
#include "scenes/scene_desc.h"
#include "tools/commands.h"
#include "tools/farm_plan.h"
#include "tools/scene_input.h"
#include "tools/slurm.h"

namespace mstamp::tools {

// clang-format off
const char* const kFarmHelp =
    "usage: mstamp farm submit SCENE --chunk N [--out DIR] [--frames A-B] [--spp N]\n"
    "                          [--resolution WxH] [--partition P] [--cpus N] [--dry-run]\n"
    "       mstamp farm status OUTDIR\n"
    "       mstamp farm finish OUTDIR\n\n"
    "submit renders a shot on a Slurm cluster. OUTDIR is --out, else the folder of the scene's\n"
    "render.output pattern. It writes batch scripts into OUTDIR/farm/scripts/N (submission N)\n"
    "and submits with sbatch a prepare job (mstamp prepare: clustering and shaders once, into\n"
    "OUTDIR/farm/cache), an array job whose task i renders chunk i of N frames from that cache\n"
    "(afterok on prepare), and a finish job (afterok on the array) that checks every frame and\n"
    "writes the contact sheet. It prints the job ids. Submitting again renders only the frames\n"
    "that are missing (refused while jobs of the previous submission are queued or running) and\n"
    "reuses the cache when the scene has not changed since. --dry-run prints the scripts and\n"
    "submits nothing. --cpus sets --cpus-per-task (and mstamp's --threads). Logs go to\n"
    "OUTDIR/farm/logs; the record of the submissions to OUTDIR/farm/submission.json.\n\n"
    "status prints the frames done, running, pending and failed (from the frame files, squeue\n"
    "and sacct) and the error line of each failed job. finish (run by the last job) exits 1\n"
    "naming the missing frames, else writes OUTDIR/<name>.contact.png.\n";
// clang-format on

namespace {

namespace fs = std::filesystem;

std::string utc_now() {
    const std::time_t t = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&t, &tm);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
    return buf;
}

std::string self_executable() {
    std::error_code ec;
    const fs::path p = fs::read_symlink("/proc/self/exe", ec);
    if (ec) throw Error("/proc/self/exe", "cannot find the mstamp binary: " + ec.message());
    return p.string();
}

/// The scene's frame output pattern (render.output), absolute.
std::string scene_output_pattern(const scenes::SceneDesc& scene) {
    if (!scene.render)
        throw Error(scene.path + ":/render", "a farm render needs the scene's render section");
    return scene.render->output;
}

/// Last non-empty line of a log (the text after its last carriage return), or "".
std::string last_log_line(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::string line, last;
    while (std::getline(in, line)) {
        while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
        const size_t cr = line.rfind('\r');  // progress redraws: keep what was drawn last
        if (cr != std::string::npos) line = line.substr(cr + 1);
        if (!line.empty()) last = line;
    }
    return last;
}

bool is_failed_state(const std::string& s) {
    return !s.empty() && !is_active_state(s) && s != "COMPLETED";
}

/// Whether any job of the submission may still run.
std::vector<std::string> active_jobs(const FarmSubmission& sub) {
    const auto states = query_jobs({sub.prepare_job, sub.render_job, sub.finish_job});
    std::vector<std::string> active;
    for (const auto& [id, js] : states)
        if (is_active_state(js.state)) active.push_back(id + " " + js.state);
    return active;
}

void print_script(const std::string& path, const std::string& text) {
    std::printf("==> %s <==\n%s\n", path.c_str(), text.c_str());
}

int farm_submit(Args& args) {
    const std::string scene_arg = args.positional(1, "SCENE");
    const int chunk = args.integer("chunk", 0);
    const std::optional<std::string> out_arg = args.get("out");
    const auto range = args.frame_range("frames");
    const int spp = args.integer_in("spp", 0, 1, scenes::kMaxSamples);  // 0: not given
    const std::optional<std::pair<int, int>> size = args.resolution("resolution");
    const std::string resolution =
        size ? std::to_string(size->first) + "x" + std::to_string(size->second) : "";
    const std::string partition = args.get("partition").value_or("");
    const int cpus = args.integer("cpus", 0);
    const bool dry_run = args.flag("dry-run");
    args.finish(2);
    if (chunk < 1) args.fail("--chunk N (frames per array task, >= 1) is required");
    if (cpus < 0) args.fail("--cpus must be >= 1");
    if (!partition.empty() && partition.find_first_of(" \t\n'\"") != std::string::npos)
        args.fail("--partition '" + partition + "' is not a partition name");

    const scenes::SceneDesc scene = load_scene_with_warnings(scene_arg);
    FarmRecord r;
    r.scene = fs::weakly_canonical(fs::absolute(scene_arg)).string();
    r.mstamp = self_executable();
    const std::string pattern = scene_output_pattern(scene);
    r.out_dir = out_arg ? fs::absolute(*out_arg).lexically_normal().string()
                        : fs::path(pattern).parent_path().string();
    while (r.out_dir.size() > 1 && r.out_dir.back() == '/') r.out_dir.pop_back();
    if (r.out_dir.find_first_of(" \t\n%") != std::string::npos)
        args.fail("the output folder '" + r.out_dir +
                  "' holds a space or '%', which #SBATCH lines cannot carry");
    r.output_pattern = (fs::path(r.out_dir) / fs::path(pattern).filename()).string();
    r.first = range ? range->first : scene.frames.start;
    r.last = range ? range->second : scene.frames.end;
    if (r.first < scene.frames.start || r.last > scene.frames.end)
        args.fail("--frames " + std::to_string(r.first) + "-" + std::to_string(r.last) +
                  " is outside the scene's " + std::to_string(scene.frames.start) + "-" +
                  std::to_string(scene.frames.end));
    r.chunk = chunk;
    if (spp > 0) r.spp = spp;
    r.resolution = resolution;
    r.partition = partition;
    r.cpus = cpus;

    // An earlier submission into this folder: same scene only, none of its jobs still queued.
    std::error_code ec;
    bool reuse_cache = false;
    if (fs::exists(r.record_path(), ec)) {
        const FarmRecord previous = read_farm_record(r.record_path());
        if (previous.scene != r.scene)
            throw Error(r.record_path(), "this folder holds the farm render of " + previous.scene +
                                             ", not " + r.scene + "; choose another --out");
        r.submissions = previous.submissions;
        if (!r.submissions.empty() && find_on_path("squeue")) {
            const std::vector<std::string> active = active_jobs(r.submissions.back());
            if (!active.empty()) {
                std::string list;
                for (const std::string& a : active) list += (list.empty() ? "" : ", ") + a;
                throw Error(r.record_path(),
                            "submission " + std::to_string(r.submissions.back().number) +
                                " still has jobs queued or running (" + list +
                                "); wait for them or scancel them, then submit again");
            }
        }
        const std::string prepared = r.cache_dir() + "/prepared.json";
        const bool prepared_exists = fs::exists(prepared, ec);
        reuse_cache = prepared_exists &&
                      fs::last_write_time(prepared, ec) >= fs::last_write_time(r.scene, ec);
        if (prepared_exists && !reuse_cache)
            std::fprintf(stderr,
                         "warning: %s changed since it was prepared: preparing again; frames "
                         "already rendered are kept (delete them to render them again)\n",
                         r.scene.c_str());
    }

    const std::vector<int> missing = missing_frames(r);
    const int total = r.last - r.first + 1;
    if (missing.empty()) {
        std::printf("%s: all %d frames %d-%d are complete; nothing to submit\n", r.out_dir.c_str(),
                    total, r.first, r.last);
        return 0;
    }
    FarmSubmission sub;
    sub.number = r.submissions.empty() ? 1 : r.submissions.back().number + 1;
    sub.submitted_at = utc_now();
    sub.chunks = plan_chunks(missing, chunk);
    const FarmScripts scripts = farm_scripts(r, sub, !reuse_cache);
    // Each submission keeps its own scripts: farm/scripts/N/{prepare,render,finish}.sh.
    const std::string script_dir = r.farm_dir() + "/scripts/" + std::to_string(sub.number);
    const std::string prepare_path = script_dir + "/prepare.sh",
                      render_path = script_dir + "/render.sh",
                      finish_path = script_dir + "/finish.sh";
    std::printf(
        "mstamp farm: submission %d of %s, frames %d-%d: %zu to render (%s) in %zu task(s) of up "
        "to %d\n",
        sub.number, r.scene.c_str(), r.first, r.last, missing.size(),
        format_frames(missing).c_str(), sub.chunks.size(), chunk);
    if (reuse_cache) std::printf("  reusing the prepared cache %s\n", r.cache_dir().c_str());

    if (dry_run) {
        if (!scripts.prepare.empty()) print_script(prepare_path, scripts.prepare);
        print_script(render_path, scripts.render);
        print_script(finish_path, scripts.finish);
        std::printf("would run:\n");
        if (!scripts.prepare.empty()) std::printf("  sbatch --parsable %s\n", prepare_path.c_str());
        std::printf("  sbatch --parsable --kill-on-invalid-dep=yes%s %s\n",
                    scripts.prepare.empty() ? "" : " --dependency=afterok:<prepare>",
                    render_path.c_str());
        std::printf(
            "  sbatch --parsable --kill-on-invalid-dep=yes --dependency=afterok:<render> %s\n",
            finish_path.c_str());
        std::printf("dry run: nothing written, nothing submitted\n");
        return 0;
    }

    require_slurm_client("sbatch");
    core::make_directories(r.log_dir());
    auto write_script = [](const std::string& path, const std::string& text) {
        core::write_file_atomically(path, [&](std::ostream& out) { out << text; });
        ::chmod(path.c_str(), 0755);
    };
    if (!scripts.prepare.empty()) write_script(prepare_path, scripts.prepare);
    write_script(render_path, scripts.render);
    write_script(finish_path, scripts.finish);

    std::vector<std::string> submitted;
    try {
        if (!scripts.prepare.empty()) {
            sub.prepare_job = sbatch(prepare_path, {});
            submitted.push_back(sub.prepare_job);
        }
        std::vector<std::string> render_options = {"--kill-on-invalid-dep=yes"};
        if (!sub.prepare_job.empty())
            render_options.push_back("--dependency=afterok:" + sub.prepare_job);
        sub.render_job = sbatch(render_path, render_options);
        submitted.push_back(sub.render_job);
        sub.finish_job = sbatch(
            finish_path, {"--kill-on-invalid-dep=yes", "--dependency=afterok:" + sub.render_job});
        submitted.push_back(sub.finish_job);
    } catch (const Error&) {
        scancel(submitted);  // no half submission left queued
        throw;
    }
    r.submissions.push_back(sub);
    write_farm_record(r);
    if (!sub.prepare_job.empty()) std::printf("  prepare job %s\n", sub.prepare_job.c_str());
    std::printf("  render  job %s (array 1-%zu)\n", sub.render_job.c_str(), sub.chunks.size());
    std::printf("  finish  job %s\n", sub.finish_job.c_str());
    std::printf("follow with: mstamp farm status %s\n", r.out_dir.c_str());
    return 0;
}

int farm_status(Args& args) {
    const std::string out_dir =
        fs::absolute(args.positional(1, "OUTDIR")).lexically_normal().string();
    args.finish(2);
    const FarmRecord r = read_farm_record(farm_record_path(out_dir));
    const int total = r.last - r.first + 1;
    std::printf("%s: %s, frames %d-%d\n", r.out_dir.c_str(), r.scene.c_str(), r.first, r.last);
    if (r.submissions.empty()) {
        std::printf("no submission recorded\n");
        return 0;
    }
    const FarmSubmission& sub = r.submissions.back();
    const auto states = query_jobs({sub.prepare_job, sub.render_job, sub.finish_job});
    auto state_of = [&](const std::string& key) {
        auto it = states.find(key);
        return it == states.end() ? JobState{} : it->second;
    };
    auto describe = [](const JobState& js) {
        std::string s = js.state.empty() ? "unknown to the scheduler" : js.state;
        if (!js.reason.empty()) s += " (" + js.reason + ")";
        if (!js.exit_code.empty() && js.exit_code != "0:0") s += " exit " + js.exit_code;
        return s;
    };
    std::printf("submission %d of %zu, %s\n", sub.number, r.submissions.size(),
                sub.submitted_at.c_str());

    std::vector<int> done, running, pending, failed, unscheduled;
    std::vector<std::string> errors;
    const JobState prepare =
        sub.prepare_job.empty() ? JobState{"COMPLETED", "", ""} : state_of(sub.prepare_job);
    if (!sub.prepare_job.empty()) {
        std::printf("  prepare %s: %s\n", sub.prepare_job.c_str(), describe(prepare).c_str());
        const std::string log = r.job_log("prepare", sub.prepare_job);
        if (is_failed_state(prepare.state))
            errors.push_back("prepare " + sub.prepare_job + ": " + last_log_line(log) + "  [" +
                             log + "]");
    }
    std::map<int, const FarmChunk*> chunk_of;
    for (const FarmChunk& c : sub.chunks)
        for (int f = c.first; f <= c.last; ++f) chunk_of[f] = &c;
    std::map<int, JobState> task_states;
    for (const FarmChunk& c : sub.chunks) {
        const JobState js = state_of(sub.render_job + "_" + std::to_string(c.task));
        task_states[c.task] = js;
        const std::string log = r.task_log(sub.render_job, c.task);
        std::printf("  render %s_%d frames %d-%d: %s\n", sub.render_job.c_str(), c.task, c.first,
                    c.last, describe(js).c_str());
        const bool log_exists = fs::exists(log);
        if (is_failed_state(js.state) && log_exists)
            errors.push_back("render " + sub.render_job + "_" + std::to_string(c.task) + ": " +
                             last_log_line(log) + "  [" + log + "]");
    }
    const JobState finish = state_of(sub.finish_job);
    std::printf("  finish %s: %s\n", sub.finish_job.c_str(), describe(finish).c_str());
    if (is_failed_state(finish.state) && fs::exists(r.job_log("finish", sub.finish_job)))
        errors.push_back("finish " + sub.finish_job + ": " +
                         last_log_line(r.job_log("finish", sub.finish_job)));

    for (int f = r.first; f <= r.last; ++f) {
        if (frame_complete(r.frame_path(f))) {
            done.push_back(f);
            continue;
        }
        auto it = chunk_of.find(f);
        if (it == chunk_of.end()) {
            unscheduled.push_back(f);
            continue;
        }
        const JobState& js = task_states[it->second->task];
        if (js.state == "RUNNING" || js.state == "COMPLETING")
            running.push_back(f);
        else if (is_active_state(js.state))
            pending.push_back(f);
        else if (js.state.empty() && is_active_state(prepare.state))
            pending.push_back(f);
        else
            failed.push_back(f);  // ended (or forgotten by the scheduler) without its frame
    }
    std::printf("frames: %zu of %d done, %zu running, %zu pending, %zu failed", done.size(), total,
                running.size(), pending.size(), failed.size());
    if (!unscheduled.empty()) std::printf(", %zu missing and not submitted", unscheduled.size());
    std::printf("\n");
    if (!running.empty()) std::printf("  running: %s\n", format_frames(running).c_str());
    if (!failed.empty())
        std::printf("  failed: %s (submit again to render them)\n", format_frames(failed).c_str());
    if (!unscheduled.empty())
        std::printf("  not submitted: %s\n", format_frames(unscheduled).c_str());
    for (const std::string& e : errors) std::printf("error: %s\n", e.c_str());
    const std::string sheet = render::contact_sheet_path(r.output_pattern);
    if (fs::exists(sheet)) std::printf("contact sheet: %s\n", sheet.c_str());
    return 0;
}

int farm_finish(Args& args) {
    const std::string out_dir =
        fs::absolute(args.positional(1, "OUTDIR")).lexically_normal().string();
    args.finish(2);
    const FarmRecord r = read_farm_record(farm_record_path(out_dir));
    const std::vector<int> missing = missing_frames(r);
    const int total = r.last - r.first + 1;
    if (!missing.empty()) {
        std::fprintf(
            stderr, "mstamp farm finish: error: %zu of %d frames missing or incomplete in %s: %s\n",
            missing.size(), total, r.out_dir.c_str(), format_frames(missing).c_str());
        return 1;
    }
    std::vector<std::string> paths;
    std::vector<int> numbers;
    for (int f = r.first; f <= r.last; ++f) {
        paths.push_back(r.frame_path(f));
        numbers.push_back(f);
    }
    const std::string sheet = render::contact_sheet_path(r.output_pattern);
    // Through the scene's colour view (render.color), as `mstamp render` makes its sheet.
    const scenes::SceneDesc scene = load_scene_with_warnings(r.scene);
    const std::unique_ptr<render::DisplayTransform> view =
        render::make_display(scene.render ? scene.render->display : render::DisplayDesc{});
    render::ContactSheetOptions options;
    options.display = view.get();
    render::write_contact_sheet(paths, numbers, sheet, options);
    std::printf("%s: all %d frames %d-%d complete; contact sheet %s\n", r.out_dir.c_str(), total,
                r.first, r.last, sheet.c_str());
    return 0;
}

}  // namespace

int run_farm(Args& args) {
    const std::string verb = args.positional(0, "submit|status|finish");
    if (verb == "submit") return farm_submit(args);
    if (verb == "status") return farm_status(args);
    if (verb == "finish") return farm_finish(args);
    args.fail("unknown verb '" + verb + "' (submit, status or finish)");
}

}  // namespace mstamp::tools

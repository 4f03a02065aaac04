// A farm render's plan and record: frame chunks, the batch scripts, the submission history.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace mstamp::tools {

/// Frames one array task renders: the inclusive range first-last, as array task `task`.
struct FarmChunk {
    int task = 0;
    int first = 0;
    int last = 0;
};

/// Splits ascending frame numbers into array tasks: runs of consecutive frames, each cut into
/// ranges of at most `chunk` frames, tasks numbered from 1.
std::vector<FarmChunk> plan_chunks(const std::vector<int>& frames, int chunk);

/// Writes "1-3, 5, 8-9" for ascending frame numbers.
std::string format_frames(const std::vector<int>& frames);

/// One `mstamp farm submit`: its jobs and chunks.
struct FarmSubmission {
    int number = 0;
    std::string submitted_at;  ///< UTC, ISO 8601
    std::string prepare_job;   ///< empty when the cache of an earlier submission was reused
    std::string render_job;    ///< the array job
    std::string finish_job;
    std::vector<FarmChunk> chunks;
};

/// Everything about a farm render of one shot into one output folder (OUTDIR/farm/submission.json).
struct FarmRecord {
    std::string scene;           ///< absolute scene file
    std::string mstamp;          ///< absolute path of the mstamp binary the jobs run
    std::string out_dir;         ///< absolute output folder (frames go here)
    std::string output_pattern;  ///< absolute frame pattern, e.g. OUTDIR/shot.####.exr
    int first = 0;               ///< the shot's frame range
    int last = 0;
    int chunk = 1;
    std::optional<int> spp;
    std::string resolution;  ///< "WxH" or empty for the scene's
    std::string partition;   ///< empty for the cluster's default
    int cpus = 0;            ///< --cpus-per-task, 0 for the cluster's default
    std::vector<FarmSubmission> submissions;

    std::string farm_dir() const { return out_dir + "/farm"; }
    std::string log_dir() const { return farm_dir() + "/logs"; }
    std::string cache_dir() const { return farm_dir() + "/cache"; }
    std::string record_path() const { return farm_dir() + "/submission.json"; }
    /// The path of one frame's file.
    std::string frame_path(int frame) const;
    /// The log of array task `task` of `job`, and of a plain job.
    std::string task_log(const std::string& job, int task) const;
    std::string job_log(const std::string& kind, const std::string& job) const;
};

/// The record file of an output folder.
std::string farm_record_path(const std::string& out_dir);
/// Reads a record; throws mstamp::Error naming the file when absent or malformed.
FarmRecord read_farm_record(const std::string& path);
/// Writes the record atomically to its record_path().
void write_farm_record(const FarmRecord& record);

/// Whether `path` holds a complete frame (the test `mstamp render --resume` applies).
bool frame_complete(const std::string& path);
/// Frames of the record's range whose file is absent or incomplete, ascending.
std::vector<int> missing_frames(const FarmRecord& record);

/// The three batch scripts of a submission.
struct FarmScripts {
    std::string prepare;  ///< empty when the submission reuses the cache
    std::string render;
    std::string finish;
};

/// Writes the scripts' text for `submission` of `record` (#SBATCH lines carry names, logs,
/// partition, CPUs and the array; dependencies are given to sbatch at submission).
FarmScripts farm_scripts(const FarmRecord& record, const FarmSubmission& submission, bool prepare);

}  // namespace mstamp::tools

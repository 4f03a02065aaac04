// Talking to Slurm through its command-line clients: sbatch, squeue, sacct, scancel.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace mstamp::tools {

/// What a child process printed and how it ended.
struct ProcessResult {
    int code = -1;    ///< exit code; -1 when it could not be started or died of a signal
    std::string out;  ///< standard output
    std::string err;  ///< standard error
};

/// Runs `argv` (the program looked up on PATH) without a shell and captures its output.
ProcessResult run_process(const std::vector<std::string>& argv);

/// The absolute path of `program` on PATH, if there.
std::optional<std::string> find_on_path(const std::string& program);

/// Quotes a string for a POSIX shell script ('…' with embedded quotes escaped).
std::string shell_quote(const std::string& s);

/// Throws mstamp::Error (exit code 2) naming `program` when it is not on PATH.
void require_slurm_client(const std::string& program);

/// Submits a batch script with `sbatch --parsable OPTIONS SCRIPT` and returns the job id.
/// Throws mstamp::Error with sbatch's message when the submission is refused.
std::string sbatch(const std::string& script, const std::vector<std::string>& options);

/// `scancel` of the given jobs; failures are ignored (used to undo a half-made submission).
void scancel(const std::vector<std::string>& job_ids);

/// The scheduler's view of one job or array task.
struct JobState {
    std::string state;      ///< PENDING, RUNNING, COMPLETED, FAILED, CANCELLED, TIMEOUT, ...
    std::string reason;     ///< squeue's reason (Dependency, NonZeroExitCode, ...), may be empty
    std::string exit_code;  ///< "2:0" when sacct told it, else empty
};

/// States of the jobs `job_ids` and their array tasks, keyed "123" for a plain job and "123_4"
/// for task 4 of array 123. Asks `squeue -t all` first (jobs the controller still holds), then
/// `sacct` for the ids squeue no longer knows; ids neither knows are absent. Never throws:
/// a missing client or a cluster without accounting just leaves entries out.
std::map<std::string, JobState> query_jobs(const std::vector<std::string>& job_ids);

/// Whether a state means the job may still run (pending, running, suspended, requeued...).
bool is_active_state(const std::string& state);

}  // namespace mstamp::tools

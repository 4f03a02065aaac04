// Slurm clients run as child processes (no shell), their output parsed.
#include "tools/slurm.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "core/error.h"

namespace mstamp::tools {

ProcessResult run_process(const std::vector<std::string>& argv) {
    ProcessResult result;
    if (argv.empty()) return result;
    int out_pipe[2], err_pipe[2];
    if (::pipe2(out_pipe, O_CLOEXEC) != 0) return result;
    if (::pipe2(err_pipe, O_CLOEXEC) != 0) {
        ::close(out_pipe[0]);
        ::close(out_pipe[1]);
        return result;
    }
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    const pid_t pid = ::fork();
    if (pid == 0) {
        ::dup2(out_pipe[1], 1);
        ::dup2(err_pipe[1], 2);
        const int devnull = ::open("/dev/null", O_RDONLY);
        if (devnull >= 0) ::dup2(devnull, 0);
        ::execvp(args[0], args.data());
        const std::string msg = argv[0] + ": " + std::strerror(errno) + "\n";
        (void)!::write(2, msg.data(), msg.size());
        ::_exit(127);
    }
    ::close(out_pipe[1]);
    ::close(err_pipe[1]);
    if (pid < 0) {
        ::close(out_pipe[0]);
        ::close(err_pipe[0]);
        return result;
    }
    pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
    std::string* sinks[2] = {&result.out, &result.err};
    int open_count = 2;
    char buf[4096];
    while (open_count > 0) {
        if (::poll(fds, 2, -1) < 0) {
            if (errno == EINTR) continue;
            break;
        }
        for (int i = 0; i < 2; ++i) {
            if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
            const ssize_t n = ::read(fds[i].fd, buf, sizeof buf);
            if (n > 0) {
                sinks[i]->append(buf, size_t(n));
            } else if (n == 0 || errno != EINTR) {
                ::close(fds[i].fd);
                fds[i].fd = -1;
                --open_count;
            }
        }
    }
    for (const pollfd& f : fds)
        if (f.fd >= 0) ::close(f.fd);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    result.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return result;
}

std::optional<std::string> find_on_path(const std::string& program) {
    if (program.find('/') != std::string::npos)
        return ::access(program.c_str(), X_OK) == 0 ? std::optional(program) : std::nullopt;
    const char* path = std::getenv("PATH");
    std::stringstream dirs(path ? path : "/usr/local/bin:/usr/bin:/bin");
    std::string dir;
    while (std::getline(dirs, dir, ':')) {
        if (dir.empty()) dir = ".";
        const std::string candidate = dir + "/" + program;
        std::error_code ec;
        if (::access(candidate.c_str(), X_OK) == 0 &&
            std::filesystem::is_regular_file(candidate, ec))
            return candidate;
    }
    return std::nullopt;
}

std::string shell_quote(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

void require_slurm_client(const std::string& program) {
    if (!find_on_path(program))
        throw Error("mstamp farm",
                    program +
                        " not found on PATH: run this on a Slurm submit host (Debian: "
                        "apt-get install slurm-client), or use --dry-run to see the scripts");
}

namespace {

std::string trim(const std::string& s) {
    const size_t a = s.find_first_not_of(" \t\r\n");
    if (a == std::string::npos) return "";
    return s.substr(a, s.find_last_not_of(" \t\r\n") - a + 1);
}

std::string last_line(const std::string& text) {
    std::string t = trim(text);
    const size_t nl = t.rfind('\n');
    return nl == std::string::npos ? t : t.substr(nl + 1);
}

/// Expands an id as squeue/sacct print it ("12", "12_3", "12_[1-4,7%2]") into its keys.
std::vector<std::string> expand_job_id(const std::string& id) {
    const size_t us = id.find('_');
    if (us == std::string::npos || id.size() < us + 2 || id[us + 1] != '[') return {id};
    const std::string base = id.substr(0, us);
    std::string list = id.substr(us + 2);
    list = list.substr(0, list.find_first_of("]%"));
    std::vector<std::string> keys;
    std::stringstream parts(list);
    std::string part;
    while (std::getline(parts, part, ',')) {
        const size_t dash = part.find('-');
        const int a = std::atoi(part.c_str());
        const int b = dash == std::string::npos ? a : std::atoi(part.c_str() + dash + 1);
        for (int t = a; t <= b && t - a < 100000; ++t)
            keys.push_back(base + "_" + std::to_string(t));
    }
    return keys;
}

/// Parses "ID|STATE|REASON-or-EXITCODE" lines into `states`.
void parse_listing(const std::string& text, bool third_is_exit,
                   std::map<std::string, JobState>& states) {
    std::stringstream lines(text);
    std::string line;
    while (std::getline(lines, line)) {
        line = trim(line);
        const size_t p1 = line.find('|');
        if (line.empty() || p1 == std::string::npos) continue;
        const size_t p2 = line.find('|', p1 + 1);
        const std::string id = line.substr(0, p1);
        if (id.find('.') != std::string::npos) continue;  // job steps (12.batch)
        JobState js;
        js.state = line.substr(p1 + 1, p2 == std::string::npos ? std::string::npos : p2 - p1 - 1);
        js.state = js.state.substr(0, js.state.find(' '));  // "CANCELLED by 0"
        const std::string third = p2 == std::string::npos ? "" : line.substr(p2 + 1);
        (third_is_exit ? js.exit_code : js.reason) = third == "None" ? "" : third;
        for (const std::string& key : expand_job_id(id)) states[key] = js;
    }
}

}  // namespace

std::string sbatch(const std::string& script, const std::vector<std::string>& options) {
    std::vector<std::string> argv = {"sbatch", "--parsable"};
    argv.insert(argv.end(), options.begin(), options.end());
    argv.push_back(script);
    const ProcessResult r = run_process(argv);
    const std::string out = trim(r.out);
    if (r.code != 0 || out.empty()) {
        std::string why = last_line(r.err);
        if (why.empty()) why = "exit code " + std::to_string(r.code);
        throw Error(script, "sbatch refused the job: " + why);
    }
    const std::string id = last_line(out);
    return id.substr(0, id.find(';'));  // "123;cluster" on federated/multi-cluster setups
}

void scancel(const std::vector<std::string>& job_ids) {
    if (job_ids.empty()) return;
    std::vector<std::string> argv = {"scancel"};
    argv.insert(argv.end(), job_ids.begin(), job_ids.end());
    run_process(argv);
}

std::map<std::string, JobState> query_jobs(const std::vector<std::string>& job_ids) {
    std::map<std::string, JobState> states;
    for (const std::string& id : job_ids) {
        if (id.empty()) continue;
        // One id per call: squeue fails the whole call when one id is no longer known.
        const ProcessResult q =
            run_process({"squeue", "-h", "-r", "-t", "all", "-j", id, "-o", "%i|%T|%r"});
        if (q.code == 0 && !trim(q.out).empty()) {
            parse_listing(q.out, false, states);
            continue;
        }
        const ProcessResult a =
            run_process({"sacct", "-n", "-P", "-X", "-j", id, "-o", "JobID,State,ExitCode"});
        if (a.code == 0) parse_listing(a.out, true, states);
    }
    return states;
}

bool is_active_state(const std::string& state) {
    static const char* const active[] = {
        "PENDING",     "RUNNING",       "CONFIGURING", "COMPLETING", "SUSPENDED",
        "REQUEUED",    "RESIZING",      "SIGNALING",   "STAGE_OUT",  "REQUEUE_HOLD",
        "REQUEUE_FED", "RESV_DEL_HOLD", "STOPPED"};
    for (const char* a : active)
        if (state == a) return true;
    return false;
}

}  // namespace mstamp::tools

// Running the mstamp binary from tests: exit code and combined output.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace mstamp::test {

struct CliResult {
    int code = -1;
    std::string output;  ///< stdout and stderr together
};

/// Runs a shell command; its exit code and combined output.
inline CliResult shell(const std::string& cmd) {
    CliResult r;
    FILE* pipe = ::popen((cmd + " 2>&1").c_str(), "r");
    if (!pipe) return r;
    char buf[4096];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) r.output.append(buf, n);
    const int status = ::pclose(pipe);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

/// Runs `mstamp ARGS` through the shell (MSTAMP_BINARY is defined by the test target).
inline CliResult mstamp_cli(const std::string& args) { return shell(std::string(MSTAMP_BINARY) + " " + args); }

}  // namespace mstamp::test

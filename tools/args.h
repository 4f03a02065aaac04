// Command-line argument parsing for the subcommands.
#pragma once

#include <optional>
#include <set>
#include <string>
#include <vector>

namespace mstamp::tools {

/// The arguments of one subcommand: positionals and `--name value` / `--flag` options.
/// Reading an option marks it used; `finish()` rejects options nobody read. Errors are
/// mstamp::Error located at "mstamp COMMAND" (exit code 2).
class Args {
public:
    Args(std::string command, std::vector<std::string> argv, std::set<std::string> flags);

    const std::string& command() const { return m_command; }
    const std::vector<std::string>& positional() const { return m_positional; }
    /// The n-th positional, or a usage error naming `what`.
    const std::string& positional(size_t n, const std::string& what) const;

    std::optional<std::string> get(const std::string& name);
    /// Every value of a repeatable option, in order.
    std::vector<std::string> all(const std::string& name);
    std::string require(const std::string& name);
    double number(const std::string& name, double fallback);
    std::optional<double> number(const std::string& name);
    int integer(const std::string& name, int fallback);
    bool flag(const std::string& name);
    /// Parses "A-B" or "A" into an inclusive frame range.
    std::optional<std::pair<int, int>> frame_range(const std::string& name);
    /// Parses "WxH" within the render size limits (scenes/render_limits.h), or a usage error.
    std::optional<std::pair<int, int>> resolution(const std::string& name);
    /// An integer in [lo, hi], or `fallback` when absent; a usage error naming the range.
    int integer_in(const std::string& name, int fallback, int lo, int hi);

    /// Throws for any option that was given but not read, or extra positionals beyond `max`.
    void finish(size_t max_positional);

    [[noreturn]] void fail(const std::string& message) const;

private:
    std::string m_command;
    std::vector<std::string> m_positional;
    std::vector<std::pair<std::string, std::string>> m_options;
    std::set<std::string> m_used;
};

}  // namespace mstamp::tools

// The single exception type for bad input, and the invariant check for programmer errors.
#pragma once

#include <stdexcept>
#include <string>

namespace mstamp {

/// Bad input (a malformed file, a wrong parameter, a broken shader). `what()` reads
/// "where: message", e.g. "water.0042.ply: header declares 50000 vertices, file ends after 31211".
class Error : public std::runtime_error {
public:
    Error(std::string where, const std::string& message)
        : std::runtime_error(where.empty() ? message : where + ": " + message),
          m_where(std::move(where)),
          m_message(message) {}

    /// The file (and place inside it) the error is about; may be empty.
    const std::string& where() const { return m_where; }
    /// The message without its location.
    const std::string& message() const { return m_message; }

private:
    std::string m_where;
    std::string m_message;
};

/// Rethrows `e` with more context in front of its location ("while loading brush ...: ").
[[noreturn]] inline void rethrow_with_context(const Error& e, const std::string& context) {
    throw Error(context + (e.where().empty() ? "" : ": " + e.where()), e.message());
}

namespace detail {
[[noreturn]] void check_failed(const char* expr, const char* file, int line);
}

}  // namespace mstamp

/// Aborts with the expression when an internal invariant is broken (never for bad input).
#define MSTAMP_CHECK(x)                                                 \
    do {                                                                \
        if (!(x)) ::mstamp::detail::check_failed(#x, __FILE__, __LINE__); \
    } while (0)

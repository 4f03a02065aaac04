// Shared by the libFuzzer targets: the input as a string, and the one rule every target checks,
// that bad input ends in mstamp::Error (any other exception escapes and is reported as a crash).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.h"

namespace mstamp::fuzz {

/// The fuzzer's bytes as a string.
inline std::string bytes(const uint8_t* data, size_t size) {
    return std::string(reinterpret_cast<const char*>(data), size);
}

/// Runs `fn`; mstamp::Error (the documented answer to bad input) is swallowed, anything else
/// propagates to libFuzzer, which reports it with the input that caused it.
template <typename Fn>
void expect_loaded_or_error(Fn&& fn) {
    try {
        fn();
    } catch (const Error&) {
    }
}

}  // namespace mstamp::fuzz

// JSON pointer tokens (RFC 6901), for messages that name a place in a JSON file.
#pragma once

#include <string>

namespace mstamp::core {

/// `key` escaped as one JSON pointer token: "~" becomes "~0" and "/" becomes "~1".
inline std::string json_pointer_token(const std::string& key) {
    std::string out;
    out.reserve(key.size());
    for (char c : key) {
        if (c == '~') out += "~0";
        else if (c == '/') out += "~1";
        else out += c;
    }
    return out;
}

}  // namespace mstamp::core

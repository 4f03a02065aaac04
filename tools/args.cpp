// Command-line argument parsing.
#include "tools/args.h"

#include <charconv>
#include <cmath>

#include "core/error.h"
#include "scenes/render_limits.h"

namespace mstamp::tools {

Args::Args(std::string command, std::vector<std::string> argv, std::set<std::string> flags)
    : m_command(std::move(command)) {
    for (size_t i = 0; i < argv.size(); ++i) {
        const std::string& a = argv[i];
        if (a.size() > 2 && a.compare(0, 2, "--") == 0) {
            std::string name = a.substr(2);
            std::string value;
            const size_t eq = name.find('=');
            if (eq != std::string::npos) {
                value = name.substr(eq + 1);
                name = name.substr(0, eq);
            } else if (flags.count(name)) {
                value = "1";
            } else {
                if (i + 1 >= argv.size()) fail("option --" + name + " needs a value");
                value = argv[++i];
            }
            m_options.emplace_back(name, value);
        } else {
            m_positional.push_back(a);
        }
    }
}

void Args::fail(const std::string& message) const {
    throw Error("mstamp " + m_command, message + " (see mstamp " + m_command + " --help)");
}

const std::string& Args::positional(size_t n, const std::string& what) const {
    if (n >= m_positional.size()) fail("missing " + what);
    return m_positional[n];
}

std::optional<std::string> Args::get(const std::string& name) {
    m_used.insert(name);
    std::optional<std::string> value;
    for (const auto& [k, v] : m_options)
        if (k == name) value = v;  // the last occurrence wins
    return value;
}

std::vector<std::string> Args::all(const std::string& name) {
    m_used.insert(name);
    std::vector<std::string> values;
    for (const auto& [k, v] : m_options)
        if (k == name) values.push_back(v);
    return values;
}

std::string Args::require(const std::string& name) {
    auto v = get(name);
    if (!v) fail("missing --" + name);
    return *v;
}

std::optional<double> Args::number(const std::string& name) {
    auto v = get(name);
    if (!v) return std::nullopt;
    double d = 0;
    auto [p, ec] = std::from_chars(v->data(), v->data() + v->size(), d);
    if (ec != std::errc() || p != v->data() + v->size() || !std::isfinite(d))
        fail("--" + name + " expects a number, got '" + *v + "'");
    return d;
}

double Args::number(const std::string& name, double fallback) { return number(name).value_or(fallback); }

int Args::integer(const std::string& name, int fallback) {
    auto v = get(name);
    if (!v) return fallback;
    int i = 0;
    auto [p, ec] = std::from_chars(v->data(), v->data() + v->size(), i);
    if (ec != std::errc() || p != v->data() + v->size())
        fail("--" + name + " expects an integer, got '" + *v + "'");
    return i;
}

bool Args::flag(const std::string& name) { return get(name).has_value(); }

std::optional<std::pair<int, int>> Args::frame_range(const std::string& name) {
    auto v = get(name);
    if (!v) return std::nullopt;
    const std::string& s = *v;
    int a = 0, b = 0;
    const char* end = s.data() + s.size();
    auto [p, ec] = std::from_chars(s.data(), end, a);
    if (ec != std::errc()) fail("--" + name + " expects A-B, got '" + s + "'");
    if (p == end) return std::make_pair(a, a);
    if (*p != '-') fail("--" + name + " expects A-B, got '" + s + "'");
    auto [q, ec2] = std::from_chars(p + 1, end, b);
    if (ec2 != std::errc() || q != end) fail("--" + name + " expects A-B, got '" + s + "'");
    if (b < a) fail("--" + name + " range " + s + " is reversed");
    if ((long long)b - a + 1 > scenes::kMaxFrameCount)
        fail("--" + name + " " + s + " spans more than " + std::to_string(scenes::kMaxFrameCount) +
             " frames");
    return std::make_pair(a, b);
}

std::optional<std::pair<int, int>> Args::resolution(const std::string& name) {
    auto v = get(name);
    if (!v) return std::nullopt;
    const std::string& s = *v;
    const size_t x = s.find_first_of("xX");
    long long w = 0, h = 0;
    const char* end = s.data() + s.size();
    bool ok = x != std::string::npos;
    if (ok) {
        auto [p, ec] = std::from_chars(s.data(), s.data() + x, w);
        auto [q, ec2] = std::from_chars(s.data() + x + 1, end, h);
        ok = ec == std::errc() && p == s.data() + x && ec2 == std::errc() && q == end;
    }
    if (!ok) fail("--" + name + " must be WxH (e.g. 640x360), got '" + s + "'");
    const std::string why = scenes::check_image_size(w, h);
    if (!why.empty()) fail("--" + name + " " + why);
    return std::make_pair(int(w), int(h));
}

int Args::integer_in(const std::string& name, int fallback, int lo, int hi) {
    auto v = get(name);
    if (!v) return fallback;
    const int i = integer(name, fallback);
    if (i < lo || i > hi)
        fail("--" + name + " must be in [" + std::to_string(lo) + ", " + std::to_string(hi) +
             "], got " + *v);
    return i;
}

void Args::finish(size_t max_positional) {
    for (const auto& [k, v] : m_options)
        if (!m_used.count(k)) fail("unknown option --" + k);
    if (m_positional.size() > max_positional) fail("unexpected argument '" + m_positional[max_positional] + "'");
}

}  // namespace mstamp::tools

// Selection rules: JSON and command-line parsing, feature checks, and mask evaluation.
#include "core/selection.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/json_pointer.h"

namespace mstamp::core {

namespace {

using nlohmann::json;

struct OpName {
    const char* key;
    CompareOp op;
};
constexpr OpName kOps[] = {{"lt", CompareOp::Lt}, {"le", CompareOp::Le}, {"gt", CompareOp::Gt},
                           {"ge", CompareOp::Ge}, {"eq", CompareOp::Eq}, {"ne", CompareOp::Ne},
                           {"in", CompareOp::In}};

std::string type_name(const json& j) { return j.type_name(); }

class JsonRuleParser {
  public:
    explicit JsonRuleParser(std::string file) : m_file(std::move(file)) {}

    Rule parse(const json& j, const std::string& pointer) const {
        if (!j.is_object()) fail(pointer, "a rule must be an object, got " + type_name(j));
        for (const char* combinator : {"all", "any", "not"}) {
            if (!j.contains(combinator)) continue;
            for (const auto& [key, value] : j.items())
                if (key != combinator)
                    fail(pointer + "/" + json_pointer_token(key),
                         "unexpected key '" + key + "' beside '" + combinator + "'");
            return parse_combination(combinator, j.at(combinator), pointer + "/" + combinator);
        }
        if (!j.contains("feature"))
            fail(pointer,
                 "a rule needs 'feature' (with lt, le, gt, ge, eq, ne or in), 'all', 'any' or "
                 "'not'");
        return parse_comparison(j, pointer);
    }

  private:
    [[noreturn]] void fail(const std::string& pointer, const std::string& message) const {
        throw Error(m_file + ":" + (pointer.empty() ? "/" : pointer), message);
    }

    std::string where(const std::string& pointer) const { return m_file + ":" + pointer; }

    Rule parse_combination(const std::string& kind, const json& value,
                           const std::string& pointer) const {
        Rule r;
        r.where = where(pointer);
        if (kind == "not") {
            r.kind = Rule::Kind::Not;
            r.children.push_back(parse(value, pointer));
            return r;
        }
        r.kind = kind == "all" ? Rule::Kind::All : Rule::Kind::Any;
        if (!value.is_array())
            fail(pointer, "'" + kind + "' takes an array of rules, got " + type_name(value));
        for (size_t i = 0; i < value.size(); ++i)
            r.children.push_back(parse(value[i], pointer + "/" + std::to_string(i)));
        return r;
    }

    double number(const json& v, const std::string& pointer) const {
        if (!v.is_number()) fail(pointer, "expected a number, got " + type_name(v));
        const double d = v.get<double>();
        if (!std::isfinite(d)) fail(pointer, "expected a finite number");
        return d;
    }

    Rule parse_comparison(const json& j, const std::string& pointer) const {
        const json& f = j.at("feature");
        if (!f.is_string())
            fail(pointer + "/feature", "expected a feature name, got " + type_name(f));
        const std::string feature = f.get<std::string>();
        if (feature.empty()) fail(pointer + "/feature", "the feature name is empty");

        std::vector<Rule> leaves;
        for (const auto& [key, value] : j.items()) {
            if (key == "feature") continue;
            const std::string p = pointer + "/" + json_pointer_token(key);
            const std::string& name = key;  // (clang 14 cannot capture a structured binding)
            const auto op = std::find_if(std::begin(kOps), std::end(kOps),
                                         [&](const OpName& o) { return name == o.key; });
            if (op == std::end(kOps))
                fail(p, "unknown key '" + key + "' (expected lt, le, gt, ge, eq, ne or in)");
            Rule leaf;
            leaf.kind = Rule::Kind::Compare;
            leaf.where = where(pointer + "/feature");
            leaf.feature = feature;
            leaf.op = op->op;
            if (op->op == CompareOp::In) {
                if (!value.is_array() || value.size() != 2)
                    fail(p, "'in' takes [low, high], got " + value.dump());
                leaf.value = number(value[0], p + "/0");
                leaf.high = number(value[1], p + "/1");
                if (leaf.value > leaf.high) fail(p, "'in' range is empty: low > high");
            } else {
                leaf.value = number(value, p);
            }
            leaves.push_back(std::move(leaf));
        }
        if (leaves.empty())
            fail(pointer,
                 "rule on '" + feature + "' has no comparison (lt, le, gt, ge, eq, ne or in)");
        if (leaves.size() == 1) return std::move(leaves.front());
        Rule all;
        all.kind = Rule::Kind::All;
        all.where = where(pointer);
        all.children = std::move(leaves);
        return all;
    }

    std::string m_file;
};

std::string_view trim(std::string_view s) {
    while (!s.empty() && std::isspace((unsigned char)s.front())) s.remove_prefix(1);
    while (!s.empty() && std::isspace((unsigned char)s.back())) s.remove_suffix(1);
    return s;
}

std::vector<std::string_view> split(std::string_view s, char sep) {
    std::vector<std::string_view> parts;
    size_t start = 0;
    for (size_t i = 0; i <= s.size(); ++i) {
        if (i == s.size() || s[i] == sep) {
            parts.push_back(s.substr(start, i - start));
            start = i + 1;
        }
    }
    return parts;
}

bool parse_number(std::string_view s, double& out) {
    s = trim(s);
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    return ec == std::errc() && ptr == s.data() + s.size() && !s.empty() && std::isfinite(out);
}

/// One `[!]FEATURE OP NUMBER` or `[!]FEATURE in A..B` alternative of the compact form.
Rule parse_compact_comparison(std::string_view text, const std::string& where) {
    const std::string loc = where + " '" + std::string(text) + "'";
    std::string_view s = trim(text);
    bool is_negated = false;
    if (!s.empty() && s.front() == '!') {
        is_negated = true;
        s = trim(s.substr(1));
    }
    if (s.empty()) throw Error(where, "empty term in the selection rule");
    Rule leaf;
    leaf.kind = Rule::Kind::Compare;
    leaf.where = loc;
    const size_t in_pos = s.find(" in ");
    if (in_pos != std::string_view::npos) {
        leaf.feature = std::string(trim(s.substr(0, in_pos)));
        leaf.op = CompareOp::In;
        const std::string_view range = trim(s.substr(in_pos + 4));
        const size_t dots = range.find("..");
        if (dots == std::string_view::npos || !parse_number(range.substr(0, dots), leaf.value) ||
            !parse_number(range.substr(dots + 2), leaf.high))
            throw Error(loc, "expected 'FEATURE in LOW..HIGH'");
        if (leaf.value > leaf.high) throw Error(loc, "range is empty: low > high");
    } else {
        const size_t op_pos = s.find_first_of("<>=!");
        if (op_pos == std::string_view::npos)
            throw Error(
                loc,
                "expected FEATURE OP NUMBER with OP one of < <= > >= == != (or FEATURE in A..B)");
        leaf.feature = std::string(trim(s.substr(0, op_pos)));
        std::string_view rest = s.substr(op_pos);
        struct Sym {
            const char* text;
            CompareOp op;
        };
        // Two-character operators first so "<=" is not read as "<".
        constexpr Sym kSyms[] = {{"<=", CompareOp::Le}, {">=", CompareOp::Ge},
                                 {"==", CompareOp::Eq}, {"!=", CompareOp::Ne},
                                 {"<", CompareOp::Lt},  {">", CompareOp::Gt},
                                 {"=", CompareOp::Eq}};
        const Sym* sym = nullptr;
        for (const Sym& k : kSyms)
            if (rest.substr(0, std::char_traits<char>::length(k.text)) == k.text) {
                sym = &k;
                break;
            }
        if (!sym) throw Error(loc, "unknown operator at '" + std::string(rest) + "'");
        leaf.op = sym->op;
        if (!parse_number(rest.substr(std::char_traits<char>::length(sym->text)), leaf.value))
            throw Error(loc, "expected a number after the operator");
    }
    if (leaf.feature.empty()) throw Error(loc, "missing feature name");
    if (leaf.feature.find_first_of(" \t<>=!") != std::string::npos)
        throw Error(loc, "malformed feature name '" + leaf.feature + "'");
    if (!is_negated) return leaf;
    Rule r;
    r.kind = Rule::Kind::Not;
    r.where = loc;
    r.children.push_back(std::move(leaf));
    return r;
}

void collect_features(const Rule& r, std::vector<std::string>& out) {
    if (r.kind == Rule::Kind::Compare) {
        if (std::find(out.begin(), out.end(), r.feature) == out.end()) out.push_back(r.feature);
        return;
    }
    for (const Rule& c : r.children) collect_features(c, out);
}

/// How a node's result combines with what the output buffer already holds.
enum class Combine { Set, And, Or };

template <typename Pred>
void apply(const float* v, uint8_t* out, size_t n, Combine mode, Pred pred) {
    // Branch-free loops over plain arrays so the compiler vectorises them.
    switch (mode) {
        case Combine::Set:
            for (size_t i = 0; i < n; ++i) out[i] = uint8_t(pred(v[i]));
            break;
        case Combine::And:
            for (size_t i = 0; i < n; ++i) out[i] &= uint8_t(pred(v[i]));
            break;
        case Combine::Or:
            for (size_t i = 0; i < n; ++i) out[i] |= uint8_t(pred(v[i]));
            break;
    }
}

void evaluate_compare(const Rule& r, const FeatureTable& table, uint8_t* out, Combine mode) {
    const Attribute* column = table.find(r.feature);
    if (!column) throw Error(r.where, "unknown feature '" + r.feature + "'");
    MSTAMP_CHECK(column->values.size() == table.point_count);
    const float* v = column->values.data();
    const size_t n = table.point_count;
    // Compare in float: a column value written as 0.4 equals the rule's 0.4.
    const float a = float(r.value), b = float(r.high);
    switch (r.op) {
        case CompareOp::Lt:
            apply(v, out, n, mode, [a](float x) { return x < a; });
            break;
        case CompareOp::Le:
            apply(v, out, n, mode, [a](float x) { return x <= a; });
            break;
        case CompareOp::Gt:
            apply(v, out, n, mode, [a](float x) { return x > a; });
            break;
        case CompareOp::Ge:
            apply(v, out, n, mode, [a](float x) { return x >= a; });
            break;
        case CompareOp::Eq:
            apply(v, out, n, mode, [a](float x) { return x == a; });
            break;
        case CompareOp::Ne:
            apply(v, out, n, mode, [a](float x) { return !(x == a); });
            break;
        case CompareOp::In:
            apply(v, out, n, mode, [a, b](float x) { return (x >= a) & (x <= b); });
            break;
    }
}

void evaluate_into(const Rule& r, const FeatureTable& table, uint8_t* out, Combine mode) {
    const size_t n = table.point_count;
    if (r.kind == Rule::Kind::Compare) {
        evaluate_compare(r, table, out, mode);
        return;
    }
    if (mode != Combine::Set) {
        // A nested combination: compute it apart, then fold it in.
        std::vector<uint8_t> tmp(n);
        evaluate_into(r, table, tmp.data(), Combine::Set);
        if (mode == Combine::And)
            for (size_t i = 0; i < n; ++i) out[i] &= tmp[i];
        else
            for (size_t i = 0; i < n; ++i) out[i] |= tmp[i];
        return;
    }
    switch (r.kind) {
        case Rule::Kind::All:
            std::fill(out, out + n, uint8_t(1));
            for (const Rule& c : r.children) evaluate_into(c, table, out, Combine::And);
            break;
        case Rule::Kind::Any:
            std::fill(out, out + n, uint8_t(0));
            for (const Rule& c : r.children) evaluate_into(c, table, out, Combine::Or);
            break;
        case Rule::Kind::Not:
            MSTAMP_CHECK(r.children.size() == 1);
            evaluate_into(r.children.front(), table, out, Combine::Set);
            for (size_t i = 0; i < n; ++i) out[i] ^= uint8_t(1);
            break;
        case Rule::Kind::Compare:
            break;
    }
}

}  // namespace

Rule parse_rule_json(const std::string& json_text, const std::string& file,
                     const std::string& base_pointer) {
    json j;
    try {
        j = json::parse(json_text, nullptr, /*allow_exceptions=*/true, /*ignore_comments=*/true);
    } catch (const json::parse_error& e) {
        throw Error(file + ":" + (base_pointer.empty() ? "/" : base_pointer),
                    "invalid JSON rule at byte " + std::to_string(e.byte) + ": " + e.what());
    } catch (const json::exception& e) {  // a number out of range (1e400)
        throw Error(file + ":" + (base_pointer.empty() ? "/" : base_pointer),
                    std::string("invalid JSON rule: ") + e.what());
    }
    return JsonRuleParser(file).parse(j, base_pointer);
}

Rule parse_rule(const std::string& text, const std::string& where) {
    const std::string_view s = trim(text);
    if (s.empty()) throw Error(where, "empty selection rule");
    if (s.front() == '{') return parse_rule_json(std::string(s), where, "");
    Rule all;
    all.kind = Rule::Kind::All;
    all.where = where;
    for (std::string_view term : split(s, ',')) {
        Rule any;
        any.kind = Rule::Kind::Any;
        any.where = where;
        for (std::string_view alt : split(term, '|'))
            any.children.push_back(parse_compact_comparison(alt, where));
        all.children.push_back(any.children.size() == 1 ? std::move(any.children.front())
                                                        : std::move(any));
    }
    return all.children.size() == 1 ? std::move(all.children.front()) : all;
}

std::vector<std::string> rule_features(const Rule& rule) {
    std::vector<std::string> out;
    collect_features(rule, out);
    return out;
}

void check_rule_features(const Rule& rule, const std::vector<std::string>& available) {
    if (rule.kind == Rule::Kind::Compare) {
        if (std::find(available.begin(), available.end(), rule.feature) == available.end())
            throw Error(rule.where, "unknown feature '" + rule.feature + "'");
        return;
    }
    for (const Rule& c : rule.children) check_rule_features(c, available);
}

std::vector<uint8_t> evaluate_rule(const Rule& rule, const FeatureTable& table) {
    std::vector<uint8_t> mask(table.point_count);
    evaluate_into(rule, table, mask.data(), Combine::Set);
    return mask;
}

std::vector<uint8_t> select_by_score(const std::vector<float>& scores, double threshold) {
    std::vector<uint8_t> mask(scores.size());
    const float t = float(threshold);
    for (size_t i = 0; i < scores.size(); ++i) mask[i] = uint8_t(scores[i] >= t);
    return mask;
}

size_t selected_count(const std::vector<uint8_t>& mask) {
    size_t n = 0;
    for (uint8_t m : mask) n += m;
    return n;
}

}  // namespace mstamp::core

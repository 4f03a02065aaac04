// Located JSON reading with used-key tracking and collected errors.
#include "core/io/json_reader.h"

#include <algorithm>
#include <limits>
#include <cmath>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json_pointer.h"

namespace mstamp::core {

namespace {

std::string type_name(const nlohmann::json& j) {
    if (j.is_null()) return "null";
    if (j.is_boolean()) return "a boolean";
    if (j.is_number()) return "a number";
    if (j.is_string()) return "a string";
    if (j.is_array()) return "an array";
    return "an object";
}

size_t edit_distance(const std::string& a, const std::string& b) {
    std::vector<size_t> row(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
        size_t diag = row[0];
        row[0] = i;
        for (size_t j = 1; j <= b.size(); ++j) {
            const size_t up = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
            diag = up;
        }
    }
    return row[b.size()];
}

std::string format_number(double v) {
    std::ostringstream ss;
    ss << v;
    return ss.str();
}

}  // namespace

std::optional<std::string> closest_match(const std::string& word, const std::vector<std::string>& candidates) {
    std::optional<std::string> best;
    size_t best_d = std::max<size_t>(2, word.size() / 3) + 1;
    for (const std::string& c : candidates) {
        const size_t d = edit_distance(word, c);
        if (d < best_d) {
            best_d = d;
            best = c;
        }
    }
    return best;
}

JsonNode::JsonNode(JsonDocument* doc, const nlohmann::json* value, std::string pointer)
    : m_doc(doc), m_value(value), m_pointer(std::move(pointer)), m_used(std::make_shared<std::set<std::string>>()) {}

std::string JsonNode::where() const { return m_doc->file() + ":" + (m_pointer.empty() ? "/" : m_pointer); }

void JsonNode::error(const std::string& message) const { m_doc->add_error(where() + ": " + message); }

void JsonNode::error_at(const std::string& key, const std::string& message) const {
    m_doc->add_error(m_doc->file() + ":" + m_pointer + "/" + json_pointer_token(key) + ": " + message);
}

void JsonNode::record(const std::string& located_message) const { m_doc->add_error(located_message); }

void JsonNode::warning(const std::string& message) const { m_doc->add_warning(where() + ": " + message); }

bool JsonNode::has(const std::string& key) const { return m_value->is_object() && m_value->contains(key); }

JsonNode JsonNode::child(const std::string& key) const {
    return JsonNode(m_doc, &(*m_value)[key], m_pointer + "/" + json_pointer_token(key));
}

std::optional<JsonNode> JsonNode::get(const std::string& key) {
    m_used->insert(key);
    if (!has(key)) return std::nullopt;
    return child(key);
}

std::optional<JsonNode> JsonNode::require(const std::string& key) {
    auto node = get(key);
    if (!node) error("missing key '" + key + "'");
    return node;
}

std::vector<JsonNode> JsonNode::elements() {
    std::vector<JsonNode> out;
    if (!m_value->is_array()) {
        error("must be an array, got " + type_name(*m_value));
        return out;
    }
    for (size_t i = 0; i < m_value->size(); ++i)
        out.emplace_back(m_doc, &(*m_value)[i], m_pointer + "/" + std::to_string(i));
    return out;
}

std::vector<std::pair<std::string, JsonNode>> JsonNode::members() {
    std::vector<std::pair<std::string, JsonNode>> out;
    if (!m_value->is_object()) {
        error("must be an object, got " + type_name(*m_value));
        return out;
    }
    for (auto it = m_value->begin(); it != m_value->end(); ++it) {
        m_used->insert(it.key());
        out.emplace_back(it.key(), child(it.key()));
    }
    return out;
}

double JsonNode::as_number(double fallback) {
    if (!m_value->is_number()) {
        error("must be a number, got " + type_name(*m_value));
        return fallback;
    }
    return m_value->get<double>();
}

std::string JsonNode::as_string(const std::string& fallback) {
    if (!m_value->is_string()) {
        error("must be a string, got " + type_name(*m_value));
        return fallback;
    }
    return m_value->get<std::string>();
}

glm::vec3 JsonNode::as_vec3(const glm::vec3& fallback) {
    if (!m_value->is_array() || m_value->size() != 3 ||
        !std::all_of(m_value->begin(), m_value->end(), [](const nlohmann::json& j) { return j.is_number(); })) {
        error("must be an array of 3 numbers, got " + (m_value->is_array() ? "an array of " + std::to_string(m_value->size()) : type_name(*m_value)));
        return fallback;
    }
    return {(*m_value)[0].get<float>(), (*m_value)[1].get<float>(), (*m_value)[2].get<float>()};
}

std::optional<double> JsonNode::number(const std::string& key) {
    auto node = get(key);
    if (!node) return std::nullopt;
    if (!node->is_number()) {
        node->error("must be a number, got " + type_name(node->json()));
        return std::nullopt;
    }
    return node->json().get<double>();
}

double JsonNode::number(const std::string& key, double fallback) { return number(key).value_or(fallback); }

int JsonNode::integer(const std::string& key, int fallback) {
    auto node = get(key);
    if (!node) return fallback;
    const nlohmann::json& j = node->json();
    if (!j.is_number() || std::floor(j.get<double>()) != j.get<double>()) {
        node->error("must be an integer, got " + (j.is_number() ? format_number(j.get<double>()) : type_name(j)));
        return fallback;
    }
    const double v = j.get<double>();
    if (v < double(std::numeric_limits<int>::min()) || v > double(std::numeric_limits<int>::max())) {
        node->error("must be an integer between " + std::to_string(std::numeric_limits<int>::min()) + " and " +
                    std::to_string(std::numeric_limits<int>::max()) + ", got " + format_number(v));
        return fallback;
    }
    return j.get<int>();
}

bool JsonNode::boolean(const std::string& key, bool fallback) {
    auto node = get(key);
    if (!node) return fallback;
    if (!node->json().is_boolean()) {
        node->error("must be true or false, got " + type_name(node->json()));
        return fallback;
    }
    return node->json().get<bool>();
}

std::optional<std::string> JsonNode::string(const std::string& key) {
    auto node = get(key);
    if (!node) return std::nullopt;
    if (!node->is_string()) {
        node->error("must be a string, got " + type_name(node->json()));
        return std::nullopt;
    }
    return node->json().get<std::string>();
}

std::string JsonNode::string(const std::string& key, const std::string& fallback) {
    return string(key).value_or(fallback);
}

std::string JsonNode::choice(const std::string& key, const std::vector<std::string>& choices,
                             const std::string& fallback) {
    auto s = string(key);
    if (!s) return fallback;
    if (std::find(choices.begin(), choices.end(), *s) != choices.end()) return *s;
    std::string list;
    for (const std::string& c : choices) list += (list.empty() ? "" : ", ") + c;
    auto near = closest_match(*s, choices);
    error_at(key, "unknown value '" + *s + "'" + (near ? " (did you mean '" + *near + "'?)" : "") +
                      "; expected one of " + list);
    return fallback;
}

glm::vec3 JsonNode::vec3(const std::string& key, const glm::vec3& fallback) {
    auto node = get(key);
    return node ? node->as_vec3(fallback) : fallback;
}

std::vector<double> JsonNode::numbers(const std::string& key, size_t count, const std::vector<double>& fallback) {
    auto node = get(key);
    if (!node) return fallback;
    const nlohmann::json& j = node->json();
    if (!j.is_array() || j.size() != count ||
        !std::all_of(j.begin(), j.end(), [](const nlohmann::json& e) { return e.is_number(); })) {
        node->error("must be an array of " + std::to_string(count) + " numbers");
        return fallback;
    }
    std::vector<double> out;
    for (const nlohmann::json& e : j) out.push_back(e.get<double>());
    return out;
}

bool JsonNode::expect_object() const {
    if (is_object()) return true;
    error("must be an object, got " + std::string(m_value->type_name()));
    return false;
}

void JsonNode::finish() {
    if (!m_value->is_object()) return;
    std::vector<std::string> known(m_used->begin(), m_used->end());
    for (auto it = m_value->begin(); it != m_value->end(); ++it) {
        if (m_used->count(it.key())) continue;
        auto near = closest_match(it.key(), known);
        error_at(it.key(), "unknown key '" + it.key() + "'" + (near ? " (did you mean '" + *near + "'?)" : ""));
    }
}

JsonDocument::JsonDocument(const std::string& text, std::string file) : m_file(std::move(file)) {
    try {
        m_json = std::make_unique<nlohmann::json>(nlohmann::json::parse(text, nullptr, true, true));
    } catch (const nlohmann::json::parse_error& e) {
        const size_t byte = std::min(e.byte > 0 ? e.byte - 1 : 0, text.size());
        int line = 1, col = 1;
        for (size_t i = 0; i < byte; ++i) {
            if (text[i] == '\n') {
                ++line;
                col = 1;
            } else {
                ++col;
            }
        }
        std::string what = e.what();
        const size_t cut = what.find("error: ");
        if (cut != std::string::npos) what = what.substr(cut + 7);
        throw Error(m_file + ":" + std::to_string(line) + ":" + std::to_string(col), "invalid JSON: " + what);
    } catch (const nlohmann::json::exception& e) {  // a number out of range (1e400)
        std::string what = e.what();
        const size_t cut = what.find("] ");
        throw Error(m_file,
                    "invalid JSON: " + (cut != std::string::npos ? what.substr(cut + 2) : what));
    }
}

JsonDocument JsonDocument::from_file(const std::string& path) { return JsonDocument(read_file(path), path); }

void JsonDocument::set(const std::string& pointer, const std::string& value_text, const std::string& where) {
    nlohmann::json value;
    try {
        value = nlohmann::json::parse(value_text);
    } catch (const nlohmann::json::exception&) {
        value = value_text;  // not JSON: a plain string (`--set /render/output=out/a.####.exr`)
    }
    if (pointer.empty() || pointer[0] != '/') throw Error(where, "'" + pointer + "' is not a JSON pointer (/a/b/0)");
    try {
        const nlohmann::json::json_pointer p(pointer);
        if (!p.parent_pointer().empty() && !m_json->contains(p.parent_pointer()))
            throw Error(where, m_file + " has nothing at " + p.parent_pointer().to_string() + " to set " +
                                   p.back() + " in");
        (*m_json)[p] = std::move(value);
    } catch (const nlohmann::json::exception& e) {
        throw Error(where, std::string("cannot set ") + pointer + ": " + e.what());
    }
}

JsonNode JsonDocument::root() { return JsonNode(this, m_json.get(), ""); }

void JsonDocument::throw_if_errors() const {
    if (m_errors.empty()) return;
    std::string all;
    for (size_t i = 0; i < m_errors.size(); ++i) all += (i ? "\n" : "") + m_errors[i];
    throw Error("", all);
}

}  // namespace mstamp::core

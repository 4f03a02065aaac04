// Reading JSON documents with locations: every key must be consumed, all errors are collected.
// Include only from .cpp files that parse documents (it brings in nlohmann/json).
#pragma once

#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

namespace mstamp::core {

class JsonDocument;

/// A value inside a JsonDocument with its JSON pointer. Reading a key marks it used;
/// `finish()` reports every unread key as an error with a "did you mean" suggestion.
/// Type and range problems are recorded in the document (reading goes on with the default),
/// so that one pass lists every error.
class JsonNode {
public:
    JsonNode(JsonDocument* doc, const nlohmann::json* value, std::string pointer);

    const std::string& pointer() const { return m_pointer; }
    /// "file:/pointer" for messages.
    std::string where() const;
    const nlohmann::json& json() const { return *m_value; }
    bool is_object() const { return m_value->is_object(); }
    bool is_array() const { return m_value->is_array(); }
    bool is_string() const { return m_value->is_string(); }
    bool is_number() const { return m_value->is_number(); }

    bool has(const std::string& key) const;
    /// The child `key` if present (marks it used).
    std::optional<JsonNode> get(const std::string& key);
    /// The child `key`; records "missing key" when absent.
    std::optional<JsonNode> require(const std::string& key);
    /// Array elements (an error is recorded when this is not an array).
    std::vector<JsonNode> elements();
    /// Object members in key order (sorted by name, as nlohmann::json keeps them; marks them all used).
    std::vector<std::pair<std::string, JsonNode>> members();

    double number(const std::string& key, double fallback);
    std::optional<double> number(const std::string& key);
    int integer(const std::string& key, int fallback);
    bool boolean(const std::string& key, bool fallback);
    std::string string(const std::string& key, const std::string& fallback);
    std::optional<std::string> string(const std::string& key);
    /// One of `choices`; records an error naming them otherwise.
    std::string choice(const std::string& key, const std::vector<std::string>& choices,
                       const std::string& fallback);
    glm::vec3 vec3(const std::string& key, const glm::vec3& fallback);
    std::vector<double> numbers(const std::string& key, size_t count, const std::vector<double>& fallback);

    /// This node read as a number/string (records a type error otherwise).
    double as_number(double fallback = 0.0);
    std::string as_string(const std::string& fallback = "");
    glm::vec3 as_vec3(const glm::vec3& fallback = glm::vec3(0.0f));

    /// Records an error at this node ("file:/pointer: message").
    void error(const std::string& message) const;
    /// Records an error at child `key`.
    void error_at(const std::string& key, const std::string& message) const;
    /// Records an error whose text already names its place (from another parser).
    void record(const std::string& located_message) const;
    /// Records a warning at this node.
    void warning(const std::string& message) const;
    /// Whether this is an object; records "must be an object, got TYPE" when it is not.
    bool expect_object() const;
    /// Reports keys that were never read.
    void finish();

private:
    JsonNode child(const std::string& key) const;

    JsonDocument* m_doc;
    const nlohmann::json* m_value;
    std::string m_pointer;
    std::shared_ptr<std::set<std::string>> m_used;
};

/// A parsed JSON file (comments allowed) and the errors and warnings found reading it.
class JsonDocument {
public:
    /// Parses text; a syntax error throws mstamp::Error "file:LINE:COL: message".
    JsonDocument(const std::string& text, std::string file);
    static JsonDocument from_file(const std::string& path);

    /// Replaces (or adds) the value at JSON pointer `pointer` by `value_text` read as JSON, or
    /// as a string when it is not JSON; the parent must exist. Errors name `where`.
    void set(const std::string& pointer, const std::string& value_text, const std::string& where);

    JsonNode root();
    const std::string& file() const { return m_file; }
    void add_error(std::string line) { m_errors.push_back(std::move(line)); }
    void add_warning(std::string line) { m_warnings.push_back(std::move(line)); }
    const std::vector<std::string>& errors() const { return m_errors; }
    const std::vector<std::string>& warnings() const { return m_warnings; }
    /// Throws one mstamp::Error listing every recorded error, one per line.
    void throw_if_errors() const;

private:
    std::string m_file;
    std::unique_ptr<nlohmann::json> m_json;
    std::vector<std::string> m_errors;
    std::vector<std::string> m_warnings;
};

/// The closest of `candidates` to `word` by edit distance, if close enough to suggest.
std::optional<std::string> closest_match(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace mstamp::core

// OBJ parsing: one pass over the text, corners resolved against the vertices read so far.
#include "core/io/obj_io.h"

#include <array>
#include <charconv>
#include <cmath>
#include <glm/geometric.hpp>
#include <string_view>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/mesh_geometry.h"

namespace mstamp::core {

namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

/// Splits a statement into whitespace-separated words.
void split_words(std::string_view line, std::vector<std::string_view>& words) {
    words.clear();
    size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && is_space(line[i])) ++i;
        const size_t start = i;
        while (i < line.size() && !is_space(line[i])) ++i;
        if (i > start) words.push_back(line.substr(start, i - start));
    }
}

/// Statements that carry nothing a frame holds (grouping, materials, curves, display hints).
bool is_ignored_statement(std::string_view s) {
    static constexpr std::array<std::string_view, 35> kIgnored = {
        "o",        "g",          "s",         "mg",    "usemtl", "mtllib", "usemap",
        "maplib",   "l",          "p",         "vp",    "cstype", "deg",    "bmat",
        "step",     "curv",       "curv2",     "surf",  "parm",   "trim",   "hole",
        "scrv",     "sp",         "end",       "con",   "lod",    "bevel",  "c_interp",
        "d_interp", "shadow_obj", "trace_obj", "ctech", "stech",  "call",   "csh"};
    for (std::string_view k : kIgnored)
        if (s == k) return true;
    return false;
}

class ObjParser {
  public:
    explicit ObjParser(const std::string& where) : m_where(where) {}

    Frame parse(const std::string& text) {
        size_t pos = 0;
        int line_no = 0;
        std::string joined;
        while (pos < text.size()) {
            // Gather one statement; a trailing backslash joins the next physical line.
            m_line = line_no + 1;
            joined.clear();
            bool continues = true;
            while (continues && pos < text.size()) {
                size_t end = text.find('\n', pos);
                if (end == std::string::npos) end = text.size();
                std::string_view piece(text.data() + pos, end - pos);
                pos = end + 1;
                ++line_no;
                while (!piece.empty() && (piece.back() == '\r' || is_space(piece.back())))
                    piece.remove_suffix(1);
                continues = !piece.empty() && piece.back() == '\\';
                if (continues) piece.remove_suffix(1);
                joined.append(piece);
                if (continues) joined.push_back(' ');
            }
            std::string_view line(joined);
            const size_t hash = line.find('#');
            if (hash != std::string_view::npos) line = line.substr(0, hash);
            split_words(line, m_words);
            if (m_words.empty()) continue;
            statement();
        }
        return finish();
    }

  private:
    [[noreturn]] void fail(const std::string& message) const {
        throw Error(m_where + ":" + std::to_string(m_line), message);
    }

    float number(std::string_view word) const {
        float v = 0.0f;
        const char* first = word.data();
        const char* last = word.data() + word.size();
        if (!word.empty() && word.front() == '+') ++first;  // from_chars rejects a leading '+'
        const auto [ptr, ec] = std::from_chars(first, last, v);
        if (ec != std::errc() || ptr != last)
            fail("expected a number, got '" + std::string(word) + "'");
        if (!std::isfinite(v)) fail("expected a finite number, got '" + std::string(word) + "'");
        return v;
    }

    glm::vec3 vec3_at(size_t first) const {
        return {number(m_words[first]), number(m_words[first + 1]), number(m_words[first + 2])};
    }

    void statement() {
        const std::string_view key = m_words[0];
        const size_t args = m_words.size() - 1;
        if (key == "v") {
            if (args != 3 && args != 4 && args != 6 && args != 7)
                fail("'v' takes 3 or 4 coordinates (or 3 plus an r g b colour), got " +
                     std::to_string(args));
            m_positions.push_back(vec3_at(1));
            if (args == 4) number(m_words[4]);  // the rational weight is validated, then unused
            if (args >= 6) {
                if (m_colors.size() + 1 != m_positions.size())
                    fail("vertex colours must be given for every vertex or none");
                m_colors.push_back(vec3_at(args == 6 ? 4 : 5));
            } else if (!m_colors.empty()) {
                fail("vertex colours must be given for every vertex or none");
            }
        } else if (key == "vn") {
            if (args != 3) fail("'vn' takes 3 components, got " + std::to_string(args));
            m_file_normals.push_back(vec3_at(1));
        } else if (key == "vt") {
            if (args < 1 || args > 3)
                fail("'vt' takes 1 to 3 coordinates, got " + std::to_string(args));
            for (size_t i = 1; i <= args; ++i) number(m_words[i]);
            ++m_texcoord_count;
        } else if (key == "f") {
            face();
        } else if (!is_ignored_statement(key)) {
            fail("unknown statement '" + std::string(key) + "'");
        }
    }

    /// Resolves a 1-based or negative index against `count` elements read so far.
    uint32_t resolve(std::string_view word, size_t count, const char* what) const {
        long long i = 0;
        const auto [ptr, ec] = std::from_chars(word.data(), word.data() + word.size(), i);
        if (ec != std::errc() || ptr != word.data() + word.size())
            fail(std::string("expected a ") + what + " index, got '" + std::string(word) + "'");
        const long long resolved = i > 0 ? i - 1 : (long long)count + i;
        if (i == 0 || resolved < 0 || resolved >= (long long)count)
            fail(std::string(what) + " index " + std::string(word) + " is out of range (" +
                 std::to_string(count) + " defined so far)");
        return uint32_t(resolved);
    }

    void face() {
        const size_t corners = m_words.size() - 1;
        if (corners < 3) fail("a face needs at least 3 corners, got " + std::to_string(corners));
        m_corners.clear();
        for (size_t c = 1; c <= corners; ++c) {
            const std::string_view w = m_words[c];
            const size_t s1 = w.find('/');
            const std::string_view v = w.substr(0, s1);
            std::string_view vt, vn;
            if (s1 != std::string_view::npos) {
                const size_t s2 = w.find('/', s1 + 1);
                vt = w.substr(s1 + 1,
                              s2 == std::string_view::npos ? std::string_view::npos : s2 - s1 - 1);
                if (s2 == std::string_view::npos && vt.empty())
                    fail("malformed face corner '" + std::string(w) + "'");
                if (s2 != std::string_view::npos) {
                    vn = w.substr(s2 + 1);
                    if (vn.empty() || vn.find('/') != std::string_view::npos)
                        fail("malformed face corner '" + std::string(w) + "'");
                }
            }
            if (v.empty()) fail("malformed face corner '" + std::string(w) + "'");
            const uint32_t vi = resolve(v, m_positions.size(), "vertex");
            if (!vt.empty()) resolve(vt, m_texcoord_count, "texture coordinate");
            if (!vn.empty()) {
                const uint32_t ni = resolve(vn, m_file_normals.size(), "normal");
                m_corner_normals.push_back({vi, ni});
            }
            m_corners.push_back(vi);
        }
        for (size_t k = 1; k + 1 < corners; ++k)
            m_triangles.push_back({m_corners[0], m_corners[k], m_corners[k + 1]});
    }

    Frame finish() {
        Frame f;
        f.positions = std::move(m_positions);
        f.triangles = std::move(m_triangles);
        if (!m_colors.empty()) {
            const char* names[3] = {"Cd.r", "Cd.g", "Cd.b"};
            for (int k = 0; k < 3; ++k) {
                std::vector<float> values(m_colors.size());
                for (size_t i = 0; i < m_colors.size(); ++i) values[i] = m_colors[i][k];
                f.set_attribute(names[k], std::move(values));
            }
        }
        if (!m_corner_normals.empty()) {
            std::vector<glm::vec3> sum(f.size(), glm::vec3(0.0f));
            std::vector<uint8_t> has(f.size(), 0);
            for (const auto& [v, n] : m_corner_normals) {
                const glm::vec3 fn = m_file_normals[n];
                const float len = glm::length(fn);
                if (len > 0.0f) sum[v] += fn / len;
                has[v] = 1;
            }
            std::vector<glm::vec3> computed;
            for (size_t i = 0; i < f.size(); ++i) {
                const float len = glm::length(sum[i]);
                if (has[i] && len > 0.0f) {
                    sum[i] /= len;
                    continue;
                }
                if (computed.empty()) computed = vertex_normals(f.positions, f.triangles);
                sum[i] = computed[i];
            }
            f.normals = std::move(sum);
        }
        f.validate(m_where);
        return f;
    }

    std::string m_where;
    int m_line = 0;
    std::vector<std::string_view> m_words;
    std::vector<glm::vec3> m_positions;
    std::vector<glm::vec3> m_colors;
    std::vector<glm::vec3> m_file_normals;
    size_t m_texcoord_count = 0;
    std::vector<glm::uvec3> m_triangles;
    std::vector<uint32_t> m_corners;
    std::vector<std::pair<uint32_t, uint32_t>> m_corner_normals;  // (vertex, file normal)
};

}  // namespace

Frame parse_obj(const std::string& text, const std::string& where) {
    return ObjParser(where).parse(text);
}

Frame read_obj(const std::string& path) { return parse_obj(read_file(path), path); }

}  // namespace mstamp::core

// PLY parsing and encoding. The whole file is read into memory and decoded in one pass.
#include "core/io/ply_io.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <type_traits>
#include <sstream>
#include <string_view>

#include "core/atomic_file.h"
#include "core/error.h"

namespace mstamp::core {

namespace {

enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

std::optional<PlyType> parse_type(const std::string& s) {
    if (s == "char" || s == "int8") return PlyType::Int8;
    if (s == "uchar" || s == "uint8") return PlyType::UInt8;
    if (s == "short" || s == "int16") return PlyType::Int16;
    if (s == "ushort" || s == "uint16") return PlyType::UInt16;
    if (s == "int" || s == "int32") return PlyType::Int32;
    if (s == "uint" || s == "uint32") return PlyType::UInt32;
    if (s == "float" || s == "float32") return PlyType::Float32;
    if (s == "double" || s == "float64") return PlyType::Float64;
    return std::nullopt;
}

size_t type_size(PlyType t) {
    switch (t) {
        case PlyType::Int8:
        case PlyType::UInt8: return 1;
        case PlyType::Int16:
        case PlyType::UInt16: return 2;
        case PlyType::Int32:
        case PlyType::UInt32:
        case PlyType::Float32: return 4;
        case PlyType::Float64: return 8;
    }
    return 0;
}

struct Property {
    std::string name;
    PlyType type = PlyType::Float32;
    bool is_list = false;
    PlyType count_type = PlyType::UInt8;
};

struct Element {
    std::string name;
    uint64_t count = 0;
    std::vector<Property> properties;
};

struct Header {
    PlyFormat format = PlyFormat::Ascii;
    std::vector<Element> elements;
    size_t body_offset = 0;
    int body_line = 0;  // line number of the first body line (ascii)
};

std::vector<std::string> split_words(const std::string& line) {
    std::vector<std::string> words;
    std::istringstream ss(line);
    std::string w;
    while (ss >> w) words.push_back(w);
    return words;
}

Header parse_header(std::string_view bytes, const std::string& where) {
    Header h;
    size_t pos = 0;
    int line_no = 0;
    bool saw_format = false;
    auto next_line = [&](std::string& line) {
        if (pos >= bytes.size()) return false;
        size_t end = bytes.find('\n', pos);
        if (end == std::string_view::npos) end = bytes.size();
        line.assign(bytes.substr(pos, end - pos));
        if (!line.empty() && line.back() == '\r') line.pop_back();
        pos = std::min(end + 1, bytes.size());  // a last line without '\n' ends at the end
        ++line_no;
        return true;
    };
    std::string line;
    if (!next_line(line) || line != "ply") throw Error(where, "not a PLY file (no 'ply' magic line)");
    while (true) {
        if (!next_line(line)) throw Error(where, "PLY header has no end_header");
        const std::vector<std::string> w = split_words(line);
        const std::string at = "header line " + std::to_string(line_no);
        if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
        if (w[0] == "end_header") {
            // Anything after it on its line would be taken for header text, not body.
            if (w.size() != 1) throw Error(where, at + ": end_header must be alone on its line");
            break;
        }
        if (w[0] == "format") {
            if (w.size() < 2) throw Error(where, at + ": format line without a format");
            if (w[1] == "ascii") h.format = PlyFormat::Ascii;
            else if (w[1] == "binary_little_endian") h.format = PlyFormat::BinaryLittleEndian;
            else if (w[1] == "binary_big_endian") h.format = PlyFormat::BinaryBigEndian;
            else throw Error(where, at + ": unknown PLY format '" + w[1] + "'");
            saw_format = true;
        } else if (w[0] == "element") {
            if (w.size() != 3) throw Error(where, at + ": expected 'element NAME COUNT'");
            Element e;
            e.name = w[1];
            auto [p, ec] = std::from_chars(w[2].data(), w[2].data() + w[2].size(), e.count);
            if (ec != std::errc() || p != w[2].data() + w[2].size())
                throw Error(where, at + ": bad element count '" + w[2] + "'");
            h.elements.push_back(std::move(e));
        } else if (w[0] == "property") {
            if (h.elements.empty()) throw Error(where, at + ": property before any element");
            Property prop;
            if (w.size() >= 2 && w[1] == "list") {
                if (w.size() != 5) throw Error(where, at + ": expected 'property list COUNT_TYPE TYPE NAME'");
                auto ct = parse_type(w[2]);
                auto t = parse_type(w[3]);
                if (!ct || !t) throw Error(where, at + ": unknown property type in '" + line + "'");
                if (*ct == PlyType::Float32 || *ct == PlyType::Float64)
                    throw Error(where, at + ": list count type must be an integer type");
                prop = {w[4], *t, true, *ct};
            } else {
                if (w.size() != 3) throw Error(where, at + ": expected 'property TYPE NAME'");
                auto t = parse_type(w[1]);
                if (!t) throw Error(where, at + ": unknown property type '" + w[1] + "'");
                prop = {w[2], *t, false, PlyType::UInt8};
            }
            h.elements.back().properties.push_back(std::move(prop));
        } else {
            throw Error(where, at + ": unexpected keyword '" + w[0] + "'");
        }
    }
    if (!saw_format) throw Error(where, "PLY header has no format line");
    h.body_offset = pos;
    h.body_line = line_no + 1;
    return h;
}

/// Reads values from the body, ascii or binary, with the error for running out of data.
class BodyReader {
public:
    BodyReader(std::string_view bytes, const Header& h, const std::string& where)
        : m_end(bytes.data() + bytes.size()), m_pos(bytes.data() + h.body_offset),
          m_format(h.format), m_line(h.body_line), m_where(where) {}

    /// Returns false when the data ends before the value.
    bool read(PlyType t, double& out) {
        if (m_format == PlyFormat::Ascii) return read_ascii(out);
        const size_t n = type_size(t);
        if (size_t(m_end - m_pos) < n) return false;
        unsigned char buf[8];
        std::memcpy(buf, m_pos, n);
        m_pos += n;
        const bool swap = (m_format == PlyFormat::BinaryBigEndian) == (std::endian::native == std::endian::little);
        if (swap)
            for (size_t i = 0; i < n / 2; ++i) std::swap(buf[i], buf[n - 1 - i]);
        switch (t) {
            case PlyType::Int8: out = double(int8_t(buf[0])); break;
            case PlyType::UInt8: out = double(buf[0]); break;
            case PlyType::Int16: { int16_t v; std::memcpy(&v, buf, 2); out = v; break; }
            case PlyType::UInt16: { uint16_t v; std::memcpy(&v, buf, 2); out = v; break; }
            case PlyType::Int32: { int32_t v; std::memcpy(&v, buf, 4); out = v; break; }
            case PlyType::UInt32: { uint32_t v; std::memcpy(&v, buf, 4); out = v; break; }
            case PlyType::Float32: { float v; std::memcpy(&v, buf, 4); out = double(v); break; }
            case PlyType::Float64: { std::memcpy(&out, buf, 8); break; }
        }
        return true;
    }

    bool skip(PlyType t) {
        if (m_format == PlyFormat::Ascii) {
            double d;
            return read_ascii(d);
        }
        const size_t n = type_size(t);
        if (size_t(m_end - m_pos) < n) return false;
        m_pos += n;
        return true;
    }

    bool is_binary() const { return m_format != PlyFormat::Ascii; }
    bool is_big_endian() const { return m_format == PlyFormat::BinaryBigEndian; }
    /// The next `n` bytes of a binary body (the caller checked they are there).
    const char* take(size_t n) {
        const char* p = m_pos;
        m_pos += n;
        return p;
    }
    size_t remaining_bytes() const { return size_t(m_end - m_pos); }
    int line() const { return m_line; }

private:
    bool read_ascii(double& out) {
        while (m_pos < m_end && (*m_pos == ' ' || *m_pos == '\t' || *m_pos == '\n' || *m_pos == '\r')) {
            if (*m_pos == '\n') ++m_line;
            ++m_pos;
        }
        if (m_pos >= m_end) return false;
        const char* start = m_pos;
        auto [p, ec] = std::from_chars(m_pos, m_end, out);
        if (ec != std::errc()) {
            const char* tok_end = start;
            while (tok_end < m_end && !std::isspace(static_cast<unsigned char>(*tok_end))) ++tok_end;
            throw Error(m_where, "line " + std::to_string(m_line) + ": cannot read '" +
                                     std::string(start, std::min<size_t>(tok_end - start, 32)) +
                                     "' as a number");
        }
        m_pos = p;
        return true;
    }

    const char* m_end;
    const char* m_pos;
    PlyFormat m_format;
    int m_line;
    const std::string& m_where;
};

std::string plural(const std::string& element) {
    if (element == "vertex") return "vertices";
    if (element.empty() || element.back() == 's') return element;
    return element + "s";
}

[[noreturn]] void throw_truncated(const std::string& where, const Element& e, uint64_t done) {
    throw Error(where, "header declares " + std::to_string(e.count) + " " + plural(e.name) +
                           ", file ends after " + std::to_string(done));
}

enum Slot : int { kX, kY, kZ, kVX, kVY, kVZ, kNX, kNY, kNZ, kId, kFirstAttribute };

// The binary vertex path: the row layout is fixed by the header, so each property gets one
// typed copy loop chosen once (type, byte order, float or id destination) and rows are copied
// block by block, a block small enough to stay in cache while each of its columns is copied.

template <typename T, bool Swap>
T load(const char* p) {
    T v;
    if constexpr (!Swap || sizeof(T) == 1) {
        std::memcpy(&v, p, sizeof(T));
    } else if constexpr (sizeof(T) == 2) {
        uint16_t b;
        std::memcpy(&b, p, 2);
        b = __builtin_bswap16(b);
        std::memcpy(&v, &b, 2);
    } else if constexpr (sizeof(T) == 4) {
        uint32_t b;
        std::memcpy(&b, p, 4);
        b = __builtin_bswap32(b);
        std::memcpy(&v, &b, 4);
    } else {
        uint64_t b;
        std::memcpy(&b, p, 8);
        b = __builtin_bswap64(b);
        std::memcpy(&v, &b, 8);
    }
    return v;
}

/// Copies one property of `rows` rows starting at `src` (`row_bytes` apart) to `dest`, a float
/// or (IsId) int64 array `stride` elements apart; `first_row` numbers the rows in errors.
using ColumnCopyFn = void (*)(const char* src, size_t row_bytes, size_t rows, void* dest,
                              size_t stride, size_t first_row, const std::string& where);

template <typename T, bool Swap, bool IsId>
void copy_column(const char* src, size_t row_bytes, size_t rows, void* dest, size_t stride,
                 size_t first_row, const std::string& where) {
    if constexpr (IsId) {
        int64_t* out = static_cast<int64_t*>(dest);
        for (size_t r = 0; r < rows; ++r, src += row_bytes, out += stride) {
            const T v = load<T, Swap>(src);
            if constexpr (std::is_floating_point_v<T>) {
                // An id stored as a float must still be an integer an int64 holds.
                const double d = double(v);
                if (!(d >= -9.2e18 && d <= 9.2e18) || d != std::floor(d))
                    throw Error(where, "vertex " + std::to_string(first_row + r) +
                                           ": id is not an integer (" + std::to_string(d) + ")");
                *out = int64_t(d);
            } else {
                *out = int64_t(v);
            }
        }
    } else {
        float* out = static_cast<float*>(dest);
        for (size_t r = 0; r < rows; ++r, src += row_bytes, out += stride)
            *out = float(load<T, Swap>(src));
    }
}

template <bool Swap, bool IsId>
ColumnCopyFn column_copy(PlyType t) {
    switch (t) {
        case PlyType::Int8: return &copy_column<int8_t, Swap, IsId>;
        case PlyType::UInt8: return &copy_column<uint8_t, Swap, IsId>;
        case PlyType::Int16: return &copy_column<int16_t, Swap, IsId>;
        case PlyType::UInt16: return &copy_column<uint16_t, Swap, IsId>;
        case PlyType::Int32: return &copy_column<int32_t, Swap, IsId>;
        case PlyType::UInt32: return &copy_column<uint32_t, Swap, IsId>;
        case PlyType::Float32: return &copy_column<float, Swap, IsId>;
        case PlyType::Float64: return &copy_column<double, Swap, IsId>;
    }
    return nullptr;
}

ColumnCopyFn column_copy(PlyType t, bool swap, bool is_id) {
    if (swap) return is_id ? column_copy<true, true>(t) : column_copy<true, false>(t);
    return is_id ? column_copy<false, true>(t) : column_copy<false, false>(t);
}

/// One property of the fixed binary row: its byte offset and where its values go.
struct ColumnPlan {
    ColumnCopyFn copy = nullptr;
    size_t offset = 0;       // bytes into the row
    char* dest = nullptr;    // the first row's destination value
    size_t stride = 1;       // destination values between rows
    size_t value_bytes = 4;  // float or int64
};

void copy_rows(const char* rows, size_t row_bytes, size_t n, const std::vector<ColumnPlan>& plan,
               const std::string& where) {
    constexpr size_t kBlockRows = 2048;
    for (size_t first = 0; first < n; first += kBlockRows) {
        const size_t count = std::min(kBlockRows, n - first);
        const char* block = rows + first * row_bytes;
        for (const ColumnPlan& c : plan)
            c.copy(block + c.offset, row_bytes, count, c.dest + first * c.stride * c.value_bytes,
                   c.stride, first, where);
    }
}

/// Gives `dest` the memory of `spare` at `n` values: values a spare of n or more holds are
/// kept, not zeroed (the caller overwrites every one), only a shorter spare's tail is.
template <typename T>
void take_memory(std::vector<T>& dest, std::vector<T>& spare, size_t n) {
    dest = std::move(spare);
    dest.resize(n);
}

/// `spare`: a frame whose channels' memory the new ones take (see read_ply's `reuse`).
void read_vertices(BodyReader& body, const Element& e, Frame& frame, Frame& spare, const std::string& where) {
    std::vector<int> slot(e.properties.size(), -1);
    auto find = [&](const char* name) -> int {
        for (size_t i = 0; i < e.properties.size(); ++i)
            if (e.properties[i].name == name) return int(i);
        return -1;
    };
    for (const Property& p : e.properties)
        if (p.is_list) throw Error(where, "vertex property '" + p.name + "' is a list; expected a scalar");
    const int ix = find("x"), iy = find("y"), iz = find("z");
    if (ix < 0 || iy < 0 || iz < 0) throw Error(where, "vertex element lacks x, y or z");
    slot[ix] = kX; slot[iy] = kY; slot[iz] = kZ;
    const int ivx = find("vx"), ivy = find("vy"), ivz = find("vz");
    const bool has_v = ivx >= 0 && ivy >= 0 && ivz >= 0;
    if (has_v) { slot[ivx] = kVX; slot[ivy] = kVY; slot[ivz] = kVZ; }
    const int inx = find("nx"), iny = find("ny"), inz = find("nz");
    const bool has_n = inx >= 0 && iny >= 0 && inz >= 0;
    if (has_n) { slot[inx] = kNX; slot[iny] = kNY; slot[inz] = kNZ; }
    const int iid = find("id");
    if (iid >= 0) slot[iid] = kId;
    std::vector<size_t> attr_of(e.properties.size(), 0);
    for (size_t i = 0; i < e.properties.size(); ++i) {
        if (slot[i] >= 0) continue;
        slot[i] = kFirstAttribute;
        attr_of[i] = frame.attributes.size();
        frame.attributes.push_back({e.properties[i].name, {}});
    }
    // Every value below is written before the frame is returned (or the read throws), so the
    // spare's stale values never show.

    // Guard against counts the file cannot hold before allocating: a binary vertex needs its
    // row bytes, an ascii one at least one byte.
    size_t row_bytes = 0;
    for (const Property& p : e.properties) row_bytes += type_size(p.type);
    if (body.is_binary() && body.remaining_bytes() / row_bytes < e.count)
        throw_truncated(where, e, body.remaining_bytes() / row_bytes);
    const size_t n = size_t(std::min<uint64_t>(e.count, body.remaining_bytes()));
    take_memory(frame.positions, spare.positions, n);
    if (has_v) take_memory(frame.velocities, spare.velocities, n);
    if (has_n) take_memory(frame.normals, spare.normals, n);
    if (iid >= 0) take_memory(frame.ids, spare.ids, n);
    for (size_t k = 0; k < frame.attributes.size(); ++k) {
        std::vector<float> none;
        take_memory(frame.attributes[k].values, k < spare.attributes.size() ? spare.attributes[k].values : none, n);
    }
    // No rows: nothing to copy (and no column pointers into empty vectors to offset).
    if (n == 0) {
        if (e.count > 0) throw_truncated(where, e, 0);
        return;
    }

    if (body.is_binary()) {
        const bool swap = body.is_big_endian() == (std::endian::native == std::endian::little);
        std::vector<ColumnPlan> plan(e.properties.size());
        size_t offset = 0;
        auto vec_dest = [](std::vector<glm::vec3>& v, int axis) {
            return reinterpret_cast<char*>(reinterpret_cast<float*>(v.data()) + axis);
        };
        for (size_t i = 0; i < e.properties.size(); ++i) {
            ColumnPlan& c = plan[i];
            c.offset = offset;
            offset += type_size(e.properties[i].type);
            c.copy = column_copy(e.properties[i].type, swap, slot[i] == kId);
            c.stride = 3;
            switch (slot[i]) {
                case kX: case kY: case kZ: c.dest = vec_dest(frame.positions, slot[i] - kX); break;
                case kVX: case kVY: case kVZ: c.dest = vec_dest(frame.velocities, slot[i] - kVX); break;
                case kNX: case kNY: case kNZ: c.dest = vec_dest(frame.normals, slot[i] - kNX); break;
                case kId:
                    c.dest = reinterpret_cast<char*>(frame.ids.data());
                    c.stride = 1;
                    c.value_bytes = sizeof(int64_t);
                    break;
                default:
                    c.dest = reinterpret_cast<char*>(frame.attributes[attr_of[i]].values.data());
                    c.stride = 1;
                    break;
            }
        }
        static_assert(sizeof(glm::vec3) == 3 * sizeof(float));
        copy_rows(body.take(n * row_bytes), row_bytes, n, plan, where);
        return;
    }

    for (size_t v = 0; v < n; ++v) {
        for (size_t i = 0; i < e.properties.size(); ++i) {
            double d;
            if (!body.read(e.properties[i].type, d)) throw_truncated(where, e, v);
            switch (slot[i]) {
                case kX: frame.positions[v].x = float(d); break;
                case kY: frame.positions[v].y = float(d); break;
                case kZ: frame.positions[v].z = float(d); break;
                case kVX: frame.velocities[v].x = float(d); break;
                case kVY: frame.velocities[v].y = float(d); break;
                case kVZ: frame.velocities[v].z = float(d); break;
                case kNX: frame.normals[v].x = float(d); break;
                case kNY: frame.normals[v].y = float(d); break;
                case kNZ: frame.normals[v].z = float(d); break;
                case kId:
                    // An id stored as a float must still be an integer an int64 holds.
                    if (!(d >= -9.2e18 && d <= 9.2e18) || d != std::floor(d))
                        throw Error(where, "vertex " + std::to_string(v) +
                                               ": id is not an integer (" + std::to_string(d) + ")");
                    frame.ids[v] = int64_t(d);
                    break;
                default: frame.attributes[attr_of[i]].values[v] = float(d); break;
            }
        }
    }
    if (n < e.count) throw_truncated(where, e, n);
}

void read_faces(BodyReader& body, const Element& e, Frame& frame, Frame& spare, const std::string& where) {
    int list_index = -1;
    for (size_t i = 0; i < e.properties.size(); ++i) {
        const Property& p = e.properties[i];
        if (p.name == "vertex_indices" || p.name == "vertex_index") {
            if (!p.is_list) throw Error(where, "face property '" + p.name + "' must be a list");
            list_index = int(i);
        }
    }
    if (list_index < 0 && e.count > 0) throw Error(where, "face element has no vertex_indices list");
    if (frame.triangles.empty()) {
        frame.triangles = std::move(spare.triangles);
        frame.triangles.clear();  // keeps the memory: triangles are appended
    }
    frame.triangles.reserve(size_t(std::min<uint64_t>(e.count, body.remaining_bytes())) * 2);
    std::vector<uint32_t> poly;
    for (uint64_t f = 0; f < e.count; ++f) {
        for (size_t i = 0; i < e.properties.size(); ++i) {
            const Property& p = e.properties[i];
            if (!p.is_list) {
                if (!body.skip(p.type)) throw_truncated(where, e, f);
                continue;
            }
            double count_d;
            if (!body.read(p.count_type, count_d)) throw_truncated(where, e, f);
            if (!(count_d >= 0 && count_d <= double(body.remaining_bytes()) + 1))
                throw_truncated(where, e, f);
            const size_t count = size_t(count_d);
            poly.resize(count);
            for (size_t k = 0; k < count; ++k) {
                double d;
                if (!body.read(p.type, d)) throw_truncated(where, e, f);
                if (!(d >= 0 && d <= double(std::numeric_limits<uint32_t>::max())))
                    throw Error(where, "face " + std::to_string(f) +
                                           " has a vertex index out of range");
                poly[k] = uint32_t(d);
            }
            if (int(i) != list_index) continue;
            if (count < 3) throw Error(where, "face " + std::to_string(f) + " has " +
                                                  std::to_string(count) + " vertices");
            for (size_t k = 1; k + 1 < count; ++k)
                frame.triangles.push_back({poly[0], poly[k], poly[k + 1]});
        }
    }
}

void skip_element(BodyReader& body, const Element& e, const std::string& where) {
    // A row with no properties takes no bytes: any count of them is skipped at once (looping
    // over a count of 10^11 would not end).
    if (e.properties.empty()) return;
    // Binary rows of scalars have one size: skip them all in one step.
    if (body.is_binary() &&
        std::none_of(e.properties.begin(), e.properties.end(), [](const Property& p) { return p.is_list; })) {
        size_t row_bytes = 0;
        for (const Property& p : e.properties) row_bytes += type_size(p.type);
        if (body.remaining_bytes() / row_bytes < e.count)
            throw_truncated(where, e, body.remaining_bytes() / row_bytes);
        body.take(size_t(e.count) * row_bytes);
        return;
    }
    for (uint64_t r = 0; r < e.count; ++r)
        for (const Property& p : e.properties) {
            if (!p.is_list) {
                if (!body.skip(p.type)) throw_truncated(where, e, r);
                continue;
            }
            double count_d;
            if (!body.read(p.count_type, count_d) ||
                !(count_d >= 0 && count_d <= double(body.remaining_bytes()) + 1))
                throw_truncated(where, e, r);
            for (size_t k = 0; k < size_t(count_d); ++k)
                if (!body.skip(p.type)) throw_truncated(where, e, r);
        }
}

template <typename T>
void put(std::string& out, T v) {
    char buf[sizeof(T)];
    std::memcpy(buf, &v, sizeof(T));
    out.append(buf, sizeof(T));
}

Frame parse_ply_view(std::string_view bytes, const std::string& where, Frame spare) {
    const Header h = parse_header(bytes, where);
    Frame frame;
    BodyReader body(bytes, h, where);
    bool saw_vertex = false;
    for (const Element& e : h.elements) {
        if (e.name == "vertex") {
            if (saw_vertex) throw Error(where, "more than one vertex element");
            read_vertices(body, e, frame, spare, where);
            saw_vertex = true;
        } else if (e.name == "face") {
            read_faces(body, e, frame, spare, where);
        } else {
            skip_element(body, e, where);
        }
    }
    if (!saw_vertex) throw Error(where, "PLY file has no vertex element");
    frame.validate(where);
    return frame;
}

}  // namespace

Frame parse_ply(const std::string& bytes, const std::string& where, Frame reuse) {
    return parse_ply_view(bytes, where, std::move(reuse));
}

Frame read_ply(const std::string& path, Frame reuse) {
    // One buffer per thread, reused frame after frame: no allocation, no page faults.
    thread_local std::vector<char> buffer;
    return parse_ply_view(read_file_into(path, buffer), path, std::move(reuse));
}

std::string encode_ply(const Frame& frame, const PlyWriteOptions& options) {
    const size_t n = frame.size();
    for (const PlyIntChannel& c : options.int_channels) MSTAMP_CHECK(c.values.size() == n);
    bool ids_fit_int = true;
    for (int64_t id : frame.ids)
        if (id < std::numeric_limits<int32_t>::min() || id > std::numeric_limits<int32_t>::max())
            ids_fit_int = false;

    std::string out;
    out += "ply\nformat ";
    out += options.format == PlyFormat::Ascii                ? "ascii"
           : options.format == PlyFormat::BinaryLittleEndian ? "binary_little_endian"
                                                             : "binary_big_endian";
    out += " 1.0\ncomment written by mstamp\nelement vertex " + std::to_string(n) + "\n";
    out += "property float x\nproperty float y\nproperty float z\n";
    if (frame.has_velocities()) out += "property float vx\nproperty float vy\nproperty float vz\n";
    if (frame.has_normals()) out += "property float nx\nproperty float ny\nproperty float nz\n";
    if (frame.has_ids()) out += ids_fit_int ? "property int id\n" : "property double id\n";
    for (const Attribute& a : frame.attributes) out += "property float " + a.name + "\n";
    for (const PlyIntChannel& c : options.int_channels) out += "property int " + c.name + "\n";
    if (frame.is_mesh()) {
        out += "element face " + std::to_string(frame.triangles.size()) + "\n";
        out += "property list uchar int vertex_indices\n";
    }
    out += "end_header\n";

    if (options.format == PlyFormat::Ascii) {
        std::ostringstream ss;
        ss.precision(9);
        for (size_t i = 0; i < n; ++i) {
            const glm::vec3& p = frame.positions[i];
            ss << p.x << ' ' << p.y << ' ' << p.z;
            if (frame.has_velocities()) {
                const glm::vec3& v = frame.velocities[i];
                ss << ' ' << v.x << ' ' << v.y << ' ' << v.z;
            }
            if (frame.has_normals()) {
                const glm::vec3& v = frame.normals[i];
                ss << ' ' << v.x << ' ' << v.y << ' ' << v.z;
            }
            if (frame.has_ids()) ss << ' ' << frame.ids[i];
            for (const Attribute& a : frame.attributes) ss << ' ' << a.values[i];
            for (const PlyIntChannel& c : options.int_channels) ss << ' ' << c.values[i];
            ss << '\n';
        }
        for (const glm::uvec3& t : frame.triangles) ss << "3 " << t.x << ' ' << t.y << ' ' << t.z << '\n';
        out += ss.str();
        return out;
    }

    const bool swap = (options.format == PlyFormat::BinaryBigEndian) ==
                      (std::endian::native == std::endian::little);
    auto put32 = [&](auto v) {
        static_assert(sizeof(v) == 4);
        uint32_t bits;
        std::memcpy(&bits, &v, 4);
        if (swap) bits = __builtin_bswap32(bits);
        put(out, bits);
    };
    auto put64 = [&](double v) {
        uint64_t bits;
        std::memcpy(&bits, &v, 8);
        if (swap) bits = __builtin_bswap64(bits);
        put(out, bits);
    };
    auto put_vec = [&](const glm::vec3& v) { put32(v.x); put32(v.y); put32(v.z); };
    out.reserve(out.size() + n * 40 + frame.triangles.size() * 13);
    for (size_t i = 0; i < n; ++i) {
        put_vec(frame.positions[i]);
        if (frame.has_velocities()) put_vec(frame.velocities[i]);
        if (frame.has_normals()) put_vec(frame.normals[i]);
        if (frame.has_ids()) {
            if (ids_fit_int) put32(int32_t(frame.ids[i]));
            else put64(double(frame.ids[i]));
        }
        for (const Attribute& a : frame.attributes) put32(a.values[i]);
        for (const PlyIntChannel& c : options.int_channels) put32(c.values[i]);
    }
    for (const glm::uvec3& t : frame.triangles) {
        out.push_back(char(3));
        put32(int32_t(t.x)); put32(int32_t(t.y)); put32(int32_t(t.z));
    }
    return out;
}

void write_ply(const std::string& path, const Frame& frame, const PlyWriteOptions& options) {
    const std::string bytes = encode_ply(frame, options);
    write_file_atomically(path, [&](std::ostream& out) { out.write(bytes.data(), std::streamsize(bytes.size())); });
}

}  // namespace mstamp::core

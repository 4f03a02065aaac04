// Hand-written glTF 2.0 test assets: JSON text with one base64 data-URI buffer, built without
// the code under test, so the loader and the evaluator are checked against known tables.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace mstamp::test {

/// Collects binary arrays into one buffer and describes them as bufferViews and accessors.
class GltfJson {
  public:
    /// Appends floats as an accessor of `type` ("SCALAR", "VEC3", ...); returns its index.
    int floats(const std::vector<float>& v, const std::string& type, size_t per_element,
               bool bounds = false) {
        const size_t offset = append(v.data(), v.size() * 4);
        std::string acc =
            "{\"bufferView\":" + std::to_string(view(offset, v.size() * 4)) +
            ",\"componentType\":5126,\"count\":" + std::to_string(v.size() / per_element) +
            ",\"type\":\"" + type + "\"";
        if (bounds) {
            std::string mn = "[", mx = "[";
            for (size_t c = 0; c < per_element; ++c) {
                float lo = v[c], hi = v[c];
                for (size_t i = c; i < v.size(); i += per_element) {
                    lo = std::min(lo, v[i]);
                    hi = std::max(hi, v[i]);
                }
                mn += (c ? "," : "") + std::to_string(lo);
                mx += (c ? "," : "") + std::to_string(hi);
            }
            acc += ",\"min\":" + mn + "],\"max\":" + mx + "]";
        }
        m_accessors.push_back(acc + "}");
        return int(m_accessors.size() - 1);
    }
    /// Unsigned shorts (indices or JOINTS_0) as an accessor.
    int ushorts(const std::vector<uint16_t>& v, const std::string& type, size_t per_element) {
        const size_t offset = append(v.data(), v.size() * 2);
        m_accessors.push_back(
            "{\"bufferView\":" + std::to_string(view(offset, v.size() * 2)) +
            ",\"componentType\":5123,\"count\":" + std::to_string(v.size() / per_element) +
            ",\"type\":\"" + type + "\"}");
        return int(m_accessors.size() - 1);
    }
    /// Adds a raw accessor description (for bad-input cases).
    int raw_accessor(const std::string& json) {
        m_accessors.push_back(json);
        return int(m_accessors.size() - 1);
    }

    /// The complete .gltf text around the given top-level members (nodes, meshes, ...).
    std::string document(const std::string& members) const {
        std::string views;
        for (size_t i = 0; i < m_views.size(); ++i) views += (i ? "," : "") + m_views[i];
        std::string accessors;
        for (size_t i = 0; i < m_accessors.size(); ++i)
            accessors += (i ? "," : "") + m_accessors[i];
        return "{\"asset\":{\"version\":\"2.0\"}," + members +
               ",\"buffers\":[{\"byteLength\":" + std::to_string(m_bytes.size()) +
               ",\"uri\":\"data:application/octet-stream;base64," + base64(m_bytes) +
               "\"}],\"bufferViews\":[" + views + "],\"accessors\":[" + accessors + "]}";
    }

    static std::string base64(const std::string& in) {
        static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
        std::string out;
        size_t i = 0;
        for (; i + 2 < in.size(); i += 3) {
            const uint32_t n = uint32_t(uint8_t(in[i])) << 16 | uint32_t(uint8_t(in[i + 1])) << 8 |
                               uint8_t(in[i + 2]);
            out += {k[n >> 18], k[(n >> 12) & 63], k[(n >> 6) & 63], k[n & 63]};
        }
        if (i + 1 == in.size()) {
            const uint32_t n = uint32_t(uint8_t(in[i])) << 16;
            out += {k[n >> 18], k[(n >> 12) & 63], '=', '='};
        } else if (i + 2 == in.size()) {
            const uint32_t n = uint32_t(uint8_t(in[i])) << 16 | uint32_t(uint8_t(in[i + 1])) << 8;
            out += {k[n >> 18], k[(n >> 12) & 63], k[(n >> 6) & 63], '='};
        }
        return out;
    }

  private:
    size_t append(const void* data, size_t bytes) {
        while (m_bytes.size() % 4) m_bytes.push_back('\0');
        const size_t offset = m_bytes.size();
        m_bytes.append(static_cast<const char*>(data), bytes);
        return offset;
    }
    int view(size_t offset, size_t length) {
        m_views.push_back("{\"buffer\":0,\"byteOffset\":" + std::to_string(offset) +
                          ",\"byteLength\":" + std::to_string(length) + "}");
        return int(m_views.size() - 1);
    }

    std::string m_bytes;
    std::vector<std::string> m_views;
    std::vector<std::string> m_accessors;
};

// A unit cube [0,1]³ with targets "up" (+1 in y on the top face) and "wide" (+0.5 in x on the
// x = 1 face); default weights (0.5, 0); animation "grow" takes both weights 0 → 1 over 2 s.
inline std::string morph_cube(const std::string& node_weights = "") {
    GltfJson g;
    std::vector<float> p, up, wide;
    for (int i = 0; i < 8; ++i) {
        const float x = float(i & 1), y = float((i >> 1) & 1), z = float((i >> 2) & 1);
        p.insert(p.end(), {x, y, z});
        up.insert(up.end(), {0, y, 0});
        wide.insert(wide.end(), {0.5f * x, 0, 0});
    }
    const int pos = g.floats(p, "VEC3", 3, true);
    const int t0 = g.floats(up, "VEC3", 3, true);
    const int t1 = g.floats(wide, "VEC3", 3, true);
    const int idx = g.ushorts({0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4,
                               2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5},
                              "SCALAR", 1);
    const int times = g.floats({0, 2}, "SCALAR", 1, true);
    const int w = g.floats({0, 0, 1, 1}, "SCALAR", 1);
    return g.document(
        "\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{\"mesh\":0" + node_weights +
        "}],"
        "\"meshes\":[{\"name\":\"cube\",\"weights\":[0.5,0],\"extras\":{\"targetNames\":[\"up\","
        "\"wide\"]},"
        "\"primitives\":[{\"attributes\":{\"POSITION\":" +
        std::to_string(pos) + "},\"indices\":" + std::to_string(idx) +
        ",\"targets\":[{\"POSITION\":" + std::to_string(t0) +
        "},{\"POSITION\":" + std::to_string(t1) +
        "}]}]}],"
        "\"animations\":[{\"name\":\"grow\",\"samplers\":[{\"input\":" +
        std::to_string(times) + ",\"output\":" + std::to_string(w) +
        "}],\"channels\":[{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"weights\"}}]}]");
}

}  // namespace mstamp::test

// An Embree device owned RAII, whose errors become mstamp::Error.
#pragma once

#include <memory>
#include <mutex>
#include <string>

struct RTCDeviceTy;

namespace mstamp::render {

/// One Embree device. Embree reports errors through a callback; they are kept here and turned
/// into mstamp::Error("embree: <where>", message) by `check`. Not copyable; releases on destruction.
class EmbreeDevice {
public:
    /// `config` is Embree's device configuration string (e.g. "threads=2"); throws on failure.
    explicit EmbreeDevice(const std::string& config = "");
    ~EmbreeDevice();
    EmbreeDevice(const EmbreeDevice&) = delete;
    EmbreeDevice& operator=(const EmbreeDevice&) = delete;

    RTCDeviceTy* handle() const { return m_device; }
    /// Throws mstamp::Error naming `where` when Embree reported an error since the last check.
    void check(const std::string& where);
    /// Called by Embree's error callback (any thread).
    void report(int code, const char* message);

private:
    RTCDeviceTy* m_device = nullptr;
    std::mutex m_mutex;
    std::string m_error;
};

/// A process-wide device shared by scenes (created on first use).
std::shared_ptr<EmbreeDevice> shared_embree_device();

}  // namespace mstamp::render

// Embree device lifetime and error callback.
#include "render/embree_device.h"

#include <embree3/rtcore.h>

#include "core/error.h"

namespace mstamp::render {

namespace {

const char* error_name(int code) {
    switch (code) {
        case RTC_ERROR_UNKNOWN: return "unknown error";
        case RTC_ERROR_INVALID_ARGUMENT: return "invalid argument";
        case RTC_ERROR_INVALID_OPERATION: return "invalid operation";
        case RTC_ERROR_OUT_OF_MEMORY: return "out of memory";
        case RTC_ERROR_UNSUPPORTED_CPU: return "unsupported CPU";
        case RTC_ERROR_CANCELLED: return "cancelled";
        default: return "error";
    }
}

void error_callback(void* user, RTCError code, const char* message) {
    static_cast<EmbreeDevice*>(user)->report(int(code), message);
}

}  // namespace

EmbreeDevice::EmbreeDevice(const std::string& config) {
    m_device = rtcNewDevice(config.empty() ? nullptr : config.c_str());
    if (!m_device)
        throw Error("embree", std::string("cannot create a device: ") + error_name(rtcGetDeviceError(nullptr)));
    // Errors while parsing the configuration are only visible through the device error code.
    const RTCError creation = rtcGetDeviceError(m_device);
    if (creation != RTC_ERROR_NONE) {
        rtcReleaseDevice(m_device);
        m_device = nullptr;
        throw Error("embree", std::string("cannot create a device with config '") + config + "': " + error_name(creation));
    }
    rtcSetDeviceErrorFunction(m_device, error_callback, this);
}

EmbreeDevice::~EmbreeDevice() {
    if (m_device) rtcReleaseDevice(m_device);
}

void EmbreeDevice::report(int code, const char* message) {
    std::lock_guard lock(m_mutex);
    if (!m_error.empty()) m_error += "; ";
    m_error += std::string(error_name(code)) + (message ? std::string(" (") + message + ")" : "");
}

void EmbreeDevice::check(const std::string& where) {
    std::string error;
    {
        std::lock_guard lock(m_mutex);
        error.swap(m_error);
    }
    if (!error.empty()) throw Error("embree: " + where, error);
}

std::shared_ptr<EmbreeDevice> shared_embree_device() {
    static std::mutex mutex;
    static std::weak_ptr<EmbreeDevice> weak;
    std::lock_guard lock(mutex);
    std::shared_ptr<EmbreeDevice> device = weak.lock();
    if (!device) {
        device = std::make_shared<EmbreeDevice>();
        weak = device;
    }
    return device;
}

}  // namespace mstamp::render

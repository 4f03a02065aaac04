// Reading .vdb points through the OpenVDB module, loaded on the first .vdb file.
#include "core/io/vdb_points.h"

#include "core/io/vdb_backend.h"
#include "core/module_loader.h"

namespace mstamp::core {

namespace {

const VdbBackend& backend() {
    static const VdbBackend* const loaded = [] {
        using Entry = const VdbBackend* (*)();
        return reinterpret_cast<Entry>(module_entry(reinterpret_cast<const void*>(&read_vdb_points),
                                                    "libmstamp_vdb.so", "mstamp_vdb_backend", "OpenVDB"))();
    }();
    return *loaded;
}

}  // namespace

Frame read_vdb_points(const std::string& path) { return backend().read_points(path); }

std::vector<VdbGridSummary> list_vdb_grids(const std::string& path) { return backend().list_grids(path); }

}  // namespace mstamp::core

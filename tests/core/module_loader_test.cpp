// Modules loaded from beside the library that asks: a missing module or entry is one clear error.
#include "core/module_loader.h"

#include <gtest/gtest.h>

#include "core/io/vdb_points.h"
#include "tests/test_util.h"

namespace mstamp::core {
namespace {

const void* core_anchor() { return reinterpret_cast<const void*>(&read_vdb_points); }

TEST(ModuleLoader, FindsTheOpenVdbModuleBesideTheCoreLibrary) {
    EXPECT_NE(module_entry(core_anchor(), "libmstamp_vdb.so", "mstamp_vdb_backend", "OpenVDB"), nullptr);
}

TEST(ModuleLoader, MissingModuleOrEntryNamesTheModule) {
    test::expect_error([] { module_entry(core_anchor(), "libmstamp_nothing.so", "entry", "test"); },
                       {"libmstamp_nothing.so: ", "cannot load the test module"});
    test::expect_error([] { module_entry(core_anchor(), "libmstamp_vdb.so", "no_such_entry", "OpenVDB"); },
                       {"libmstamp_vdb.so: ", "no no_such_entry in the OpenVDB module"});
}

}  // namespace
}  // namespace mstamp::core

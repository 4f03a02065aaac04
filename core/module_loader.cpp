// dlopen of a module from the folder of the library asking for it.
#include "core/module_loader.h"

#include <dlfcn.h>

#include <filesystem>

#include "core/error.h"

namespace mstamp::core {

void* module_entry(const void* anchor, const std::string& file, const char* entry, const std::string& what) {
    Dl_info self{};
    if (!dladdr(anchor, &self) || !self.dli_fname)
        throw Error(what + " module", "cannot find the folder of the library that loads " + file);
    const std::filesystem::path module = std::filesystem::path(self.dli_fname).parent_path() / file;
    void* handle = dlopen(module.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) throw Error(module.string(), "cannot load the " + what + " module: " + dlerror());
    void* address = dlsym(handle, entry);
    if (!address) throw Error(module.string(), std::string("no ") + entry + " in the " + what + " module");
    return address;
}

}  // namespace mstamp::core

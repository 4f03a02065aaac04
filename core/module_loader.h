// Loading a module (a shared object dlopen'ed on first use) from beside the library that uses
// it: heavy dependencies (OpenImageIO, OpenVDB) then load only in the commands that need them.
#pragma once

#include <string>

namespace mstamp::core {

/// The address of the function `entry` in the module `file`, which lies in the folder of the
/// shared library holding `anchor` (any address inside that library). `what` names the module
/// in errors ("image", "OpenVDB"). Throws mstamp::Error naming the module's path when the
/// module cannot be loaded or lacks the entry. Call once per module and keep the result.
void* module_entry(const void* anchor, const std::string& file, const char* entry, const std::string& what);

}  // namespace mstamp::core

// claydem::core::kVersion -- the project's version, as CMakeLists.txt's project() sets it.
#pragma once

namespace claydem::core {

inline constexpr const char* kVersion = CLAYDEM_VERSION;

}  // namespace claydem::core

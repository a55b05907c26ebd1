#pragma once
// Version of the framework and of the plugin ABI.
//
// DFG_ABI_VERSION changes whenever a change to the public headers would make a plugin built
// against the old headers misbehave (layout of Contract, Context's virtual table, Message).
// The loader refuses a plugin whose ABI version differs, and says which versions met.
#include <cstdint>

#define DFG_VERSION_STRING "0.1.0"
#define DFG_ABI_VERSION 3u  // 2: Context::input_late; 3: Contract::counter

namespace dfg {
inline constexpr std::uint32_t kAbiVersion = DFG_ABI_VERSION;
inline constexpr const char* kVersion = DFG_VERSION_STRING;
}  // namespace dfg

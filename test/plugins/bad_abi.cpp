// A plugin built "for another framework ABI": the loader must refuse it and say which versions met.
#include <cstdint>
extern "C" __attribute__((visibility("default"))) const std::uint32_t dfg_plugin_abi = 999;
extern "C" __attribute__((visibility("default"))) const void* dfg_plugin_manifest() {
  return nullptr;
}

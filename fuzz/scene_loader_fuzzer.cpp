// Fuzzes the simulator's scene file loader (libs/sim/src/scene_loader.cpp) with arbitrary
// bytes as a scene file. Its contract: a validated Scene, or a SceneError saying
// `file:line:col: what is wrong`. Anything else escaping it is a bug.
//
// The input is read as if it were graphs/scenes/fuzz_input.yaml (photo textures resolve
// against graphs/scenes/ as for the real scenes). Textures are synthesized only for inputs that
// start with the line "#textures" (a YAML comment): that takes about 0.1 s per object, and
// checking the file without it runs a hundred times more inputs per second.
#include <cstddef>
#include <cstdint>
#include <string>

#include "dfg_sim/scene_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto textures = text.rfind("#textures\n", 0) == 0 ? dfg::sim::SceneTextures::kBuild
                                                          : dfg::sim::SceneTextures::kSkip;
  try {
    const dfg::sim::Scene s =
        dfg::sim::load_scene_text(text, DFG_SOURCE_DIR "/graphs/scenes/fuzz_input.yaml",
                                  DFG_SOURCE_DIR "/graphs/scenes", textures);
    (void)s;
  } catch (const dfg::sim::SceneError& e) {
    if (std::string(e.what()).empty()) __builtin_trap();  // an error must say what is wrong
  }
  return 0;
}

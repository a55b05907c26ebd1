// Fuzzes the graph loader and validator (framework/src/graph_loader.cpp) with arbitrary bytes as
// a graph file. The contract of load_graph_text() is: a validated GraphSpec, or a GraphError
// naming every problem. Anything else escaping it (another exception, a crash, a sanitizer
// report, a leak) is a bug.
//
// Lines starting with "#set " are also passed as --set overrides (they are YAML comments, so
// they do not disturb the graph itself): "#set counter.count=3".
//
// The input is loaded as if it were test/graphs/fuzz_input.yaml, so that `include:` of the test
// subgraphs there (scale_stage.yaml, ...) resolves as in a real file.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "dfg/graph.hpp"
#include "dfg/plugin.hpp"

namespace {

// The node types the graphs may name: every plugin of this build tree (the demo nodes and the
// vision nodes built here). Loaded once: libFuzzer calls the target millions of times, and the
// catalog is only read by load_graph_text().
const dfg::Catalog& catalog() {
  static const dfg::Catalog c = dfg::Catalog::from_search_path();
  return c;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // Without plugins every graph would stop at "unknown node type": say so instead of fuzzing that.
  if (catalog().find("counter") == nullptr) {
    std::fprintf(stderr,
                 "fuzz_graph_loader: the demo plugin (libdfg_demo.so) is not on the plugin "
                 "search path; build it (it is a dependency of this target)\n");
    std::exit(1);
  }
  std::fprintf(stderr, "fuzz_graph_loader: %zu node types\n", catalog().types().size());
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  dfg::LoadOptions options;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    if (text.compare(pos, 5, "#set ") == 0)
      options.overrides.push_back(text.substr(pos + 5, end - pos - 5));
    pos = end + 1;
  }
  try {
    const dfg::GraphSpec g = dfg::load_graph_text(
        text, DFG_SOURCE_DIR "/test/graphs/fuzz_input.yaml", catalog(), options);
    // A graph that validated is rendered too (dfg graph): it must not trip on what passed.
    (void)dfg::to_dot(g);
    (void)dfg::to_mermaid(g);
  } catch (const dfg::GraphError& e) {
    if (e.diagnostics().empty()) __builtin_trap();  // an error must say what is wrong
  }
  return 0;
}

// Fuzzes the occupancy map's bytes as a query server or the map quality evaluation receives them
// (dfg.msg.OccupancyMap `data`, possibly from another host): dfg::map_io::tree_from_bytes() on
// arbitrary bytes, and, for inputs starting with byte 'H' ('O'), on a well-formed .bt (.ot)
// header (node count and resolution from the input) over arbitrary tree bytes, the case
// octomap's own readers crash on.
//
// Contract: a tree or a BadTreeBytes saying why, never a crash, another exception or a sanitizer
// report; a tree read is written again with the same node count and that reads back alike.
#include <fuzzer/FuzzedDataProvider.h>

#include <cstdio>
#include <string>
#include <vector>

#include "dfg_map_io/octree_bytes.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::uint8_t> bytes;
  if (size > 0 && (data[0] == 'H' || data[0] == 'O')) {
    FuzzedDataProvider in(data + 1, size - 1);
    const auto nodes = in.ConsumeIntegralInRange<unsigned>(0, 100000);
    const double res = in.ConsumeBool() ? 0.1 : in.ConsumeFloatingPoint<double>();
    const std::string first =
        data[0] == 'H' ? "# Octomap OcTree binary file" : "# Octomap OcTree file";
    const std::string header = first + "\nid OcTree\nsize " + std::to_string(nodes) + "\nres " +
                               std::to_string(res) + "\ndata\n";
    bytes.assign(header.begin(), header.end());
    const auto bits = in.ConsumeRemainingBytes<std::uint8_t>();
    bytes.insert(bytes.end(), bits.begin(), bits.end());
  } else {
    bytes.assign(data, data + size);
  }
  std::unique_ptr<octomap::OcTree> tree;
  try {
    tree = dfg::map_io::tree_from_bytes(bytes);
  } catch (const dfg::map_io::BadTreeBytes&) {
    return 0;  // refused, with the reason
  }
  for (bool full : {false, true}) {
    const auto again = dfg::map_io::tree_from_bytes(dfg::map_io::tree_to_bytes(*tree, full));
    if (again->size() != tree->size()) {
      std::fprintf(stderr, "%zu nodes read, %zu after writing them again (%s)\n", tree->size(),
                   again->size(), full ? ".ot" : ".bt");
      __builtin_trap();
    }
  }
  return 0;
}

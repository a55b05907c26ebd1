#pragma once
// `dfg record`, `dfg replay`, `dfg bag info|echo`: MCAP recording and replay (libdfg_record).
namespace CLI {
class App;
}

namespace dfg::cli {

/// Adds the subcommands to `app`.
void register_record_commands(CLI::App& app);
/// After parsing: runs the selected record/replay/bag subcommand and returns its exit status,
/// or -1 when none of them was selected.
int run_record_commands();

}  // namespace dfg::cli

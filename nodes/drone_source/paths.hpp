#pragma once
// Where relative paths in parameters and scene files are looked up.
#include <optional>
#include <string>
#include <vector>

namespace dfg::drone_source {

/// The repository root this node was built from.
std::string repo_root();
/// The shared data folder: $DFG_DATA, else <repo>/../shared/data.
std::string data_root();

/// The first of `bases`/`path` that exists (or `path` itself when absolute and existing);
/// `tried` receives every candidate, for the error message.
std::optional<std::string> resolve_path(const std::string& path,
                                        const std::vector<std::string>& bases,
                                        std::vector<std::string>& tried);

}  // namespace dfg::drone_source

#pragma once
// Where relative paths in parameters and scene files are looked up.
//
// The plugin carries no source-tree path: the shipped scenes and the data folder are found in a
// `share/dfg` folder beside the plugin's own file, as `cmake --install` lays it out
// (<prefix>/lib/dfg/plugins/ and <prefix>/share/dfg/scenes) and as the build tree mirrors it
// (build/plugins/ and build/share/dfg/, made by nodes/drone_source/CMakeLists.txt).
#include <optional>
#include <string>
#include <vector>

namespace dfg::drone_source {

/// The `share/dfg` folder of the installation (or build tree) this plugin belongs to: the first
/// `<ancestor>/share/dfg/scenes` of the plugin file's folder, up to four levels up
/// (<prefix>/lib/<multiarch>/dfg/plugins). "" when
/// there is none (a plugin copied elsewhere); then only the graph's folder, `base_dir` and the
/// working directory are searched.
std::string share_dir();
/// The data folder (real images, datasets): $DFG_DATA, else share_dir()/data where it exists,
/// else "".
std::string data_root();

/// The first of `bases`/`path` that exists (or `path` itself when absolute and existing);
/// `tried` receives every candidate, for the error message. Empty bases are skipped.
std::optional<std::string> resolve_path(const std::string& path,
                                        const std::vector<std::string>& bases,
                                        std::vector<std::string>& tried);

}  // namespace dfg::drone_source

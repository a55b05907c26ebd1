#pragma once
// Plugins: one shared library per node folder, exporting two C symbols:
//
//   dfg_plugin_abi       the DFG_ABI_VERSION it was built against (read before anything else)
//   dfg_plugin_manifest  the node types it provides (name, declare, create)
//
// A node file ends with DFG_NODE(Class, "type_name"); a library with several node types uses
// DFG_PLUGIN(DFG_TYPE(A, "a"), DFG_TYPE(B, "b")) once instead.
//
// Catalog loads every libdfg_*.so on the search path and knows each node type's contract
// without constructing a node. The search path is, in order: the folders in DFG_PLUGIN_PATH
// (colon-separated), the build tree's plugin folder, the installed plugin folder.
//
// On demand (Catalog::on_demand(), what `dfg run` uses), a plugin is loaded only when a type is
// looked up: first the file named after the type, libdfg_<type>.so, in the search path's order,
// then (a plugin named otherwise, or with several types) every plugin. So a process loads the
// code of the nodes it runs and no other (a ground station needs no drone driver installed).
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "dfg/contract.hpp"
#include "dfg/node_env.hpp"
#include "dfg/value.hpp"
#include "dfg/version.hpp"

namespace dfg {

class Node;

/// Makes a node instance from its checked parameters and its environment.
using NodeFactory = std::unique_ptr<Node> (*)(const Params&, const NodeEnv&);

struct NodeTypeEntry {
  const char* name;
  void (*declare)(Contract&);
  NodeFactory create;
};

struct PluginManifest {
  std::uint32_t abi_version;
  const char* framework_version;
  std::size_t count;
  const NodeTypeEntry* types;
};

/// Makes a node of a type registered in this program with state of its own
/// (Catalog::add_in_process): e.g. the DDS link or a replay, whose nodes need their owner.
using NodeMaker = std::function<std::unique_ptr<Node>(const Params&, const NodeEnv&)>;

/// A node type as the catalog knows it.
struct NodeType {
  std::string name;
  std::string plugin;  ///< path of the library it came from ("" when registered in-process)
  Contract contract;
  NodeFactory create = nullptr;  ///< a plugin's (or add()'s) factory; null for add_in_process
  NodeMaker make;                ///< what the executor calls: `create`, or add_in_process's maker
};

/// A plugin that could not be used, and why.
struct PluginFailure {
  std::string path;
  std::string reason;
};

class Catalog {
 public:
  Catalog();
  ~Catalog();
  Catalog(const Catalog&) = delete;
  Catalog& operator=(const Catalog&) = delete;
  Catalog(Catalog&&) noexcept;
  Catalog& operator=(Catalog&&) noexcept;

  /// Loads every plugin on the default search path (see above).
  static Catalog from_search_path();
  /// Loads the plugins on the default search path only when find() asks for their types (see
  /// above); types(), nearest() and failures() load every plugin first. Not thread-safe (no
  /// more than loading ever was): look types up before the graph runs.
  static Catalog on_demand(std::vector<std::string> folders = default_search_path());
  /// The default search path, in order.
  static std::vector<std::string> default_search_path();

  /// Loads every libdfg_*.so in `dir` (not recursive). Missing folders are ignored.
  void load_folder(const std::string& dir);
  /// Loads one plugin file; a failure is recorded (and returned false), never thrown.
  bool load_plugin(const std::string& path);
  /// Registers a node type compiled into this program (tests, tools).
  void add(const NodeTypeEntry& entry, const std::string& origin = "");
  /// Registers a node type of this program whose contract is known only at run time (a replay
  /// node has the recording's outputs) and whose nodes need state that `make` holds (so no
  /// global registry is needed). A type of that name registered this way before is replaced;
  /// one of a plugin is not (false, with the reason in failures()), nor an inconsistent
  /// contract. Use a name per owner: nodes already made keep their own objects, but an executor
  /// built from the old type would find the new one's maker.
  bool add_in_process(const std::string& name, Contract contract, NodeMaker make,
                      const std::string& origin);

  const NodeType* find(const std::string& type) const;
  /// find() without loading anything: a type registered or loaded already, else nullptr.
  const NodeType* find_loaded(const std::string& type) const;
  const std::map<std::string, NodeType>& types() const {
    load_deferred();
    return types_;
  }
  const std::vector<PluginFailure>& failures() const {
    load_deferred();
    return failures_;
  }
  /// The files opened so far, in order (one that could not be opened is only in failures()).
  std::vector<std::string> loaded_plugins() const;
  /// The folders load_folder() was given, in order (whether or not they exist), so that an
  /// unknown node type can say where it was looked for.
  const std::vector<std::string>& searched_folders() const { return searched_; }
  /// Known type names closest to `type` (edit distance), best first, at most `n`.
  std::vector<std::string> nearest(const std::string& type, std::size_t n = 3) const;

 private:
  struct Library;
  // What a plugin file holds is known only once it is loaded, so an on-demand catalog loads from
  // lookups that are const to the caller: the loaded state is mutable.
  void load_deferred() const;
  void load_folder_now(const std::string& dir) const;
  bool load_plugin_now(const std::string& path) const;
  void add_now(const NodeTypeEntry& entry, const std::string& origin) const;
  mutable std::vector<std::unique_ptr<Library>> libraries_;  // destroyed after types_
  mutable std::map<std::string, NodeType> types_;
  mutable std::vector<PluginFailure> failures_;
  std::vector<std::string> searched_;
  mutable std::vector<std::string> deferred_;  // folders of an on-demand catalog not yet loaded
};

namespace detail {

/// The factory of node class N: N(const Params&, const NodeEnv&) when N has that constructor,
/// else N(const Params&) (every node written before NodeEnv existed), chosen at compile time.
template <class N>
std::unique_ptr<Node> construct_node(const Params& p, const NodeEnv& env) {
  if constexpr (std::is_constructible_v<N, const Params&, const NodeEnv&>) {
    return std::make_unique<N>(p, env);
  } else {
    static_assert(std::is_constructible_v<N, const Params&>,
                  "a node class needs a constructor N(const dfg::Params&) or "
                  "N(const dfg::Params&, const dfg::NodeEnv&)");
    return std::make_unique<N>(p);
  }
}

}  // namespace detail

}  // namespace dfg

#define DFG_TYPE(CLASS, NAME) \
  ::dfg::NodeTypeEntry { NAME, &CLASS::declare, &::dfg::detail::construct_node<CLASS> }

#define DFG_PLUGIN(...)                                                                       \
  extern "C" __attribute__((visibility("default"))) const std::uint32_t dfg_plugin_abi =      \
      DFG_ABI_VERSION;                                                                        \
  extern "C" __attribute__((visibility("default"))) const ::dfg::PluginManifest*              \
  dfg_plugin_manifest() {                                                                     \
    static const ::dfg::NodeTypeEntry kTypes[] = {__VA_ARGS__};                               \
    static const ::dfg::PluginManifest kManifest{DFG_ABI_VERSION, DFG_VERSION_STRING,         \
                                                 sizeof(kTypes) / sizeof(kTypes[0]), kTypes}; \
    return &kManifest;                                                                        \
  }

#define DFG_NODE(CLASS, NAME) DFG_PLUGIN(DFG_TYPE(CLASS, NAME))

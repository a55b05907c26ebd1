// Plugin loading failures are recorded with a reason, never thrown, and validation names them.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "dfg/graph.hpp"
#include "dfg/plugin.hpp"

static const dfg::PluginFailure* failure_for(const dfg::Catalog& c, const std::string& file) {
  for (const auto& f : c.failures())
    if (f.path.find(file) != std::string::npos) return &f;
  return nullptr;
}

TEST(Plugins, DemoPluginLoadsFromTheBuildTree) {
  auto c = dfg::Catalog::from_search_path();
  const auto* t = c.find("counter");
  ASSERT_TRUE(t);
  EXPECT_NE(t->plugin.find("libdfg_demo.so"), std::string::npos);
  EXPECT_TRUE(t->contract.is_source());
  EXPECT_TRUE(c.find("adder"));
}

TEST(Plugins, BadPluginsAreRecordedWithTheReason) {
  dfg::Catalog c;
  c.load_folder(DFG_TEST_PLUGIN_DIR);
  EXPECT_TRUE(c.types().empty());
  const auto* abi = failure_for(c, "libdfg_bad_abi.so");
  ASSERT_TRUE(abi);
  EXPECT_NE(abi->reason.find(
                std::string("built for dfg plugin ABI version 999, but this framework (dfg ") +
                DFG_VERSION_STRING + ") has ABI version " + std::to_string(DFG_ABI_VERSION)),
            std::string::npos)
      << abi->reason;
  const auto* notp = failure_for(c, "libdfg_not_a_plugin.so");
  ASSERT_TRUE(notp);
  EXPECT_NE(notp->reason.find("not a dfg plugin"), std::string::npos);
  const auto* garbage = failure_for(c, "libdfg_garbage.so");
  ASSERT_TRUE(garbage);
  EXPECT_NE(garbage->reason.find("cannot load"), std::string::npos);
}

TEST(Plugins, ValidationOfAnUnknownTypeNamesThePluginsThatFailed) {
  dfg::Catalog c;
  c.load_folder(DFG_TEST_PLUGIN_DIR);
  try {
    dfg::load_graph_text("graph: t\nnodes:\n  x: {type: bad_abi_node}\n", "g.yaml", c);
    FAIL();
  } catch (const dfg::GraphError& e) {
    ASSERT_EQ(e.diagnostics().size(), 1u);
    const auto& m = e.diagnostics()[0].message;
    EXPECT_NE(m.find("unknown node type 'bad_abi_node'"), std::string::npos) << m;
    EXPECT_NE(m.find("libdfg_bad_abi.so was not loaded: built for dfg plugin ABI version 999"),
              std::string::npos)
        << m;
  }
}

// On demand, a type is looked up in the plugin named after it before any other is loaded: a
// host loads the code of its own nodes only. The folder holds the demo plugin under the name
// of one of its types and a file that is no plugin at all.
TEST(Plugins, OnDemandLoadsThePluginNamedAfterTheTypeAndNoOther) {
  const auto all = dfg::Catalog::from_search_path();
  const auto* demo = all.find("printer");
  ASSERT_TRUE(demo);
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("dfg_on_demand_" + std::to_string(getpid()));
  fs::create_directories(dir);
  fs::copy_file(demo->plugin, dir / "libdfg_printer.so", fs::copy_options::overwrite_existing);
  fs::copy_file(std::string(DFG_TEST_PLUGIN_DIR) + "/libdfg_garbage.so", dir / "libdfg_a.so",
                fs::copy_options::overwrite_existing);
  {
    auto c = dfg::Catalog::on_demand({dir.string()});
    EXPECT_TRUE(c.loaded_plugins().empty()) << "nothing is loaded before a lookup";
    ASSERT_TRUE(c.find("printer"));
    EXPECT_EQ(c.loaded_plugins(), std::vector<std::string>{(dir / "libdfg_printer.so").string()});
    EXPECT_TRUE(c.find("scale")) << "the other types of a loaded plugin are known at once";
    EXPECT_EQ(c.loaded_plugins().size(), 1u);
    EXPECT_TRUE(c.find_loaded("counter"));
    EXPECT_FALSE(c.find_loaded("no_such_type"));
    EXPECT_EQ(c.loaded_plugins().size(), 1u);
    // A type no file is named after: every plugin is tried, and the failures are known.
    EXPECT_FALSE(c.find("no_such_type"));
    EXPECT_EQ(c.loaded_plugins().size(), 1u);
    EXPECT_TRUE(failure_for(c, "libdfg_a.so"));
  }
  {
    auto c = dfg::Catalog::on_demand({dir.string()});
    EXPECT_FALSE(c.types().empty()) << "types() loads every plugin";
    EXPECT_TRUE(failure_for(c, "libdfg_a.so"));
  }
  std::error_code ec;
  fs::remove_all(dir, ec);
}

// Plugin loading failures are recorded with a reason, never thrown, and validation names them.
#include <gtest/gtest.h>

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

// `dfg schema` as an editor uses it: the JSON Schema it prints accepts every graph file shipped
// in graphs/ (read as yaml-language-server reads YAML) and rejects, at the right place, what
// `dfg validate` would reject for a parameter or an input: a misspelt parameter, a wrong value
// type, a value out of range, a string outside its choices, an unknown input, an unknown type.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>
#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validator.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace {

using nlohmann::json;

std::string run(const std::string& cmd) {
  std::string out;
  std::unique_ptr<FILE, int (*)(FILE*)> p(popen(cmd.c_str(), "r"), pclose);
  if (!p) return out;
  char buf[65536];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p.get())) > 0) out.append(buf, n);
  return out;
}

/// YAML as JSON, plain scalars typed as YAML 1.2's core schema types them.
json to_json(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      return nullptr;
    case YAML::NodeType::Sequence: {
      json a = json::array();
      for (const auto& e : n) a.push_back(to_json(e));
      return a;
    }
    case YAML::NodeType::Map: {
      json o = json::object();
      for (const auto& kv : n) o[kv.first.as<std::string>()] = to_json(kv.second);
      return o;
    }
    case YAML::NodeType::Scalar: {
      const std::string s = n.Scalar();
      if (n.Tag() == "!") return s;  // quoted: a string
      if (s == "true" || s == "false") return s == "true";
      if (s == "null" || s == "~") return nullptr;
      try {
        std::size_t used = 0;
        const long long i = std::stoll(s, &used);
        if (used == s.size()) return i;
        const double d = std::stod(s, &used);
        if (used == s.size()) return d;
      } catch (const std::exception&) {
      }
      return s;
    }
  }
  return nullptr;
}

class Schema : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    text_ = new std::string(run(std::string(DFG_BIN) + " schema"));
    doc_ = new json(json::parse(*text_));
    schema_ = new valijson::Schema;
    valijson::SchemaParser parser;
    valijson::adapters::NlohmannJsonAdapter adapter(*doc_);
    parser.populateSchema(adapter, *schema_);
  }
  static void TearDownTestSuite() {
    delete schema_;
    delete doc_;
    delete text_;
  }
  /// The validation errors of a graph file's text, one "path: message" each.
  static std::string errors(const std::string& yaml) {
    json g = to_json(YAML::Load(yaml));
    valijson::Validator v;
    valijson::ValidationResults results;
    valijson::adapters::NlohmannJsonAdapter target(g);
    if (v.validate(*schema_, target, &results)) return "";
    std::string all;
    valijson::ValidationResults::Error e;
    while (results.popError(e)) {
      std::string path;
      for (const auto& c : e.context) path += c;
      all += path + ": " + e.description + "\n";
    }
    return all.empty() ? "invalid" : all;
  }
  static std::string* text_;
  static json* doc_;
  static valijson::Schema* schema_;
};
std::string* Schema::text_ = nullptr;
json* Schema::doc_ = nullptr;
valijson::Schema* Schema::schema_ = nullptr;

TEST_F(Schema, KnowsTheNodeTypesAndTheirParameters) {
  const json& node = (*doc_)["definitions"]["node"];
  const auto& types = node["properties"]["type"]["enum"];
  EXPECT_NE(std::find(types.begin(), types.end(), "controller"), types.end());
  EXPECT_NE(text_->find("\"d_crit\""), std::string::npos);
  EXPECT_EQ(node["allOf"].size(), types.size());
}

TEST_F(Schema, AcceptsEveryShippedGraph) {
  namespace fs = std::filesystem;
  int n = 0;
  for (const auto& e : fs::recursive_directory_iterator(fs::path(DFG_SOURCE_DIR) / "graphs")) {
    if (e.path().extension() != ".yaml" || e.path().parent_path().filename() == "scenes" ||
        e.path().parent_path().filename() == "calibration")
      continue;
    std::ifstream in(e.path());
    std::stringstream ss;
    ss << in.rdbuf();
    EXPECT_EQ(errors(ss.str()), "") << e.path();
    ++n;
  }
  EXPECT_GT(n, 20);
}

const char* const kGood = R"(graph: t
nodes:
  mesh:
    type: bpa
    params: {max_samples: 1000}
    inputs: {cloud: tri/cloud}
  sub:
    include: pipeline/x.yaml
    params: {anything: 1}
)";

TEST_F(Schema, RejectsWhatTheContractsReject) {
  EXPECT_EQ(errors(kGood), "");
  auto with = [](const std::string& from, const std::string& to) {
    std::string s = kGood;
    s.replace(s.find(from), from.size(), to);
    return s;
  };
  // A subgraph's own parameter in place of a number.
  EXPECT_EQ(errors(with("{max_samples: 1000}", "{max_samples: \"${samples}\"}")), "");
  EXPECT_NE(errors(with("max_samples", "max_sample")), "");                // misspelt parameter
  EXPECT_NE(errors(with("1000}", "many}")), "");                           // not an integer
  EXPECT_NE(errors(with("1000}", "0}")), "");                              // below its minimum
  EXPECT_NE(errors(with("{cloud: tri/cloud}", "{clud: tri/cloud}")), "");  // no such input
  EXPECT_NE(errors(with("type: bpa", "type: bpaa")), "");                  // no such type
  const std::string controller = "graph: t\nnodes:\n  c:\n    type: controller\n    params:\n";
  EXPECT_EQ(errors(controller + "      mode: assisted\n"), "");
  EXPECT_NE(errors(controller + "      mode: asisted\n"), "");  // outside its choices
}

}  // namespace

// Graph file loading: YAML parse -> JSON Schema (valijson) -> flatten includes -> --set
// overrides -> checks against node contracts. Every check collects diagnostics instead of
// stopping at the first, so a user sees all problems of a file at once.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validator.hpp>

#include "dfg/graph.hpp"
#include "graph_schema.hpp"
#include "params_resolve.hpp"
#include "value_json.hpp"
#include "yaml_value.hpp"

namespace dfg {

std::string Diagnostic::str() const {
  std::ostringstream os;
  os << where.file;
  if (where.line > 0) os << ':' << where.line << ':' << where.column;
  os << ": " << message;
  return os.str();
}

static std::string join_diagnostics(const std::vector<Diagnostic>& d) {
  std::string s;
  for (const auto& x : d) s += (s.empty() ? "" : "\n") + x.str();
  return s;
}

GraphError::GraphError(std::vector<Diagnostic> diagnostics)
    : std::runtime_error(join_diagnostics(diagnostics)), diagnostics_(std::move(diagnostics)) {}

const NodeSpec* GraphSpec::find(const std::string& id) const {
  for (const auto& n : nodes)
    if (n.id == id) return &n;
  return nullptr;
}

namespace {

std::string dirname_of(const std::string& path) {
  auto slash = path.rfind('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

std::string join_names(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s.empty() ? "(none)" : s;
}

template <class Specs>
std::string port_names(const Specs& specs) {
  std::vector<std::string> names;
  for (const auto& s : specs) names.push_back(s.name);
  return join_names(names);
}

struct PortRef {
  std::string node, port;
};

PortRef split_ref(const std::string& ref) {
  auto slash = ref.find('/');
  if (slash == std::string::npos) return {ref, ""};
  return {ref.substr(0, slash), ref.substr(slash + 1)};
}

// A flattened node before contract checks.
struct RawNode {
  std::string id, type, host;
  Value::Map params;
  std::map<std::string, SourceLocation> param_where;
  LatencyModel latency;
  std::optional<ErrorPolicy> on_error;
  std::optional<Nanos> watchdog;
  SourceLocation where, type_where;
};

struct RawEdge {
  PortRef from, to;  // flat ids
  std::optional<int> queue;
  std::optional<QueuePolicy> policy;
  std::optional<Nanos> deadline;
  SourceLocation where;
};

struct RawClient {
  PortRef client, server;
  SourceLocation where;
};

struct RawExpose {
  PortRef output;  // flat ids
  SourceLocation where;
  bool command_line = false;  // --expose (not the graph file's `expose:`)
};

// What a (sub)graph file exposes to the file that includes it.
struct Scope {
  std::map<std::string, std::vector<PortRef>> exported_inputs;
  std::map<std::string, PortRef> exported_outputs;
  std::map<std::string, SourceLocation> output_where;
};

std::vector<Diagnostic> sorted(std::vector<Diagnostic> d) {
  std::stable_sort(d.begin(), d.end(), [](const Diagnostic& a, const Diagnostic& b) {
    if (a.where.file != b.where.file) return false;  // keep files in the order found
    return std::tie(a.where.line, a.where.column) < std::tie(b.where.line, b.where.column);
  });
  return d;
}

}  // namespace

const char* graph_file_schema() { return detail::kGraphSchemaJson; }

namespace {

// The parsed graph schema, built once per process and only read after: it is a constant
// compiled into the library, and parsing it took about 20 ms of every load under the
// sanitizers (most of the time of a small graph; fuzz/graph_loader_fuzzer.cpp runs many).
const valijson::Schema& graph_schema() {
  static const std::unique_ptr<const valijson::Schema> schema = [] {
    auto s = std::make_unique<valijson::Schema>();
    nlohmann::json doc = nlohmann::json::parse(detail::kGraphSchemaJson);
    valijson::SchemaParser parser;
    valijson::adapters::NlohmannJsonAdapter adapter(doc);
    parser.populateSchema(adapter, *s);
    return std::unique_ptr<const valijson::Schema>(std::move(s));
  }();
  return *schema;
}

// The largest queue depth of an edge: the schema's "maximum" of `queue` (graph.schema.json).
constexpr int kMaxQueue = 1000000;

class Loader {
 public:
  Loader(const Catalog& catalog, const LoadOptions& options)
      : catalog_(catalog), options_(options) {}

  GraphSpec load(const std::string& text, const std::string& file) {
    YAML::Node root;
    if (!parse(text, file, root)) throw GraphError(diags_);
    if (!unique_keys(root, file, "") || !check_schema(root, file)) throw GraphError(sorted(diags_));
    GraphSpec g;
    g.file = file;
    read_top(root, file, g);
    std::vector<std::string> stack{file};
    flatten(root, file, "", {}, "", stack);
    apply_overrides();
    check_contracts(g);
    if (!diags_.empty()) throw GraphError(sorted(diags_));
    return g;
  }

 private:
  SourceLocation at(const std::string& file, const YAML::Mark& m) const {
    if (m.is_null()) return {file, 0, 0};
    return {file, m.line + 1, m.column + 1};
  }
  void error(SourceLocation where, std::string msg) {
    diags_.push_back({std::move(where), std::move(msg)});
  }

  bool parse(const std::string& text, const std::string& file, YAML::Node& out) {
    try {
      out = YAML::Load(text);
    } catch (const YAML::ParserException& e) {
      SourceLocation where = at(file, e.mark);
      std::string msg = "YAML syntax error: " + e.msg;
      if (e.msg == "illegal map value" || e.msg == "end of map not found")
        explain_indentation(text, e.mark.line, where, msg);
      error(where, msg);
      return false;
    }
    if (!out.IsMap()) {
      error(at(file, out.Mark()), "a graph file is a YAML map with at least 'nodes:'");
      return false;
    }
    return true;
  }

  // yaml-cpp words a line indented wrongly by what it then fails to parse ("illegal map
  // value" at a ':' of the line, "end of map not found"). When the line's indentation shows why,
  // say so and point at the line's start: deeper than a line above that has a value already
  // (YAML reads it as more of that value), or matching none of the maps it could belong to.
  static void explain_indentation(const std::string& text, int line0, SourceLocation& where,
                                  std::string& msg) {
    std::vector<std::string> lines;
    std::stringstream ss(text);
    for (std::string l; std::getline(ss, l);) lines.push_back(l);
    if (line0 < 0 || line0 >= static_cast<int>(lines.size())) return;
    auto indent = [](const std::string& l) {
      return static_cast<int>(
          l.find_first_not_of(' ') == std::string::npos ? l.size() : l.find_first_not_of(' '));
    };
    auto blank = [&](const std::string& l) {
      std::size_t k = l.find_first_not_of(' ');
      return k == std::string::npos || l[k] == '#';
    };
    const int x = indent(lines[line0]);
    // The lines above that could be its siblings or parents: each less indented than the last.
    std::vector<int> above;  // line indices
    for (int i = line0 - 1; i >= 0; --i) {
      if (blank(lines[i])) continue;
      if (above.empty() || indent(lines[i]) < indent(lines[above.back()])) above.push_back(i);
    }
    if (above.empty()) return;
    const int p = above.front(), y = indent(lines[p]);
    const std::string l = std::to_string(line0 + 1), pl = std::to_string(p + 1);
    if (x > y) {
      const std::string& prev = lines[p];
      const std::size_t colon = prev.find(": ");
      if (colon == std::string::npos || prev.find_first_not_of(' ', colon + 1) == std::string::npos)
        return;  // line p opens a map or list: a deeper line is right there
      msg += ": bad indentation: line " + l + " is indented deeper (" + std::to_string(x) +
             " spaces) than line " + pl + " above it (" + std::to_string(y) +
             "), which has its value already, so YAML reads line " + l +
             " as more of that value; a key of the same map takes " + std::to_string(y) + " spaces";
    } else {
      std::string levels;
      for (int i : above) {
        if (indent(lines[i]) == x) return;  // a sibling of some map: not an indentation slip
        levels += (levels.empty() ? "" : ", ") + std::to_string(indent(lines[i])) + " (line " +
                  std::to_string(i + 1) + ")";
      }
      msg += ": bad indentation: line " + l + " is indented by " + std::to_string(x) +
             " spaces, but the keys it could belong with are at " + levels +
             "; indent it like the keys of its map";
    }
    where.line = line0 + 1;
    where.column = x + 1;
  }

  // Numbers are read with the typing the schema stage checked (yaml_to_value), not yaml-cpp's
  // as<T>(), which accepts other spellings: a scalar the schema passed as a number must not
  // throw here (the fuzzer found one).
  static double number(const YAML::Node& n) { return detail::yaml_to_value(n).as_double(); }

  // --- keys given twice -------------------------------------------------------------------
  // yaml-cpp keeps both entries of a key given twice in one map. The schema stage sees the last
  // (through Value::Map), node["key"] below reads the first, so a first entry of any shape
  // slipped past the schema (found by fuzz/graph_loader_fuzzer.cpp: a node given twice, first
  // as a scalar, threw YAML::BadSubscript out of the loader). Every such key is an error, before
  // anything else reads the file. `prefix` is the include prefix of the file's node ids.
  bool unique_keys(const YAML::Node& root, const std::string& file, const std::string& prefix) {
    const std::size_t before = diags_.size();
    walk_keys(root, file, prefix, {});
    return diags_.size() == before;
  }
  void walk_keys(const YAML::Node& n, const std::string& file, const std::string& prefix,
                 const std::vector<std::string>& path) {
    if (n.IsSequence()) {
      for (const auto& e : n) walk_keys(e, file, prefix, path);
      return;
    }
    if (!n.IsMap()) return;
    std::set<std::string> seen;
    for (const auto& kv : n) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : std::string();
      if (kv.first.IsScalar() && !seen.insert(key).second) {
        std::string msg;
        if (path.size() == 1 && path[0] == "nodes")
          msg = "duplicate node id '" + prefix + key + "'";
        else if (path.size() == 3 && path[0] == "nodes" && path[2] == "inputs")
          msg = "input '" + key + "' of node '" + prefix + path[1] +
                "' is wired twice (one producer per input)";
        else if (path.size() == 3 && path[0] == "nodes" && path[2] == "params")
          msg = "parameter '" + key + "' of node '" + prefix + path[1] + "' is given twice";
        else {
          std::string where;
          for (const auto& p : path) where += (where.empty() ? "" : ".") + p;
          msg = "key '" + key + "' is given twice" +
                (where.empty() ? std::string(" at the top level") : " in '" + where + "'");
        }
        error(at(file, kv.first.Mark()), msg);
      }
      std::vector<std::string> sub = path;
      sub.push_back(key);
      walk_keys(kv.second, file, prefix, sub);
    }
  }

  // --- JSON Schema stage ---------------------------------------------------------------
  bool check_schema(const YAML::Node& root, const std::string& file) {
    if (schema_doc_.is_null())
      schema_doc_ = nlohmann::ordered_json::parse(detail::kGraphSchemaJson);
    const valijson::Schema& schema = graph_schema();
    // Validated as JSON converted with YAML's own scalar typing, so that the schema's types
    // are checked strictly (valijson's yaml-cpp adapter sees every scalar as a string).
    nlohmann::json doc = detail::to_json(detail::yaml_to_value(root));
    valijson::Validator validator(valijson::Validator::kStrongTypes);
    valijson::ValidationResults results;
    valijson::adapters::NlohmannJsonAdapter target(doc);
    if (validator.validate(schema, target, &results)) return true;
    // Names (node ids, host names) are checked by `propertyNames`, which valijson reports only
    // as "property name 'nodes'" at the top level: check them here, at each name's place.
    const std::size_t bad_names = check_names(root, file);
    // valijson reports a problem and then every enclosing constraint that failed because of
    // it; keep the deepest message of each path and word it for a graph-file author.
    std::map<std::vector<std::string>, std::string> deepest;
    valijson::ValidationResults::Error e;
    std::vector<valijson::ValidationResults::Error> all;
    while (results.popError(e)) all.push_back(e);
    std::size_t before = diags_.size();
    std::set<std::string> seen;
    // An error whose path is a strict prefix of another's is the enclosing constraint failing
    // because of the deeper one (anyOf branches, nested objects): report the deeper one only.
    auto has_deeper = [&](const std::vector<std::string>& ctx) {
      for (const auto& other : all)
        if (other.context.size() > ctx.size() &&
            std::equal(ctx.begin(), ctx.end(), other.context.begin()))
          return true;
      return false;
    };
    // One message per path: unknown keys each; otherwise the most telling description.
    std::map<std::vector<std::string>, std::vector<std::string>> by_path;
    std::vector<std::vector<std::string>> order;
    for (const auto& err : all) {
      // The wrapper of a bad name, reported above at the name itself.
      if (bad_names > 0 && err.context.size() <= 1 &&
          err.description.find("associated with property name") != std::string::npos)
        continue;
      bool specific =
          err.description.find("could not be validated using 'properties'") != std::string::npos ||
          err.description.find("Missing required property") != std::string::npos;
      if (!specific && has_deeper(err.context)) continue;
      if (!by_path.count(err.context)) order.push_back(err.context);
      by_path[err.context].push_back(err.description);
    }
    auto rank = [](const std::string& d) {
      if (d.find("oneOf") != std::string::npos || d.find("exactly one") != std::string::npos)
        return 0;
      if (d.find("enum") != std::string::npos) return 1;
      if (d.find("anyOf") != std::string::npos || d.find("regex") != std::string::npos) return 2;
      if (d.find("Missing required") != std::string::npos) return 3;
      return 4;
    };
    for (const auto& ctx : order) {
      const auto& descs = by_path[ctx];
      std::vector<std::string> chosen;
      for (const auto& d : descs)
        if (d.find("could not be validated using 'properties'") != std::string::npos)
          chosen.push_back(d);
      if (chosen.empty()) {
        chosen.push_back(*std::min_element(
            descs.begin(), descs.end(),
            [&](const std::string& x, const std::string& y) { return rank(x) < rank(y); }));
      }
      for (const auto& d : chosen) {
        std::string msg;
        SourceLocation where = locate(root, ctx, file, msg, d);
        std::string key =
            where.file + std::to_string(where.line) + ":" + std::to_string(where.column) + msg;
        if (seen.insert(key).second) error(where, msg);
      }
    }
    // Only wrappers: report the outermost one.
    if (diags_.size() == before && bad_names == 0 && !all.empty()) {
      std::string msg;
      SourceLocation where = locate(root, all.front().context, file, msg, all.front().description);
      error(where, msg);
    }
    return false;
  }

  // Node ids and host names: letters, digits and '_', not starting with a digit (the schema's
  // propertyNames pattern); '.' joins a subgraph's ids and '/' a port, so neither may appear.
  static bool valid_name(const std::string& s) {
    if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0]))) return false;
    return std::all_of(s.begin(), s.end(), [](char ch) {
      return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_';
    });
  }
  std::size_t check_names(const YAML::Node& root, const std::string& file) {
    std::size_t bad = 0;
    for (const char* section : {"nodes", "hosts"}) {
      if (!root[section]) continue;  // (IsMap() of a missing key throws)
      const YAML::Node m = root[section];
      if (!m.IsMap()) continue;
      const std::string what = section == std::string("nodes") ? "node id" : "host name";
      for (const auto& kv : m) {
        const std::string name = kv.first.IsScalar() ? kv.first.Scalar() : std::string();
        if (valid_name(name)) continue;
        ++bad;
        error(at(file, kv.first.Mark()),
              what + " '" + name +
                  "' may contain only letters, digits and '_' and must not start with a digit "
                  "(e.g. " +
                  suggest_name(name) + ")");
      }
    }
    return bad;
  }
  static std::string suggest_name(const std::string& s) {
    std::string out;
    for (char ch : s) out += std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
    if (out.empty() || std::isdigit(static_cast<unsigned char>(out[0]))) out = "n_" + out;
    return "'" + out + "'";
  }

  // The keys the schema allows in the map at `context` (walking properties,
  // additionalProperties and $refs), in the schema's order: "" when it names none.
  std::string allowed_keys(const std::vector<std::string>& context) const {
    const nlohmann::ordered_json* cur = &schema_doc_;
    auto resolve = [&](const nlohmann::ordered_json* n) {
      for (int hops = 0; hops < 8 && n->is_object() && n->contains("$ref"); ++hops) {
        std::string ref = (*n)["$ref"].get<std::string>();  // "#/definitions/x"
        if (ref.rfind("#/definitions/", 0) != 0) break;
        const auto& defs = schema_doc_["definitions"];
        auto it = defs.find(ref.substr(14));
        if (it == defs.end()) break;
        n = &*it;
      }
      return n;
    };
    for (std::size_t i = 1; i < context.size(); ++i) {
      std::string key = context[i];
      if (key.size() >= 2 && key.front() == '[' && key.back() == ']')
        key = key.substr(1, key.size() - 2);
      cur = resolve(cur);
      if (!cur->is_object()) return "";
      auto props = cur->find("properties");
      if (props != cur->end() && props->contains(key))
        cur = &(*props)[key];
      else if (cur->contains("additionalProperties") && (*cur)["additionalProperties"].is_object())
        cur = &(*cur)["additionalProperties"];
      else
        return "";
    }
    cur = resolve(cur);
    if (!cur->is_object() || !cur->contains("properties")) return "";
    std::string out;
    for (const auto& [k, _] : (*cur)["properties"].items()) out += (out.empty() ? "" : ", ") + k;
    return out;
  }

  // Walks a valijson context ("<root>", "[nodes]", "[gate]", ...) to the YAML node it names,
  // and turns the description into a message that names the path.
  SourceLocation locate(const YAML::Node& root, const std::vector<std::string>& context,
                        const std::string& file, std::string& msg, const std::string& description) {
    // Note: YAML::Node::operator= writes through to the referenced node; walk with reset().
    YAML::Node cur;
    cur.reset(root);
    std::string path;
    for (std::size_t i = 1; i < context.size(); ++i) {
      std::string key = context[i];
      if (key.size() >= 2 && key.front() == '[' && key.back() == ']')
        key = key.substr(1, key.size() - 2);
      if (cur.IsMap()) {
        YAML::Node next;
        bool found = false;
        for (const auto& kv : cur)
          if (kv.first.Scalar() == key) {
            next.reset(kv.second);
            found = true;
          }
        if (!found) break;
        cur.reset(next);
      } else if (cur.IsSequence()) {
        std::size_t idx = std::strtoul(key.c_str(), nullptr, 10);
        if (idx >= cur.size()) break;
        YAML::Node item = cur[idx];
        cur.reset(item);
      } else {
        break;
      }
      path += (path.empty() ? "" : ".") + key;
    }
    SourceLocation where = at(file, cur.Mark());
    const std::string prefix = "'" + (path.empty() ? std::string("(top level)") : path) + "': ";
    // Unknown keys: point at the key itself and list what is allowed.
    const std::string marker =
        "could not be validated using 'properties' or 'additionalProperties' constraints: '";
    auto p = description.find(marker);
    if (p != std::string::npos && cur.IsMap()) {
      std::string name = description.substr(p + marker.size());
      name = name.substr(0, name.find('\''));
      for (const auto& kv : cur)
        if (kv.first.Scalar() == name) where = at(file, kv.first.Mark());
      std::string allowed = allowed_keys(context);
      msg = "unknown key '" + name + "'" +
            (path.empty() ? " at the top level" : " in '" + path + "'") +
            (allowed.empty() ? "" : " (expected one of: " + allowed + ")");
      return where;
    }
    if (description.find("oneOf") != std::string::npos ||
        description.find("exactly one") != std::string::npos) {
      msg =
          prefix + "a node has exactly one of 'type' (a node type) or 'include' (a subgraph file)";
      return where;
    }
    if (path.rfind("hosts.", 0) == 0 && context.size() >= 4) {
      // A host setting (framework/dds/README.md): say what the key takes.
      std::string key = path.substr(path.rfind('.') + 1);
      bool in_list = !key.empty() && std::isdigit(static_cast<unsigned char>(key[0]));
      if (in_list) {
        std::string up = path.substr(0, path.rfind('.'));
        key = up.substr(up.rfind('.') + 1);
      }
      static const std::map<std::string, std::string> kTakes = {
          {"partition",
           "a partition name is a non-empty string without * ? [ ] or \\, or a list of them"},
          {"domain", "a DDS domain id is an integer 0..230"},
          {"max_message_size", "expected a size: bytes (65500) or a string such as 64kB, 8MB"},
          {"fragment_size", "expected a size: bytes (65000) or a string such as 64kB, 8MB"},
          {"whc_high", "expected a size: bytes or a string such as 64kB, 8MB"},
          {"socket_receive_buffer", "expected a size: bytes or a string such as 64kB, 8MB"},
          {"socket_send_buffer", "expected a size: bytes or a string such as 64kB, 8MB"},
          {"participant_index", "expected an index, auto, none or default"}};
      auto it = kTakes.find(key);
      if (it != kTakes.end()) {
        msg = prefix + it->second;
        return where;
      }
      if (description.find("Missing required property") != std::string::npos) {
        msg = prefix + description +
              " (security needs identity_ca, identity_certificate, private_key, permissions_ca, "
              "governance and permissions: tools/dds_security/make_security.sh makes them)";
        return where;
      }
      msg = prefix + description;
      return where;
    }
    if (path.size() > 6 && path.compare(path.size() - 6, 6, ".queue") == 0 &&
        path.find(".inputs.") != std::string::npos) {
      // A queue depth that is no integer (1.5, 1e20, 99999999999999999999) or out of range.
      msg = prefix + "queue must be an integer from 1 to " + std::to_string(kMaxQueue) + ", got '" +
            (cur.IsScalar() ? cur.Scalar() : std::string("a non-scalar")) + "'";
      return where;
    }
    if (description.find("regex") != std::string::npos ||
        description.find("anyOf") != std::string::npos) {
      msg = prefix +
            "expected a port reference 'node/port' or {from: node/port, queue: N, policy: P, "
            "deadline: S}, got '" +
            (cur.IsScalar() ? cur.Scalar() : std::string("a ") + (cur.IsMap() ? "map" : "list")) +
            "'";
      return where;
    }
    if (description.find("Failed to match against any enum values") != std::string::npos) {
      msg = prefix + "'" + (cur.IsScalar() ? cur.Scalar() : std::string("?")) +
            "' is not an allowed value";
      if (path.find("policy") != std::string::npos)
        msg += " (drop_oldest, drop_newest, block)";
      else if (path.find("on_error") != std::string::npos)
        msg += " (stop, drop)";
      else if (path == "clock")
        msg += " (wall, deterministic)";
      return where;
    }
    if (description.find("Missing required property 'nodes'") != std::string::npos) {
      msg = "a graph file needs a 'nodes:' map";
      return where;
    }
    msg = prefix + description;
    return where;
  }

  // --- top level and flattening -----------------------------------------------------------
  void read_top(const YAML::Node& root, const std::string& file, GraphSpec& g) {
    g.name = root["graph"] ? root["graph"].Scalar() : file;
    if (root["description"]) g.description = root["description"].Scalar();
    if (root["clock"])
      g.clock =
          root["clock"].Scalar() == "deterministic" ? ClockKind::kDeterministic : ClockKind::kWall;
    if (root["on_error"])
      g.on_error = root["on_error"].Scalar() == "drop" ? ErrorPolicy::kDrop : ErrorPolicy::kStop;
    if (root["duration"]) g.duration = number(root["duration"]);
    if (root["hosts"]) {
      for (const auto& kv : root["hosts"]) {
        g.hosts[kv.first.Scalar()] = detail::yaml_to_value(kv.second);
        note_host_where(kv.first.Scalar(), kv.first, kv.second, file, g.host_where);
      }
    }
    hosts_ = g.hosts;
    default_policy_ = g.on_error;
    top_file_ = file;
  }

  // The place of every key under a host (the value's place for the deepest ones).
  void note_host_where(const std::string& path, const YAML::Node& key, const YAML::Node& value,
                       const std::string& file, std::map<std::string, SourceLocation>& out) {
    out[path] = at(file, (value.IsMap() || value.IsNull()) ? key.Mark() : value.Mark());
    if (value.IsMap())
      for (const auto& kv : value)
        note_host_where(path + "." + kv.first.Scalar(), kv.first, kv.second, file, out);
  }

  // Substitutes ${name} in strings of a subgraph's parameters.
  Value substitute(const Value& v, const Value::Map& args) {
    if (v.kind() == Value::Kind::kString) {
      const std::string& s = v.as_string();
      if (s.size() > 3 && s.rfind("${", 0) == 0 && s.back() == '}' &&
          s.find("${", 2) == std::string::npos) {
        auto it = args.find(s.substr(2, s.size() - 3));
        if (it != args.end()) return it->second;  // whole value: keeps its type
      }
      std::string out;
      std::size_t pos = 0;
      while (pos < s.size()) {
        auto open = s.find("${", pos);
        if (open == std::string::npos) break;
        auto close = s.find('}', open);
        if (close == std::string::npos) break;
        out += s.substr(pos, open - pos);
        auto it = args.find(s.substr(open + 2, close - open - 2));
        out += it != args.end()
                   ? (it->second.kind() == Value::Kind::kString ? it->second.as_string()
                                                                : it->second.to_string())
                   : s.substr(open, close - open + 1);
        pos = close + 1;
      }
      out += s.substr(std::min(pos, s.size()));
      return Value(out);
    }
    if (v.kind() == Value::Kind::kList) {
      Value::List l;
      for (const auto& e : v.as_list()) l.push_back(substitute(e, args));
      return Value(l);
    }
    if (v.kind() == Value::Kind::kMap) {
      Value::Map m;
      for (const auto& [k, e] : v.as_map()) m[k] = substitute(e, args);
      return Value(m);
    }
    return v;
  }

  // Loads one file's nodes (recursing into includes); returns what it exports.
  Scope flatten(const YAML::Node& root, const std::string& file, const std::string& prefix,
                const Value::Map& args, const std::string& host_default,
                std::vector<std::string>& stack) {
    Scope scope;
    std::map<std::string, Scope> children;  // include id -> its scope
    std::set<std::string> local_ids;
    const YAML::Node nodes = root["nodes"];
    // Pass 1: nodes and includes.
    for (const auto& kv : nodes) {
      const std::string id = kv.first.Scalar();
      const YAML::Node n = kv.second;
      SourceLocation where = at(file, kv.first.Mark());
      if (!local_ids.insert(id).second) {
        error(where, "duplicate node id '" + id + "'");
        continue;
      }
      std::string host = n["host"] ? n["host"].Scalar() : host_default;
      if (n["host"] && hosts_.empty()) {
        error(at(file, n["host"].Mark()),
              "node '" + prefix + id + "' names host '" + host +
                  "', but the graph declares no hosts (add a top-level 'hosts:' map, e.g. "
                  "hosts: {" +
                  host + ": {}}, or drop the node's 'host:')");
      } else if (n["host"] && hosts_.find(host) == hosts_.end()) {
        std::vector<std::string> known;
        for (const auto& [h, _] : hosts_) known.push_back(h);
        error(at(file, n["host"].Mark()),
              "node '" + prefix + id + "' names host '" + host +
                  "', which the graph does not declare (hosts: " + join_names(known) + ")");
      }
      if (n["include"]) {
        children[id] = include(n, id, file, prefix, host, args, stack);
        continue;
      }
      RawNode raw;
      raw.id = prefix + id;
      raw.type = n["type"].Scalar();
      raw.host = host;
      raw.where = where;
      raw.type_where = at(file, n["type"].Mark());
      if (n["params"] && n["params"].IsMap()) {
        std::set<std::string> seen;
        for (const auto& p : n["params"]) {
          const std::string name = p.first.Scalar();
          SourceLocation pw = at(file, p.first.Mark());
          if (!seen.insert(name).second) {
            error(pw, "parameter '" + name + "' of node '" + raw.id + "' is given twice");
            continue;
          }
          raw.params[name] = substitute(detail::yaml_to_value(p.second), args);
          raw.param_where[name] = at(file, p.second.Mark());
        }
      }
      if (n["latency"]) {
        const YAML::Node l = n["latency"];
        if (l.Scalar() == "measured")
          raw.latency.kind = LatencyModel::Kind::kMeasured;
        else if (l.Scalar() != "none")
          raw.latency = {LatencyModel::Kind::kFixed, from_seconds(number(l))};
      }
      if (n["on_error"])
        raw.on_error = n["on_error"].Scalar() == "drop" ? ErrorPolicy::kDrop : ErrorPolicy::kStop;
      if (n["watchdog"]) raw.watchdog = from_seconds(number(n["watchdog"]));
      if (!hosts_.empty() && raw.host.empty()) {
        std::vector<std::string> known;
        for (const auto& [h, _] : hosts_) known.push_back(h);
        error(where, "node '" + raw.id + "' has no 'host:' but the graph declares hosts (" +
                         join_names(known) + ")");
      }
      if (flat_ids_.count(raw.id))
        error(where, "duplicate node id '" + raw.id + "' (after including subgraphs)");
      flat_ids_.insert(raw.id);
      nodes_.push_back(std::move(raw));
    }
    // Resolves a reference in this file's scope to a flat node/port.
    auto resolve = [&](const std::string& ref, const SourceLocation& where, bool& ok) -> PortRef {
      PortRef r = split_ref(ref);
      ok = true;
      auto child = children.find(r.node);
      if (child != children.end()) {
        auto out = child->second.exported_outputs.find(r.port);
        if (out == child->second.exported_outputs.end()) {
          std::vector<std::string> names;
          for (const auto& [k, _] : child->second.exported_outputs) names.push_back(k);
          error(where, "subgraph '" + prefix + r.node + "' exports no output '" + r.port +
                           "' (it exports: " + join_names(names) + ")");
          ok = false;
          return {};
        }
        return out->second;
      }
      if (!local_ids.count(r.node)) {
        error(where,
              "'" + ref + "' names node '" + r.node + "', which is not in " +
                  (prefix.empty() ? std::string("the graph")
                                  : "subgraph '" + prefix.substr(0, prefix.size() - 1) + "'") +
                  nearest_node(r.node, local_ids));
        ok = false;
        return {};
      }
      return {prefix + r.node, r.port};
    };
    // Pass 2: edges and clients.
    for (const auto& kv : nodes) {
      const std::string id = kv.first.Scalar();
      const YAML::Node n = kv.second;
      bool is_include = static_cast<bool>(n["include"]);
      if (n["inputs"] && n["inputs"].IsMap()) {
        std::set<std::string> ports;
        for (const auto& in : n["inputs"]) {
          const std::string port = in.first.Scalar();
          SourceLocation pw = at(file, in.first.Mark());
          if (!ports.insert(port).second) {
            error(pw, "input '" + port + "' of node '" + prefix + id +
                          "' is wired twice (one producer per input)");
            continue;
          }
          RawEdge e;
          const YAML::Node v = in.second;
          std::string from;
          e.where = at(file, v.Mark());
          if (v.IsScalar()) {
            from = v.Scalar();
          } else {
            from = v["from"].Scalar();
            e.where = at(file, v["from"].Mark());
            if (v["queue"])
              e.queue = static_cast<int>(
                  std::min<std::int64_t>(detail::yaml_to_value(v["queue"]).as_int(), 1 << 30));
            if (v["policy"]) e.policy = parse_queue_policy(v["policy"].Scalar());
            if (v["deadline"]) e.deadline = from_seconds(number(v["deadline"]));
          }
          bool ok = false;
          e.from = resolve(from, e.where, ok);
          if (!ok) {
            // The input is wired, to something wrong (reported): not "not connected" as well.
            if (!is_include) unresolved_inputs_.insert({prefix + id, port});
            continue;
          }
          if (is_include) {
            auto& child = children[id];
            auto target = child.exported_inputs.find(port);
            if (target == child.exported_inputs.end()) {
              std::vector<std::string> names;
              for (const auto& [k, _] : child.exported_inputs) names.push_back(k);
              error(pw, "subgraph '" + prefix + id + "' has no input '" + port +
                            "' (its inputs: " + join_names(names) + ")");
              continue;
            }
            for (const auto& t : target->second) {
              RawEdge copy = e;
              copy.to = t;
              edges_.push_back(copy);
            }
          } else {
            e.to = {prefix + id, port};
            edges_.push_back(e);
          }
        }
      }
      if (n["clients"] && n["clients"].IsMap()) {
        if (is_include) {
          error(at(file, n["clients"].Mark()),
                "an include node takes params and inputs; wire clients inside the subgraph");
          continue;
        }
        for (const auto& c : n["clients"]) {
          RawClient rc;
          rc.where = at(file, c.second.Mark());
          rc.client = {prefix + id, c.first.Scalar()};
          bool ok = false;
          rc.server = resolve(c.second.Scalar(), rc.where, ok);
          if (ok) clients_.push_back(rc);
        }
      }
    }
    // Outputs exposed on DDS (any file; a subgraph's output may be named through its include).
    if (root["expose"] && root["expose"].IsSequence()) {
      for (const auto& x : root["expose"]) {
        RawExpose r;
        r.where = at(file, x.Mark());
        bool ok = false;
        r.output = resolve(x.Scalar(), r.where, ok);
        if (ok) expose_.push_back(r);
      }
    }
    // Exports (subgraph files).
    if (root["inputs"]) {
      for (const auto& kv : root["inputs"]) {
        std::vector<std::string> refs;
        if (kv.second.IsSequence()) {
          for (const auto& r : kv.second) refs.push_back(r.Scalar());
        } else {
          refs.push_back(kv.second.Scalar());
        }
        for (const auto& ref : refs) {
          PortRef r = split_ref(ref);
          if (!local_ids.count(r.node) || children.count(r.node)) {
            error(at(file, kv.second.Mark()),
                  "exported input '" + kv.first.Scalar() + "' names '" + ref +
                      "', which is not an input of a node in this file");
            continue;
          }
          scope.exported_inputs[kv.first.Scalar()].push_back({prefix + r.node, r.port});
        }
      }
    }
    if (root["outputs"]) {
      for (const auto& kv : root["outputs"]) {
        bool ok = false;
        SourceLocation w = at(file, kv.second.Mark());
        PortRef r = resolve(kv.second.Scalar(), w, ok);
        if (ok) {
          scope.exported_outputs[kv.first.Scalar()] = r;
          scope.output_where[kv.first.Scalar()] = w;
        }
      }
    }
    return scope;
  }

  std::string nearest_node(const std::string& name, const std::set<std::string>& ids) {
    std::string best;
    std::size_t best_d = 1000;
    for (const auto& id : ids) {
      std::size_t d = 0;
      std::size_t n = std::min(id.size(), name.size());
      for (std::size_t i = 0; i < n; ++i) d += id[i] != name[i];
      d += std::max(id.size(), name.size()) - n;
      if (d < best_d) {
        best_d = d;
        best = id;
      }
    }
    if (!best.empty() && best_d <= std::max<std::size_t>(2, name.size() / 3))
      return " (did you mean '" + best + "'?)";
    return "";
  }

  // `args_here`: the parameters of the file that holds the include node. Its `include:` may name
  // one (`${name}`), so that a subgraph's parameter chooses which subgraph fills a place in it
  // (one pipeline file, with a parameter for the stage its variants swap).
  Scope include(const YAML::Node& n, const std::string& id, const std::string& file,
                const std::string& prefix, const std::string& host, const Value::Map& args_here,
                std::vector<std::string>& stack) {
    const YAML::Node inc = n["include"];
    SourceLocation where = at(file, inc.Mark());
    const Value chosen = substitute(Value(inc.Scalar()), args_here);
    const std::string named =
        chosen.kind() == Value::Kind::kString ? chosen.as_string() : chosen.to_string();
    std::string path = named;
    if (path.empty() || path[0] != '/') path = dirname_of(file) + path;
    if (std::find(stack.begin(), stack.end(), path) != stack.end()) {
      error(where,
            "include cycle: '" + path + "' includes itself (through " + join_names(stack) + ")");
      return {};
    }
    std::ifstream in(path);
    if (!in) {
      error(where, "cannot read included graph '" + named + "' (looked for " + path + ")");
      return {};
    }
    std::stringstream ss;
    ss << in.rdbuf();
    YAML::Node child;
    if (!parse(ss.str(), path, child)) return {};
    if (!unique_keys(child, path, prefix + id + ".") || !check_schema(child, path)) return {};
    // The subgraph's own parameters: defaults from its file, values from the include node.
    Value::Map args;
    if (child["params"]) {
      for (const auto& p : child["params"])
        args[p.first.Scalar()] = detail::yaml_to_value(p.second);
    }
    if (n["params"] && n["params"].IsMap()) {
      for (const auto& p : n["params"]) {
        const std::string name = p.first.Scalar();
        if (!args.count(name)) {
          std::vector<std::string> known;
          for (const auto& [k, _] : args) known.push_back(k);
          error(at(file, p.first.Mark()), "subgraph '" + prefix + id + "' (" + named +
                                              ") has no parameter '" + name +
                                              "' (its parameters: " + join_names(known) + ")");
          continue;
        }
        args[name] = detail::yaml_to_value(p.second);
      }
    }
    if (n["latency"] || n["on_error"] || n["watchdog"] || n["type"])
      error(where, "an include node takes include, host, params and inputs only");
    stack.push_back(path);
    Scope s = flatten(child, path, prefix + id + ".", args, host, stack);
    stack.pop_back();
    return s;
  }

  void apply_overrides() {
    for (const auto& o : options_.overrides) {
      SourceLocation where{"<command line>", 0, 0};
      auto eq = o.find('=');
      auto dot = eq == std::string::npos ? std::string::npos : o.rfind('.', eq);
      if (eq == std::string::npos || dot == std::string::npos || dot == 0) {
        error(where, "--set " + o + ": expected node.param=value");
        continue;
      }
      std::string node = o.substr(0, dot), param = o.substr(dot + 1, eq - dot - 1),
                  text = o.substr(eq + 1);
      auto it = std::find_if(nodes_.begin(), nodes_.end(),
                             [&](const RawNode& r) { return r.id == node; });
      if (it == nodes_.end()) {
        error(where, "--set " + o + ": no node '" + node + "' in the graph" +
                         nearest_node(node, flat_ids_));
        continue;
      }
      Value v;
      try {
        v = detail::yaml_to_value(YAML::Load(text));
      } catch (const YAML::Exception& e) {
        error(where, "--set " + o + ": value is not valid YAML: " + e.msg);
        continue;
      }
      it->params[param] = v;
      it->param_where[param] = where;
    }
  }

  // --- contract checks --------------------------------------------------------------------
  void check_contracts(GraphSpec& g) {
    std::map<std::string, const NodeType*> types;
    std::map<std::string, const RawNode*> remote;  // LoadOptions::host: other hosts' nodes
    for (auto& raw : nodes_) {
      if (!options_.host.empty() && raw.host != options_.host) {
        // Only named here: its host loads and checks it (LoadOptions::host).
        remote[raw.id] = &raw;
        NodeSpec spec;
        spec.id = raw.id;
        spec.type = raw.type;
        spec.host = raw.host;
        spec.params = Params(raw.params);
        spec.latency = raw.latency;
        spec.on_error = raw.on_error.value_or(default_policy_);
        spec.watchdog = raw.watchdog;
        spec.where = raw.where;
        g.nodes.push_back(std::move(spec));
        continue;
      }
      const NodeType* t = catalog_.find(raw.type);
      if (!t) {
        std::string msg = "node '" + raw.id + "': unknown node type '" + raw.type + "'";
        auto near = catalog_.nearest(raw.type);
        if (!near.empty()) msg += " (nearest known: " + join_names(near) + ")";
        if (catalog_.types().empty())
          msg += "; no node types were found on the plugin search path (DFG_PLUGIN_PATH)";
        for (const auto& f : catalog_.failures())
          msg += "; plugin " + f.path + " was not loaded: " + f.reason;
        // Where it was looked for: a node built out of tree and installed elsewhere is found
        // only through DFG_PLUGIN_PATH.
        const auto& dirs = catalog_.searched_folders();
        if (!dirs.empty())
          msg += "; plugin folders searched: " + join_names(dirs) +
                 " (more with DFG_PLUGIN_PATH=dir[:dir...])";
        error(raw.type_where, msg);
        continue;
      }
      types[raw.id] = t;
      std::vector<detail::ParamProblem> problems;
      NodeSpec spec;
      spec.params = detail::resolve_params(t->contract, raw.params, raw.id, raw.type, problems);
      if (replaced(raw.id)) problems.clear();  // the caller drops them with the node
      for (const auto& p : problems) {
        auto w = raw.param_where.find(p.name);
        error(w != raw.param_where.end() ? w->second : raw.where, p.message);
      }
      spec.id = raw.id;
      spec.type = raw.type;
      spec.host = raw.host;
      spec.latency = raw.latency;
      spec.on_error = raw.on_error.value_or(default_policy_);
      spec.watchdog = raw.watchdog;
      spec.where = raw.where;
      g.nodes.push_back(std::move(spec));
    }
    std::map<std::pair<std::string, std::string>, int> producers;
    // Nodes with an edge to an input they lack: their required inputs are not reported as
    // unconnected too (the misspelt name is most likely the missing input: one error, not two).
    std::set<std::string> misnamed_inputs;
    for (const auto& e : edges_) {
      auto from_t = types.find(e.from.node);
      auto to_t = types.find(e.to.node);
      const std::string ref = e.from.node + "/" + e.from.port;
      if (from_t == types.end() && !flat_ids_.count(e.from.node)) {
        error(e.where, "'" + ref + "': no node '" + e.from.node + "'");
        continue;
      }
      if (remote.count(e.from.node) || remote.count(e.to.node)) {
        crossing_edge(e, from_t == types.end() ? nullptr : from_t->second,
                      to_t == types.end() ? nullptr : to_t->second, remote, producers, g);
        continue;
      }
      if (from_t == types.end() || to_t == types.end()) {  // unknown type reported already
        if (to_t != types.end() && to_t->second->contract.find_input(e.to.port))
          ++producers[{e.to.node, e.to.port}];
        continue;
      }
      const Contract& fc = from_t->second->contract;
      const Contract& tc = to_t->second->contract;
      const PortSpec* out = fc.find_output(e.from.port);
      const PortSpec* in = tc.find_input(e.to.port);
      // The input is wired, even if the edge has another problem: no second "not connected".
      if (in && ++producers[{e.to.node, e.to.port}] > 1) {
        error(e.where, "input '" + e.to.port + "' of node '" + e.to.node +
                           "' has more than one producer ('" + ref +
                           "' is the second); merge them in a node instead");
        continue;
      }
      bool bad = false;
      if (!in) {
        error(e.where, "node '" + e.to.node + "' (" + to_t->second->name + ") has no input '" +
                           e.to.port + "'; its inputs are: " + port_names(tc.inputs()));
        misnamed_inputs.insert(e.to.node);
        bad = true;
      }
      if (!out) {
        std::string extra = fc.find_service(e.from.port)
                                ? " ('" + e.from.port + "' is a service: wire it under clients:)"
                                : "";
        error(e.where, "node '" + e.from.node + "' (" + from_t->second->name + ") has no output '" +
                           e.from.port + "'; its outputs are: " + port_names(fc.outputs()) + extra);
        bad = true;
      }
      if (bad) continue;
      if (in->type != out->type) {
        error(e.where, "input '" + e.to.port + "' of node '" + e.to.node + "' (" +
                           to_t->second->name + ") takes " + in->type + ", but '" + ref +
                           "' emits " + out->type);
        continue;
      }
      g.edges.push_back(edge_spec(e, out->type, in->queue));
    }
    // Required inputs left unconnected.
    for (const auto& raw : nodes_) {
      auto t = types.find(raw.id);
      if (t == types.end() || misnamed_inputs.count(raw.id) || replaced(raw.id)) continue;
      for (const auto& in : t->second->contract.inputs()) {
        if (in.optional || producers.count({raw.id, in.name}) ||
            unresolved_inputs_.count({raw.id, in.name}))
          continue;
        error(raw.where,
              "input '" + in.name + "' (" + in.type + ") of node '" + raw.id + "' (" + raw.type +
                  ") is not connected; wire it under inputs: or use a node that does not need it");
      }
    }
    // Clients.
    std::set<std::pair<std::string, std::string>> wired;
    for (const auto& c : clients_) {
      auto ct = types.find(c.client.node);
      auto st = types.find(c.server.node);
      if (remote.count(c.client.node) || remote.count(c.server.node)) {
        crossing_client(c, ct == types.end() ? nullptr : ct->second,
                        st == types.end() ? nullptr : st->second, wired, g);
        continue;
      }
      if (ct == types.end() || st == types.end()) continue;
      const ServiceSpec* client = ct->second->contract.find_client(c.client.port);
      const std::string ref = c.server.node + "/" + c.server.port;
      if (!client) {
        error(c.where, "node '" + c.client.node + "' (" + ct->second->name +
                           ") has no client port '" + c.client.port +
                           "'; its clients are: " + port_names(ct->second->contract.clients()));
        continue;
      }
      if (!wired.insert({c.client.node, c.client.port}).second) {
        error(c.where,
              "client '" + c.client.port + "' of node '" + c.client.node + "' is wired twice");
        continue;
      }
      if (c.client.node == c.server.node) {
        error(c.where, "node '" + c.client.node +
                           "' cannot call its own service (it would wait for itself)");
        continue;
      }
      const ServiceSpec* service = st->second->contract.find_service(c.server.port);
      if (!service) {
        std::string what = st->second->contract.find_output(c.server.port)
                               ? " ('" + c.server.port + "' is an output, not a service)"
                               : "";
        error(c.where, "client '" + c.client.port + "' of node '" + c.client.node +
                           "' is wired to '" + ref + "', which is not a service" + what +
                           "; services of '" + c.server.node + "' (" + st->second->name +
                           "): " + port_names(st->second->contract.services()));
        continue;
      }
      if (service->request_type != client->request_type ||
          service->reply_type != client->reply_type) {
        error(c.where, "client '" + c.client.port + "' of node '" + c.client.node + "' calls " +
                           client->request_type + " -> " + client->reply_type + ", but service '" +
                           ref + "' serves " + service->request_type + " -> " +
                           service->reply_type);
        continue;
      }
      g.clients.push_back({c.client.node, c.client.port, c.server.node, c.server.port,
                           client->request_type, client->reply_type, c.where});
    }
    check_expose(types, remote, g);
  }

  EdgeSpec edge_spec(const RawEdge& e, const std::string& type, const QueueSettings& queue) const {
    EdgeSpec spec;
    spec.from_node = e.from.node;
    spec.from_port = e.from.port;
    spec.to_node = e.to.node;
    spec.to_port = e.to.port;
    spec.type = type;
    spec.queue = queue;
    if (e.queue) spec.queue.depth = *e.queue;
    if (e.policy) spec.queue.policy = *e.policy;
    spec.deadline = e.deadline;
    spec.where = e.where;
    return spec;
  }

  // LoadOptions::host: an edge with at least one end on another host. This host's end is checked
  // and gives the edge its type (and, for an input here, its queue); the other end is its own
  // host's to check. Between two other hosts nothing is known: the edge keeps an empty type and
  // the queue the graph file gives (the step clock and the topic names need only the ends).
  template <class Remote, class Producers>
  void crossing_edge(const RawEdge& e, const NodeType* from_t, const NodeType* to_t,
                     const Remote& remote, Producers& producers, GraphSpec& g) {
    const std::string ref = e.from.node + "/" + e.from.port;
    if (!from_t && !remote.count(e.from.node)) return;  // unknown type here, reported already
    if (!to_t && !remote.count(e.to.node)) return;
    if (from_t) {
      const PortSpec* out = from_t->contract.find_output(e.from.port);
      if (!out) {
        error(e.where, "node '" + e.from.node + "' (" + from_t->name + ") has no output '" +
                           e.from.port +
                           "'; its outputs are: " + port_names(from_t->contract.outputs()));
        return;
      }
      g.edges.push_back(edge_spec(e, out->type, QueueSettings{}));
      return;
    }
    if (to_t) {
      const PortSpec* in = to_t->contract.find_input(e.to.port);
      if (!in) {
        error(e.where, "node '" + e.to.node + "' (" + to_t->name + ") has no input '" + e.to.port +
                           "'; its inputs are: " + port_names(to_t->contract.inputs()));
        return;
      }
      if (++producers[{e.to.node, e.to.port}] > 1) {
        error(e.where, "input '" + e.to.port + "' of node '" + e.to.node +
                           "' has more than one producer ('" + ref +
                           "' is the second); merge them in a node instead");
        return;
      }
      g.edges.push_back(edge_spec(e, in->type, in->queue));
      return;
    }
    g.edges.push_back(edge_spec(e, "", QueueSettings{}));
  }

  // LoadOptions::host: a client binding with an end on another host; this host's end is checked.
  template <class Wired>
  void crossing_client(const RawClient& c, const NodeType* ct, const NodeType* st, Wired& wired,
                       GraphSpec& g) {
    ClientBinding b{c.client.node, c.client.port, c.server.node, c.server.port, "", "", c.where};
    if (ct) {
      const ServiceSpec* client = ct->contract.find_client(c.client.port);
      if (!client) {
        error(c.where, "node '" + c.client.node + "' (" + ct->name + ") has no client port '" +
                           c.client.port +
                           "'; its clients are: " + port_names(ct->contract.clients()));
        return;
      }
      if (!wired.insert({c.client.node, c.client.port}).second) {
        error(c.where,
              "client '" + c.client.port + "' of node '" + c.client.node + "' is wired twice");
        return;
      }
      b.request_type = client->request_type;
      b.reply_type = client->reply_type;
    } else if (st) {
      const ServiceSpec* service = st->contract.find_service(c.server.port);
      if (!service) {
        error(c.where, "client '" + c.client.port + "' of node '" + c.client.node +
                           "' is wired to '" + c.server.node + "/" + c.server.port +
                           "', which is not a service; services of '" + c.server.node + "' (" +
                           st->name + "): " + port_names(st->contract.services()));
        return;
      }
      b.request_type = service->request_type;
      b.reply_type = service->reply_type;
    }
    g.clients.push_back(b);
  }

  // `expose:` of the graph files and LoadOptions::expose (--expose): outputs of known nodes, each
  // once. Another host's output stays in the list with an empty type (that host exposes it);
  // named on this host's command line it is an error, since this process cannot publish it.
  template <class Types, class Remote>
  void check_expose(const Types& types, const Remote& remote, GraphSpec& g) {
    std::vector<RawExpose> all = expose_;
    for (const auto& ref : options_.expose) {
      RawExpose r;
      r.where = {"<command line>", 0, 0};
      r.command_line = true;
      if (ref.find('/') == std::string::npos) {
        error(r.where, "--expose '" + ref + "': name an output as node/port");
        continue;
      }
      r.output = split_ref(ref);
      if (!flat_ids_.count(r.output.node)) {
        error(r.where, "--expose '" + ref + "': no node '" + r.output.node + "' in the graph" +
                           nearest_node(r.output.node, flat_ids_));
        continue;
      }
      all.push_back(r);
    }
    std::set<std::pair<std::string, std::string>> seen;
    for (const auto& r : all) {
      const std::string ref = r.output.node + "/" + r.output.port;
      const std::string what = r.command_line ? "--expose '" + ref + "'" : "expose '" + ref + "'";
      auto rn = remote.find(r.output.node);
      if (rn != remote.end()) {
        if (r.command_line)
          error(r.where, what + ": node '" + r.output.node + "' runs on host '" + rn->second->host +
                             "', not on '" + options_.host +
                             "' (expose it in that host's process)");
        else if (seen.insert({r.output.node, r.output.port}).second)
          g.expose.push_back({r.output.node, r.output.port, "", r.where});
        continue;
      }
      auto t = types.find(r.output.node);
      if (t == types.end()) continue;  // unknown type, reported already
      const PortSpec* out = t->second->contract.find_output(r.output.port);
      if (!out) {
        error(r.where, what + ": node '" + r.output.node + "' (" + t->second->name +
                           ") has no output '" + r.output.port +
                           "'; its outputs are: " + port_names(t->second->contract.outputs()));
        continue;
      }
      if (seen.insert({r.output.node, r.output.port}).second)
        g.expose.push_back({r.output.node, r.output.port, out->type, r.where});
    }
  }

  bool replaced(const std::string& id) const {
    return std::find(options_.replaced.begin(), options_.replaced.end(), id) !=
           options_.replaced.end();
  }

  const Catalog& catalog_;
  const LoadOptions& options_;
  std::vector<Diagnostic> diags_;
  nlohmann::ordered_json schema_doc_;  // for naming the keys a map allows
  Value::Map hosts_;
  ErrorPolicy default_policy_ = ErrorPolicy::kStop;
  std::string top_file_;
  std::vector<RawNode> nodes_;
  std::vector<RawEdge> edges_;
  std::vector<RawClient> clients_;
  std::vector<RawExpose> expose_;
  std::set<std::string> flat_ids_;
  std::set<std::pair<std::string, std::string>> unresolved_inputs_;  // node, input
};

}  // namespace

GraphSpec load_graph_text(const std::string& text, const std::string& name, const Catalog& catalog,
                          const LoadOptions& options) {
  Loader loader(catalog, options);
  return loader.load(text, name);
}

GraphSpec load_graph(const std::string& path, const Catalog& catalog, const LoadOptions& options) {
  std::ifstream in(path);
  if (!in) throw GraphError({Diagnostic{{path, 0, 0}, "cannot read graph file"}});
  std::stringstream ss;
  ss << in.rdbuf();
  return load_graph_text(ss.str(), path, catalog, options);
}

}  // namespace dfg

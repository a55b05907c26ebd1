#include "commands.hpp"

#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "dfg/graph.hpp"
#include "dfg/plugin.hpp"
#ifdef DFG_HAVE_DDS
#include "dfg/dds/host_link.hpp"
#endif

namespace dfg::cli {

void print_failures(const Catalog& catalog) {
  for (const auto& f : catalog.failures())
    std::fprintf(stderr, "warning: plugin %s: %s\n", f.path.c_str(), f.reason.c_str());
}

namespace {

std::string json_str(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    o += c;
  }
  return o + "\"";
}

std::string range_text(const ParamSpec& p) {
  std::string r;
  if (p.min || p.max) {
    r = " [" + (p.min ? Value(*p.min).to_string() : std::string("-inf")) + ", " +
        (p.max ? Value(*p.max).to_string() : std::string("inf")) + "]";
  }
  if (!p.choices.empty()) {
    r += " {";
    for (std::size_t i = 0; i < p.choices.size(); ++i) r += (i ? "|" : "") + p.choices[i];
    r += "}";
  }
  return r;
}

void print_type(const NodeType& t) {
  const Contract& c = t.contract;
  std::printf("%s%s\n  %s\n  plugin: %s\n", t.name.c_str(), c.is_source() ? "  (source)" : "",
              c.doc().c_str(), t.plugin.c_str());
  if (!c.inputs().empty()) {
    std::printf("  inputs:\n");
    for (const auto& p : c.inputs())
      std::printf("    %-18s %-26s queue %d %s%s  %s\n", p.name.c_str(), p.type.c_str(),
                  p.queue.depth, to_string(p.queue.policy), p.optional ? ", optional" : "",
                  p.doc.c_str());
  }
  if (!c.sync_groups().empty()) {
    std::printf("  sync:\n");
    for (const auto& g : c.sync_groups()) {
      std::string members;
      for (const auto& i : g.inputs) members += (members.empty() ? "" : ", ") + i;
      std::printf("    %-12s %s\n", to_string(g.policy), members.c_str());
    }
  }
  if (!c.outputs().empty()) {
    std::printf("  outputs:\n");
    for (const auto& p : c.outputs())
      std::printf("    %-18s %-26s %s\n", p.name.c_str(), p.type.c_str(), p.doc.c_str());
  }
  if (!c.services().empty()) {
    std::printf("  services:\n");
    for (const auto& s : c.services())
      std::printf("    %-18s %s -> %s  %s\n", s.name.c_str(), s.request_type.c_str(),
                  s.reply_type.c_str(), s.doc.c_str());
  }
  if (!c.clients().empty()) {
    std::printf("  clients:\n");
    for (const auto& s : c.clients())
      std::printf("    %-18s %s -> %s  %s\n", s.name.c_str(), s.request_type.c_str(),
                  s.reply_type.c_str(), s.doc.c_str());
  }
  if (!c.params().empty()) {
    std::printf("  parameters:\n");
    for (const auto& p : c.params())
      std::printf("    %-22s %-15s = %-14s%s  %s\n", p.name.c_str(), ParamSpec::type_name(p.type),
                  p.default_value.to_string().c_str(), range_text(p).c_str(), p.doc.c_str());
  }
}

void print_type_json(const NodeType& t, bool last) {
  const Contract& c = t.contract;
  std::printf("  {\"type\": %s, \"doc\": %s, \"source\": %s, \"plugin\": %s,\n",
              json_str(t.name).c_str(), json_str(c.doc()).c_str(), c.is_source() ? "true" : "false",
              json_str(t.plugin).c_str());
  auto ports = [](const char* key, const std::vector<PortSpec>& ps) {
    std::printf("   %s: [", json_str(key).c_str());
    for (std::size_t i = 0; i < ps.size(); ++i)
      std::printf("%s{\"name\": %s, \"type\": %s, \"optional\": %s}", i ? ", " : "",
                  json_str(ps[i].name).c_str(), json_str(ps[i].type).c_str(),
                  ps[i].optional ? "true" : "false");
    std::printf("],\n");
  };
  ports("inputs", c.inputs());
  ports("outputs", c.outputs());
  auto services = [](const char* key, const std::vector<ServiceSpec>& ss) {
    std::printf("   %s: [", json_str(key).c_str());
    for (std::size_t i = 0; i < ss.size(); ++i)
      std::printf("%s{\"name\": %s, \"request\": %s, \"reply\": %s}", i ? ", " : "",
                  json_str(ss[i].name).c_str(), json_str(ss[i].request_type).c_str(),
                  json_str(ss[i].reply_type).c_str());
    std::printf("],\n");
  };
  services("services", c.services());
  services("clients", c.clients());
  std::printf("   \"params\": [");
  for (std::size_t i = 0; i < c.params().size(); ++i) {
    const auto& p = c.params()[i];
    std::printf("%s{\"name\": %s, \"type\": %s, \"default\": %s, \"doc\": %s}", i ? ", " : "",
                json_str(p.name).c_str(), json_str(ParamSpec::type_name(p.type)).c_str(),
                json_str(p.default_value.to_string()).c_str(), json_str(p.doc).c_str());
  }
  std::printf("]}%s\n", last ? "" : ",");
}

}  // namespace

bool load_graph_file(const std::string& path, const std::vector<std::string>& set,
                     const Catalog& catalog, GraphSpec& out) {
  LoadOptions o;
  o.overrides = set;
  return load_graph_file(path, o, catalog, out);
}

bool load_graph_file(const std::string& path, const LoadOptions& options, const Catalog& catalog,
                     GraphSpec& out) {
  try {
    out = load_graph(path, catalog, options);
    return true;
  } catch (const GraphError& e) {
    for (const auto& d : e.diagnostics()) std::fprintf(stderr, "%s\n", d.str().c_str());
    std::fprintf(stderr, "%zu error%s in %s\n", e.diagnostics().size(),
                 e.diagnostics().size() == 1 ? "" : "s", path.c_str());
    return false;
  }
}

int cmd_nodes(const std::string& type, bool json) {
  Catalog catalog = Catalog::from_search_path();
  print_failures(catalog);
  if (!type.empty()) {
    const NodeType* t = catalog.find(type);
    if (!t) {
      std::string near;
      for (const auto& n : catalog.nearest(type)) near += (near.empty() ? "" : ", ") + n;
      std::fprintf(stderr, "unknown node type '%s'%s\n", type.c_str(),
                   near.empty() ? "" : (" (nearest: " + near + ")").c_str());
      return 1;
    }
    if (json) {
      std::printf("[\n");
      print_type_json(*t, true);
      std::printf("]\n");
    } else {
      print_type(*t);
    }
    return 0;
  }
  if (json) std::printf("[\n");
  std::size_t i = 0;
  for (const auto& [name, t] : catalog.types()) {
    if (json)
      print_type_json(t, ++i == catalog.types().size());
    else {
      print_type(t);
      std::printf("\n");
    }
  }
  if (json) std::printf("]\n");
  if (catalog.types().empty()) {
    std::fprintf(stderr, "no node types found; search path:");
    for (const auto& d : Catalog::default_search_path()) std::fprintf(stderr, " %s", d.c_str());
    std::fprintf(stderr, "\n");
    return 1;
  }
  return 0;
}

int cmd_validate(const std::string& graph, const std::vector<std::string>& set,
                 const std::string& host) {
  Catalog catalog = host.empty() ? Catalog::from_search_path() : Catalog::on_demand();
  GraphSpec g;
  LoadOptions o;
  o.overrides = set;
  o.host = host;
  if (!load_graph_file(graph, o, catalog, g)) return 1;
  if (host.empty()) print_failures(catalog);  // on demand, only what it opened is known
  if (!host.empty() && !g.hosts.count(host)) {
    std::fprintf(stderr, "%s declares no host '%s'\n", graph.c_str(), host.c_str());
    return 1;
  }
#ifdef DFG_HAVE_DDS
  // The hosts' DDS settings too: a missing security file is reported here, with its line.
  try {
    dds::graph_host_settings(g);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
#endif
  std::printf("%s: ok (%zu nodes, %zu edges, %zu service clients)\n", graph.c_str(), g.nodes.size(),
              g.edges.size(), g.clients.size());
  return 0;
}

int cmd_graph(const std::string& graph, const std::string& format,
              const std::vector<std::string>& set) {
  Catalog catalog = Catalog::from_search_path();
  GraphSpec g;
  if (!load_graph_file(graph, set, catalog, g)) return 1;
  std::fputs((format == "mermaid" ? to_mermaid(g) : to_dot(g)).c_str(), stdout);
  return 0;
}

}  // namespace dfg::cli

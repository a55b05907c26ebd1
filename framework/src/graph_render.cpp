// The wiring of a graph as Graphviz dot or Mermaid, with message types on the edges.
#include <map>
#include <sstream>

#include "dfg/graph.hpp"

namespace dfg {

static std::string short_type(const std::string& t) {
  auto dot = t.rfind('.');
  return dot == std::string::npos ? t : t.substr(dot + 1);
}

static std::string dot_id(const std::string& id) {
  std::string s = "\"";
  for (char c : id) s += (c == '"' ? '\'' : c);
  return s + "\"";
}

std::string to_dot(const GraphSpec& g) {
  std::ostringstream os;
  os << "digraph " << dot_id(g.name) << " {\n  rankdir=LR;\n  node [shape=box, style=rounded];\n";
  std::map<std::string, std::vector<const NodeSpec*>> by_host;
  for (const auto& n : g.nodes) by_host[n.host].push_back(&n);
  for (const auto& [host, nodes] : by_host) {
    if (!host.empty())
      os << "  subgraph " << dot_id("cluster_" + host) << " {\n    label=" << dot_id(host) << ";\n";
    for (const auto* n : nodes)
      os << (host.empty() ? "  " : "    ") << dot_id(n->id)
         << " [label=" << dot_id(n->id + "\\n(" + n->type + ")") << "];\n";
    if (!host.empty()) os << "  }\n";
  }
  for (const auto& e : g.edges) {
    os << "  " << dot_id(e.from_node) << " -> " << dot_id(e.to_node)
       << " [label=" << dot_id(e.from_port + " -> " + e.to_port + "\\n" + e.type) << "];\n";
  }
  for (const auto& c : g.clients) {
    os << "  " << dot_id(c.client_node) << " -> " << dot_id(c.server_node)
       << " [style=dashed, label=" << dot_id(c.client_port + " calls " + c.service) << "];\n";
  }
  os << "}\n";
  return os.str();
}

std::string to_mermaid(const GraphSpec& g) {
  std::ostringstream os;
  auto mid = [](const std::string& id) {
    std::string s;
    for (char c : id) s += (std::isalnum(static_cast<unsigned char>(c)) ? c : '_');
    return s;
  };
  os << "flowchart LR\n";
  std::map<std::string, std::vector<const NodeSpec*>> by_host;
  for (const auto& n : g.nodes) by_host[n.host].push_back(&n);
  for (const auto& [host, nodes] : by_host) {
    if (!host.empty()) os << "  subgraph " << mid(host) << "[" << host << "]\n";
    for (const auto* n : nodes)
      os << "    " << mid(n->id) << "[\"" << n->id << "<br/>(" << n->type << ")\"]\n";
    if (!host.empty()) os << "  end\n";
  }
  for (const auto& e : g.edges)
    os << "  " << mid(e.from_node) << " -- \"" << e.from_port << " → " << e.to_port << "<br/>"
       << short_type(e.type) << "\" --> " << mid(e.to_node) << "\n";
  for (const auto& c : g.clients)
    os << "  " << mid(c.client_node) << " -. \"" << c.client_port << " calls " << c.service
       << "\" .-> " << mid(c.server_node) << "\n";
  return os.str();
}

}  // namespace dfg

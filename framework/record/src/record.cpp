#include "dfg/record/record.hpp"

#include <spdlog/logger.h>

#include <algorithm>
#include <mutex>
#include <set>
#include <stdexcept>
#include <utility>

#include "dfg/node.hpp"
#include "dfg/record/cdr.hpp"

namespace dfg::record {

namespace {

struct Port {
  std::string name, type;
};

}  // namespace

// =============================================================================================
// Recording
//
// Messages are taken from Executor::tap, at the moment the executor delivers them, rather than
// by a sink node: a sink reads its inputs port by port, so messages of different outputs that
// are delivered at one instant would be written in port order, and a replay would deliver
// them in that order instead of the live run's (this reordered the controller's inputs).

struct Recording::State {
  struct Channel {
    std::string node, port, type;
    const dds::Codec* codec = nullptr;
    std::uint16_t id = 0;
  };
  std::unique_ptr<McapWriter> writer;
  std::vector<Channel> channels;
  std::vector<std::uint8_t> scratch;
  std::mutex mu;  // taps run on the publishing threads; close() against a late message
  bool attached = false;
};

Recording::Recording(const GraphSpec& g, const Catalog& catalog, const std::string& path,
                     RecordOptions opt)
    : state_(std::make_shared<State>()) {
  std::vector<State::Channel> outs;
  // `requested` says what to record (empty: everything); `missing` only tracks which of the
  // requested outputs the graph lacks, so finding them all must not widen the selection.
  const std::set<std::string> requested(opt.edges.begin(), opt.edges.end());
  std::set<std::string> missing = requested;
  for (const auto& n : g.nodes) {
    const bool local = opt.host.empty() || n.host.empty() || n.host == opt.host;
    if (!local) {
      // Another host's node: its type is not looked up (its plugin need not be here).
      for (const auto& topic : requested)
        if (topic.rfind(n.id + "/", 0) == 0 &&
            topic.find('/', n.id.size() + 1) == std::string::npos)
          throw std::runtime_error("cannot record " + topic + " on host '" + opt.host +
                                   "': node '" + n.id + "' runs on host '" + n.host +
                                   "' (record it there)");
      continue;
    }
    const NodeType* t = catalog.find(n.type);
    if (!t) continue;
    for (const auto& o : t->contract.outputs()) {
      const std::string topic = n.id + "/" + o.name;
      if (!requested.empty() && !requested.count(topic)) continue;
      missing.erase(topic);
      if (!dds::find_codec(o.type)) {
        if (!opt.edges.empty())
          throw std::runtime_error("cannot record " + topic + ": type " + o.type +
                                   " has no DDS codec");
        skipped_.push_back(topic + " (" + o.type + ")");
        continue;
      }
      outs.push_back({n.id, o.name, o.type, nullptr, 0});
    }
  }
  if (!missing.empty())
    throw std::runtime_error("cannot record " + *missing.begin() +
                             ": no such node output in the graph (give node/port)");
  if (outs.empty()) throw std::runtime_error("nothing to record: no output of a serializable type");

  state_->writer = std::make_unique<McapWriter>(path, opt.mcap);
  std::map<std::string, std::string> meta{
      {"clock", opt.clock}, {"graph", g.file}, {"graph_name", g.name}};
  if (!opt.host.empty()) meta["host"] = opt.host;
  state_->writer->add_metadata("dfg", meta);
  std::map<std::string, std::uint16_t> schema_ids;
  for (auto& ch : outs) {
    ch.codec = dds::find_codec(ch.type);
    const std::string wire = ch.codec->descriptor()->m_typename;
    auto it = schema_ids.find(wire);
    if (it == schema_ids.end())
      it = schema_ids
               .emplace(wire, state_->writer->add_schema(wire, "omgidl", idl_schema(*ch.codec)))
               .first;
    const std::string topic = ch.node + "/" + ch.port;
    ch.id = state_->writer->add_channel(it->second, topic, "cdr", {{"dfg_type", ch.type}});
    topics_.push_back(topic);
  }
  state_->channels = std::move(outs);
}

void Recording::attach(Executor& ex) {
  if (state_->attached) throw std::logic_error("Recording::attach() twice");
  state_->attached = true;
  for (std::size_t k = 0; k < state_->channels.size(); ++k) {
    const auto& ch = state_->channels[k];
    std::weak_ptr<State> weak = state_;
    ex.tap(ch.node, ch.port, [weak, k, &ex](const MessagePtr& m) {
      auto s = weak.lock();
      if (!s || !m) return;
      std::lock_guard<std::mutex> lock(s->mu);
      if (!s->writer || s->writer->closed()) return;
      const auto& c = s->channels[k];
      s->scratch.clear();
      to_cdr(*c.codec, *m, s->scratch);
      // The clock is read under the lock so that log times never go backwards in the file.
      s->writer->write(c.id, static_cast<std::uint32_t>(m->seq),
                       static_cast<std::uint64_t>(ex.now()), static_cast<std::uint64_t>(m->stamp),
                       s->scratch.data(), s->scratch.size());
    });
  }
}

Recording::~Recording() {
  try {
    close();
  } catch (...) {
  }
}

void Recording::close(Nanos end_time) {
  std::lock_guard<std::mutex> lock(state_->mu);
  if (!state_->writer || state_->writer->closed()) return;
  if (end_time > 0)
    state_->writer->add_metadata("dfg.end", {{"end_time", std::to_string(end_time)}});
  state_->writer->close();
}

std::uint64_t Recording::messages() const {
  return state_->writer ? state_->writer->messages() : 0;
}
std::uint64_t Recording::bytes() const {
  return state_->writer ? state_->writer->bytes_written() : 0;
}

// =============================================================================================
// Replay

struct Replay::State {
  std::unique_ptr<McapReader> reader;
  ReplayOptions opt;
  ReplayProgress progress;
  std::int64_t first = 0;  // first log time of the file
  std::int64_t base = 0;   // deterministic: subtracted from log times
  std::int64_t span = 0;
  std::int64_t end = 0;  // the recorded run's end (log-time clock), 0 when not recorded
  std::mutex mu;
  bool started = false;
  Nanos wall_start = 0;
  struct Slot {
    std::string node;
    std::vector<Port> ports;
    std::map<std::uint16_t, std::size_t> by_channel;  // channel -> port index
    std::vector<const dds::Codec*> codecs;
  };
  std::vector<Slot> slots;
};

namespace {

// A replaced node: one type per replaced node id (Catalog::add_in_process), whose contract has
// the recording's channels of that node as outputs and whose maker hands the node its slot.
class ReplayNode final : public Node {
 public:
  /// Its ports' types are known only at run time: each output has the recorded channel's type
  /// (published with Context::publish_untyped).
  static Contract contract(const Replay::State::Slot& slot) {
    Contract c;
    c.doc("Publishes recorded messages from an MCAP file (added by `dfg replay`)");
    c.source();
    for (const auto& p : slot.ports) c.output_untyped(p.name, p.type);
    return c;
  }
  ReplayNode(std::shared_ptr<Replay::State> s, std::size_t slot)
      : s_(std::move(s)), slot_(s_->slots.at(slot)) {}

  void start(Context& ctx) override {
    {
      std::lock_guard<std::mutex> lock(s_->mu);
      if (!s_->started) {
        s_->started = true;
        s_->wall_start = ctx.now();
      }
    }
    cursor_ = std::make_unique<McapCursor>(*s_->reader);
    advance(ctx);
  }

  void process(Context& ctx) override {
    while (have_) {
      if (when(msg_) > ctx.now()) break;
      emit(ctx);
      advance(ctx);
    }
    if (ending_ && ctx.now() >= end_at_) ctx.finish();
  }

 private:
  Nanos when(const McapMessage& m) const { return when(static_cast<std::int64_t>(m.log_time)); }
  Nanos when(std::int64_t log_time) const {
    const std::int64_t t = log_time + offset_;
    if (s_->opt.speed <= 0) return t - s_->base;
    return s_->wall_start + static_cast<Nanos>(static_cast<double>(t - s_->first) / s_->opt.speed);
  }

  void emit(Context& ctx) {
    const std::size_t k = slot_.by_channel.at(msg_.channel);
    try {
      MessagePtr m = from_cdr(*slot_.codecs[k], msg_.data, msg_.size);
      ctx.publish_untyped(slot_.ports[k].name, slot_.ports[k].type, std::move(m));
    } catch (const dds::DecodeError& e) {
      ctx.count("dropped_" + e.reason());
      ctx.log().warn("recorded message {} on {}/{} dropped: {}", msg_.sequence, slot_.node,
                     slot_.ports[k].name, e.what());
    }
    s_->progress.published.fetch_add(1, std::memory_order_relaxed);
    s_->progress.time.store(static_cast<std::int64_t>(msg_.log_time) - s_->first,
                            std::memory_order_relaxed);
  }

  // Moves to the next message of this node's channels and arms the timer for it.
  void advance(Context& ctx) {
    have_ = false;
    for (int pass = 0; pass < 2 && !have_; ++pass) {
      try {
        while (cursor_->next(msg_)) {
          if (slot_.by_channel.count(msg_.channel)) {
            have_ = true;
            break;
          }
        }
      } catch (const McapError& e) {
        ctx.count("dropped_corrupt_chunk");
        ctx.log().error("replay stops: {}", e.what());
        have_ = false;
        break;
      }
      if (!have_ && s_->opt.loop && pass == 0) {
        cursor_ = std::make_unique<McapCursor>(*s_->reader);
        const std::int64_t total =
            static_cast<std::int64_t>(std::max<std::uint64_t>(s_->progress.total, 2));
        offset_ += s_->span + std::max<std::int64_t>(s_->span / (total - 1), 1'000'000);
        continue;
      }
    }
    if (have_) {
      ctx.at("next", when(msg_));
    } else if (s_->end > 0 && !s_->opt.loop && when(s_->end) > ctx.now()) {
      // The recorded run went on after its last message (until its sources ended): so does
      // this one, so that the other nodes' timers fire up to the same instant.
      ending_ = true;
      end_at_ = when(s_->end);
      ctx.at("end", end_at_);
    } else {
      ctx.finish();
    }
  }

  std::shared_ptr<Replay::State> s_;
  const Replay::State::Slot& slot_;
  std::unique_ptr<McapCursor> cursor_;
  McapMessage msg_;
  bool have_ = false;
  bool ending_ = false;
  Nanos end_at_ = 0;
  std::int64_t offset_ = 0;
};

}  // namespace

Replay::Replay(const std::string& path, GraphSpec& g, Catalog& catalog, ReplayOptions opt)
    : state_(std::make_shared<State>()) {
  auto& S = *state_;
  S.reader = std::make_unique<McapReader>(path);
  S.opt = opt;
  if (opt.replace.empty())
    throw std::runtime_error("replay: name the nodes to replace (--replace node,...)");

  const McapStatistics stats = S.reader->statistics();
  S.first = static_cast<std::int64_t>(stats.message_start_time);
  S.span = static_cast<std::int64_t>(stats.message_end_time - stats.message_start_time);
  auto meta = S.reader->metadata().find("dfg");
  if (meta != S.reader->metadata().end() && meta->second.count("profile") &&
      meta->second.at("profile") == "view")
    throw std::runtime_error(
        "replay: " + path +
        " is a view recording (--profile view: ROS 2 types for Foxglove and Lichtblick, images "
        "as JPEG); dfg replay needs a recording of the dfg types (--record without --profile)");
  const bool recorded_deterministic = meta != S.reader->metadata().end() &&
                                      meta->second.count("clock") &&
                                      meta->second.at("clock") == "deterministic";
  S.base = recorded_deterministic ? 0 : S.first;
  auto end = S.reader->metadata().find("dfg.end");
  if (end != S.reader->metadata().end() && end->second.count("end_time")) {
    try {
      S.end = std::stoll(end->second.at("end_time"));
    } catch (const std::exception&) {
      throw McapError("replay: " + path + ": metadata dfg.end has a bad end_time '" +
                      end->second.at("end_time") + "'");
    }
  }

  std::set<std::string> replaced(opt.replace.begin(), opt.replace.end());
  for (const auto& id : opt.replace) {
    if (!g.find(id))
      throw std::runtime_error("replay: the graph has no node '" + id + "' to replace");
    State::Slot slot;
    slot.node = id;
    for (const auto& [cid, ch] : S.reader->channels()) {
      if (ch.topic.rfind(id + "/", 0) != 0) continue;
      auto t = ch.metadata.find("dfg_type");
      const dds::Codec* codec = t == ch.metadata.end() ? nullptr : dds::find_codec(t->second);
      if (!codec) {
        const McapSchema* sc = S.reader->schemas().count(ch.schema_id)
                                   ? &S.reader->schemas().at(ch.schema_id)
                                   : nullptr;
        codec = sc ? dds::find_codec_by_wire_type(sc->name) : nullptr;
      }
      if (!codec)
        throw std::runtime_error("replay: channel " + ch.topic + " has a type without codec");
      if (ch.message_encoding != "cdr")
        throw std::runtime_error("replay: channel " + ch.topic + " is encoded as '" +
                                 ch.message_encoding + "', not cdr");
      slot.by_channel[cid] = slot.ports.size();
      slot.ports.push_back({ch.topic.substr(id.size() + 1), std::string(codec->type_name())});
      slot.codecs.push_back(codec);
      S.progress.total +=
          stats.channel_message_counts.count(cid) ? stats.channel_message_counts.at(cid) : 0;
    }
    for (const auto& e : g.edges) {
      if (e.from_node != id || replaced.count(e.to_node)) continue;
      auto it = std::find_if(slot.ports.begin(), slot.ports.end(),
                             [&](const Port& p) { return p.name == e.from_port; });
      if (it == slot.ports.end())
        throw std::runtime_error("replay: " + e.to_node + "/" + e.to_port + " reads " + id + "/" +
                                 e.from_port + ", which is not recorded in " + path);
      if (it->type != e.type)
        throw std::runtime_error("replay: " + id + "/" + e.from_port + " was recorded as " +
                                 it->type + ", the graph wants " + e.type);
    }
    for (const auto& c : g.clients)
      if (c.server_node == id && !replaced.count(c.client_node))
        throw std::runtime_error("replay: '" + id + "' serves " + c.service + " to " +
                                 c.client_node + "; a node that serves others cannot be replaced");
    S.slots.push_back(std::move(slot));
  }
  S.progress.span = S.span;
  // rewire: replaced nodes lose their inputs and clients; their outputs come from the file
  g.edges.erase(std::remove_if(g.edges.begin(), g.edges.end(),
                               [&](const EdgeSpec& e) { return replaced.count(e.to_node) > 0; }),
                g.edges.end());
  g.clients.erase(
      std::remove_if(g.clients.begin(), g.clients.end(),
                     [&](const ClientBinding& c) { return replaced.count(c.client_node) > 0; }),
      g.clients.end());
  for (std::size_t k = 0; k < S.slots.size(); ++k) {
    const std::string type = "dfg.replay." + S.slots[k].node;
    std::weak_ptr<State> weak = state_;  // the catalog does not keep the replay alive
    if (!catalog.add_in_process(
            type, ReplayNode::contract(S.slots[k]),
            [weak, k](const Params&, const NodeEnv&) -> std::unique_ptr<Node> {
              auto s = weak.lock();
              if (!s) throw std::runtime_error("the replay of this node has been destroyed");
              return std::make_unique<ReplayNode>(std::move(s), k);
            },
            "dfg_record"))
      throw std::runtime_error("replay: cannot register node type '" + type +
                               "': " + catalog.failures().back().reason);
    for (auto& n : g.nodes)
      if (n.id == S.slots[k].node) {
        n.type = type;
        n.params = Params{};
        n.latency = LatencyModel{};
      }
  }
}

Replay::~Replay() = default;

ClockKind Replay::clock() const {
  return state_->opt.speed > 0 ? ClockKind::kWall : ClockKind::kDeterministic;
}
const ReplayProgress& Replay::progress() const { return state_->progress; }
const McapReader& Replay::reader() const { return *state_->reader; }

}  // namespace dfg::record

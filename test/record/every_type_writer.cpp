// Writes an MCAP file with three samples of every message type (test/dds/messages.hpp: empty
// sequences, small ones, and again small), each through its native codec and, where it has
// one, its ROS 2 codec, as `dfg record` writes them; and a JSON file naming each topic's schema
// and each message's stamp and sequence number. python_idl_test.py reads the file by the IDL
// alone and checks that every byte is accounted for.
//   record_every_type_writer OUT.mcap OUT.json
#include <cstdio>
#include <functional>
#include <map>
#include <set>
#include <string>

#include "../dds/messages.hpp"
#include "dfg/dds/codec.hpp"
#include "dfg/record/cdr.hpp"
#include "dfg/record/mcap.hpp"

using namespace dfg;

namespace {
using Write =
    std::function<void(const std::string&, const dds::Codec&, const std::vector<MessagePtr>&)>;

// for_each_type's visitor: three samples of type T through its codecs.
struct EachType {
  const Write* write;
  std::set<std::string>* covered;
  int* failures;
  template <class T, class Make>
  void operator()(const char* name, Make make) const {
    std::vector<MessagePtr> ms;
    for (std::uint64_t i = 0; i < 3; ++i) ms.push_back(std::make_shared<T>(make(i + 3, false)));
    const dds::Codec* c = dds::find_codec(T::kTypeName);
    if (!c) {
      std::fprintf(stderr, "no codec for %s\n", std::string(T::kTypeName).c_str());
      ++*failures;
      return;
    }
    covered->insert(std::string(T::kTypeName));
    (*write)(name, *c, ms);
    if (const dds::Codec* r = dds::find_ros2_codec(T::kTypeName))
      (*write)(std::string(name) + "/ros2", *r, ms);
  }
};
}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s OUT.mcap OUT.json\n", argv[0]);
    return 2;
  }
  record::McapWriterOptions o;
  o.compression = "zstd";
  record::McapWriter w(argv[1], o);
  std::map<std::string, std::uint16_t> schemas;
  std::set<std::string> covered;
  std::string json = "{\n";
  std::vector<std::uint8_t> buf;
  std::int64_t log_time = 0;
  int failures = 0;
  const Write write = [&](const std::string& topic, const dds::Codec& c,
                          const std::vector<MessagePtr>& ms) {
    const std::string wire = c.descriptor()->m_typename;
    if (!schemas.count(wire)) {
      const std::string idl = record::idl_schema(c);
      if (idl.empty()) {
        std::fprintf(stderr, "no IDL in schemas/ defines %s\n", wire.c_str());
        ++failures;
      }
      schemas[wire] = w.add_schema(wire, "omgidl", idl);
    }
    const auto ch =
        w.add_channel(schemas[wire], topic, "cdr", {{"dfg_type", std::string(c.type_name())}});
    json += std::string(json.size() > 2 ? ",\n" : "") + "\"" + topic + "\": {\"schema\": \"" +
            wire + "\", \"messages\": [";
    for (std::size_t k = 0; k < ms.size(); ++k) {
      buf.clear();
      record::to_cdr(c, *ms[k], buf);
      w.write(ch, static_cast<std::uint32_t>(ms[k]->seq), static_cast<std::uint64_t>(++log_time),
              static_cast<std::uint64_t>(ms[k]->stamp), buf.data(), buf.size());
      json += std::string(k ? ", " : "") + "{\"stamp\": " + std::to_string(ms[k]->stamp) +
              ", \"seq\": " + std::to_string(ms[k]->seq) + "}";
    }
    json += "]}";
  };
  testmsg::for_each_type(EachType{&write, &covered, &failures});
  // every codec has a sample: a type added to the wire without one fails here
  for (const dds::Codec* c : dds::all_codecs())
    if (!covered.count(std::string(c->type_name()))) {
      std::fprintf(stderr, "messages.hpp has no sample of %s\n",
                   std::string(c->type_name()).c_str());
      ++failures;
    }
  json += "\n}\n";
  w.close();
  std::FILE* f = std::fopen(argv[2], "w");
  if (!f) return 1;
  std::fputs(json.c_str(), f);
  std::fclose(f);
  return failures ? 1 : 0;
}

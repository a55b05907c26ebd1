// Writes the seed corpus of fuzz_dds_decode: for every codec (dds::all_codecs(), native and
// ROS 2), one empty and one small sample of its type (test/dds/messages.hpp), CDR-encoded by
// record::to_cdr behind the codec's selector byte. Usage: fuzz_dds_seeds <folder>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>

#include "dfg/dds/codec.hpp"
#include "dfg/record/cdr.hpp"
#include "messages.hpp"

namespace {

struct Collect {
  std::map<std::string, std::vector<dfg::MessagePtr>>* out;
  template <class T, class Make>
  void operator()(const char*, Make make) {
    for (std::uint64_t i : {3u, 4u})  // empty, small sequences (messages.hpp)
      (*out)[std::string(T::kTypeName)].push_back(std::make_shared<T>(make(i, false)));
  }
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <folder>\n", argv[0]);
    return 2;
  }
  std::map<std::string, std::vector<dfg::MessagePtr>> samples;
  dfg::testmsg::for_each_type(Collect{&samples});
  const auto codecs = dfg::dds::all_codecs();
  int written = 0;
  for (std::size_t k = 0; k < codecs.size(); ++k) {
    const dfg::dds::Codec& c = *codecs[k];
    auto it = samples.find(std::string(c.type_name()));
    if (it == samples.end()) {
      std::fprintf(stderr, "no sample message for %s\n", std::string(c.type_name()).c_str());
      return 1;
    }
    for (std::size_t i = 0; i < it->second.size(); ++i) {
      std::vector<std::uint8_t> bytes{static_cast<std::uint8_t>(k)};
      dfg::record::to_cdr(c, *it->second[i], bytes);
      std::string name = std::string(c.descriptor()->m_typename);
      for (char& ch : name)
        if (ch == ':') ch = '_';
      const std::string path = std::string(argv[1]) + "/" + name + "_" + std::to_string(i) + ".cdr";
      std::ofstream(path, std::ios::binary)
          .write(reinterpret_cast<const char*>(bytes.data()),
                 static_cast<std::streamsize>(bytes.size()));
      ++written;
    }
  }
  std::printf("%d seeds for %zu codecs\n", written, codecs.size());
  return 0;
}

// MCAP writer/reader and CDR: round trips, a truncated file read up to its last complete
// chunk, corrupt files that give a clear error (never a crash).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "dfg/record/cdr.hpp"
#include "dfg/record/mcap.hpp"
#include "dfg_msg/image.hpp"
#include "dfg_msg/scalar.hpp"

using namespace dfg;
using namespace dfg::record;

namespace {

std::string tmp(const std::string& name) {
  return ::testing::TempDir() + "dfg_record_" + std::to_string(::getpid()) + "_" + name;
}

std::vector<std::uint8_t> slurp(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}
void spit(const std::string& p, const std::vector<std::uint8_t>& b) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

// n Scalar messages (value = i) on channel "a", every third also on "b"; small chunks.
std::string write_scalars(const std::string& name, int n, const std::string& compression,
                          bool finish = true) {
  const std::string path = tmp(name);
  McapWriterOptions o;
  o.compression = compression;
  o.chunk_size = 2000;
  auto w = std::make_unique<McapWriter>(path, o);
  const dds::Codec* c = dds::find_codec("dfg.msg.Scalar");
  auto sid = w->add_schema("dfg::msg::Scalar", "omgidl", idl_schema(*c));
  auto a = w->add_channel(sid, "src/a", "cdr", {{"dfg_type", "dfg.msg.Scalar"}});
  auto b = w->add_channel(sid, "src/b", "cdr");
  std::vector<std::uint8_t> buf;
  for (int i = 0; i < n; ++i) {
    msg::Scalar s;
    s.stamp = 1000 + i;
    s.seq = static_cast<std::uint64_t>(i + 1);
    s.value = i;
    buf.clear();
    to_cdr(*c, s, buf);
    w->write(a, static_cast<std::uint32_t>(i + 1), 10'000'000ULL * i, s.stamp, buf.data(),
             buf.size());
    if (i % 3 == 0)
      w->write(b, static_cast<std::uint32_t>(i + 1), 10'000'000ULL * i, s.stamp, buf.data(),
               buf.size());
  }
  if (finish) {
    w->close();
  } else {
    // leave the file as a killed writer would: no data end, summary or footer. (The
    // destructor would finish it; release the writer without running it is not possible, so
    // copy the bytes written so far.)
    const auto bytes = slurp(path);
    w.reset();
    spit(path, bytes);
  }
  return path;
}

std::vector<double> values(const McapReader& r, std::uint16_t channel) {
  const dds::Codec* c = dds::find_codec("dfg.msg.Scalar");
  std::vector<double> out;
  McapCursor cur = r.messages();
  McapMessage m;
  while (cur.next(m))
    if (m.channel == channel)
      out.push_back(static_cast<const msg::Scalar&>(*from_cdr(*c, m.data, m.size)).value);
  return out;
}

}  // namespace

TEST(Mcap, RoundTripWithSummary) {
  for (std::string comp : {"zstd", ""}) {
    const std::string p = write_scalars("rt" + comp, 300, comp);
    McapReader r(p);
    EXPECT_FALSE(r.truncated());
    ASSERT_EQ(r.channels().size(), 2u);
    ASSERT_NE(r.find_channel("src/a"), nullptr);
    EXPECT_EQ(r.find_channel("src/a")->metadata.at("dfg_type"), "dfg.msg.Scalar");
    EXPECT_EQ(r.schemas().at(1).name, "dfg::msg::Scalar");
    EXPECT_NE(r.schemas().at(1).data.find("struct Scalar"), std::string::npos);
    EXPECT_NE(r.schemas().at(1).data.find("struct Header"),
              std::string::npos);  // the include resolved
    EXPECT_EQ(r.schemas().at(1).data.find("#include"), std::string::npos);
    McapStatistics s = r.statistics();
    EXPECT_EQ(s.message_count, 400u);
    EXPECT_EQ(s.channel_message_counts.at(0), 300u);
    EXPECT_EQ(s.channel_message_counts.at(1), 100u);
    EXPECT_EQ(s.message_end_time - s.message_start_time, 2'990'000'000ULL);
    EXPECT_GT(s.chunk_count, 5u);
    EXPECT_EQ(r.chunk_index_count(), s.chunk_count);
    auto v = values(r, 0);
    ASSERT_EQ(v.size(), 300u);
    for (int i = 0; i < 300; ++i) EXPECT_EQ(v[static_cast<std::size_t>(i)], i);
    std::remove(p.c_str());
  }
}

TEST(Mcap, CdrHasTheEncapsulationHeaderAndCyclonesLayout) {
  const dds::Codec* c = dds::find_codec("dfg.msg.Scalar");
  msg::Scalar s;
  s.stamp = 0x0102030405060708LL;
  s.seq = 9;
  s.value = 1.5;
  std::vector<std::uint8_t> b;
  to_cdr(*c, s, b);
  // 00 01 00 00 | int64 stamp | uint64 seq | double value (XCDR1 little endian, 8-aligned)
  ASSERT_EQ(b.size(), 4u + 24u);
  EXPECT_EQ(b[0], 0);
  EXPECT_EQ(b[1], 1);
  EXPECT_EQ(b[4], 0x08);
  EXPECT_EQ(b[11], 0x01);
  EXPECT_EQ(b[12], 9);
  double v;
  std::memcpy(&v, b.data() + 20, 8);
  EXPECT_EQ(v, 1.5);
  // big-endian input decodes too
  std::vector<std::uint8_t> be = {0, 0, 0, 0};
  for (int k = 0; k < 3; ++k)
    for (int i = 7; i >= 0; --i) be.push_back(b[4 + 8 * k + i]);
  auto m = from_cdr(*c, be.data(), be.size());
  EXPECT_EQ(static_cast<const msg::Scalar&>(*m).value, 1.5);
  EXPECT_EQ(m->stamp, s.stamp);
}

TEST(Mcap, MalformedCdrIsADecodeError) {
  const dds::Codec* c = dds::find_codec("dfg.msg.Image");
  msg::Image im;
  im.width = 4;
  im.height = 2;
  im.step = 4;
  im.data.assign(8, 7);
  std::vector<std::uint8_t> b;
  to_cdr(*c, im, b);
  EXPECT_NO_THROW(from_cdr(*c, b.data(), b.size()));
  // cut short: the data sequence runs past the end
  EXPECT_THROW(from_cdr(*c, b.data(), b.size() - 12), dds::DecodeError);
  // a huge sequence length
  std::vector<std::uint8_t> bad = b;
  for (std::size_t i = 4; i + 4 <= bad.size(); ++i)
    if (bad[i] == 8 && bad[i + 1] == 0 && bad[i + 2] == 0 && bad[i + 3] == 0 &&
        i + 12 <= bad.size() && bad[i + 4] == 7) {
      bad[i + 3] = 0x7f;
      break;
    }
  EXPECT_THROW(from_cdr(*c, bad.data(), bad.size()), dds::DecodeError);
  EXPECT_THROW(from_cdr(*c, b.data(), 3), dds::DecodeError);
  std::vector<std::uint8_t> xcdr2 = b;
  xcdr2[1] = 0x07;
  EXPECT_THROW(from_cdr(*c, xcdr2.data(), xcdr2.size()), dds::DecodeError);
}

// Found by fuzz/dds_decode_fuzzer.cpp (input fuzz/corpus/dds_decode/crash-empty-body): a
// message of only the 4-byte header handed Cyclone's normalizer a null buffer (undefined
// behaviour). Every codec must call it malformed.
TEST(Mcap, FuzzCdrWithNothingAfterTheHeaderIsMalformed) {
  const std::uint8_t header_only[4] = {0x00, 0x01, 0x2d, 0x00};
  for (const dds::Codec* c : dds::all_codecs()) {
    try {
      from_cdr(*c, header_only, sizeof header_only);
      ADD_FAILURE() << c->type_name() << ": a header without a body decoded";
    } catch (const dds::DecodeError& e) {
      EXPECT_EQ(e.reason(), "malformed") << c->type_name();
    }
  }
}

TEST(Mcap, TruncatedFileReadsUpToTheLastCompleteChunk) {
  const std::string full = write_scalars("full", 300, "zstd");
  const auto bytes = slurp(full);
  McapReader whole(full);
  const std::size_t all = values(whole, 0).size();
  // chop the file at many points: never a crash, always a prefix of the messages
  std::size_t last = 0;
  int truncated_seen = 0;
  for (std::size_t cut = 40; cut < bytes.size(); cut += 97) {
    const std::string p = tmp("cut");
    spit(p, std::vector<std::uint8_t>(bytes.begin(), bytes.begin() + static_cast<long>(cut)));
    try {
      McapReader r(p);
      EXPECT_TRUE(r.truncated()) << cut;
      ++truncated_seen;
      auto v = values(r, 0);
      EXPECT_LE(v.size(), all);
      for (std::size_t i = 0; i < v.size(); ++i)
        ASSERT_EQ(v[i], static_cast<double>(i)) << "cut at " << cut;
      EXPECT_GE(v.size() + 40, last) << "a longer prefix gives (nearly) as many messages";
      last = std::max(last, v.size());
    } catch (const McapError& e) {
      ADD_FAILURE() << "cut at " << cut << ": " << e.what();
    }
    std::remove(p.c_str());
  }
  EXPECT_GT(truncated_seen, 10);
  EXPECT_GT(last, all / 2);

  // as a killed writer leaves it: every complete chunk is there
  const std::string killed = write_scalars("killed", 300, "zstd", false);
  McapReader r(killed);
  EXPECT_TRUE(r.truncated());
  EXPECT_NE(r.truncation().find("no footer"), std::string::npos);
  auto v = values(r, 0);
  EXPECT_GT(v.size(), 250u);
  EXPECT_LT(v.size(), 300u);  // the open chunk was lost
  EXPECT_EQ(r.statistics().channel_message_counts.at(0), v.size());
  std::remove(full.c_str());
  std::remove(killed.c_str());
}

TEST(Mcap, CorruptFilesGiveAClearError) {
  const std::string full = write_scalars("corrupt", 200, "");
  const auto bytes = slurp(full);
  const std::string p = tmp("bad");
  spit(p, {'h', 'e', 'l', 'l', 'o'});
  try {
    McapReader r(p);
    ADD_FAILURE() << "no error";
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find("not an MCAP file"), std::string::npos) << e.what();
  }
  EXPECT_THROW(McapReader("/nonexistent/x.mcap"), McapError);

  // a flipped byte inside a chunk's records: the chunk CRC catches it
  auto b = bytes;
  b[bytes.size() / 3] ^= 0x5a;
  spit(p, b);
  bool caught = false;
  try {
    McapReader r(p);
    McapCursor c = r.messages();
    McapMessage m;
    while (c.next(m)) {
    }
  } catch (const McapError& e) {
    caught = true;
    EXPECT_TRUE(std::string(e.what()).find("corrupt") != std::string::npos) << e.what();
  }
  EXPECT_TRUE(caught);

  // random damage anywhere: an error or a readable file, never a crash
  std::mt19937 rng(7);
  for (int k = 0; k < 300; ++k) {
    auto d = bytes;
    for (int j = 0; j < 4; ++j) d[rng() % d.size()] = static_cast<std::uint8_t>(rng());
    spit(p, d);
    try {
      McapReader r(p);
      McapCursor c = r.messages();
      McapMessage m;
      const dds::Codec* codec = dds::find_codec("dfg.msg.Scalar");
      while (c.next(m)) {
        try {
          from_cdr(*codec, m.data, m.size);
        } catch (const dds::DecodeError&) {
        }
      }
      (void)r.statistics();
    } catch (const McapError&) {
    }
  }
  std::remove(p.c_str());
  std::remove(full.c_str());
}

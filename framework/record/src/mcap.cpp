#include "dfg/record/mcap.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zstd.h>

#include <array>
#include <cerrno>
#include <cstring>

namespace dfg::record {

namespace {

constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// Slicing-by-8 tables (8 bytes per step; the byte-wise loop cost 2 % of a core on camera data).
std::array<std::array<std::uint32_t, 256>, 8> make_crc_tables() {
  std::array<std::array<std::uint32_t, 256>, 8> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[0][i] = c;
  }
  for (std::uint32_t i = 0; i < 256; ++i)
    for (int k = 1; k < 8; ++k) t[k][i] = (t[k - 1][i] >> 8) ^ t[0][t[k - 1][i] & 0xFF];
  return t;
}

// ---- little-endian encoding ----
struct Buf {
  std::vector<std::uint8_t> b;
  void u8(std::uint8_t v) { b.push_back(v); }
  void u16(std::uint16_t v) { raw(&v, 2); }
  void u32(std::uint32_t v) { raw(&v, 4); }
  void u64(std::uint64_t v) { raw(&v, 8); }
  void raw(const void* p, std::size_t n) {
    auto* c = static_cast<const std::uint8_t*>(p);
    b.insert(b.end(), c, c + n);
  }
  void str(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size()));
    raw(s.data(), s.size());
  }
  void map(const std::map<std::string, std::string>& m) {
    Buf inner;
    for (const auto& [k, v] : m) {
      inner.str(k);
      inner.str(v);
    }
    u32(static_cast<std::uint32_t>(inner.b.size()));
    raw(inner.b.data(), inner.b.size());
  }
  // opens a record; returns the position of its length field
  std::size_t open(std::uint8_t op) {
    u8(op);
    std::size_t at = b.size();
    u64(0);
    return at;
  }
  void close(std::size_t at) {
    std::uint64_t len = b.size() - at - 8;
    std::memcpy(b.data() + at, &len, 8);
  }
};

// ---- checked little-endian decoding ----
struct In {
  const std::uint8_t* p;
  std::uint64_t n;
  std::uint64_t i = 0;
  const char* what;
  void need(std::uint64_t k) const {
    if (k > n - i)
      throw McapError(std::string("corrupt ") + what + " record: field runs past its end");
  }
  template <class T>
  T get() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, p + i, sizeof(T));
    i += sizeof(T);
    return v;
  }
  std::string str() {
    auto len = get<std::uint32_t>();
    need(len);
    std::string s(reinterpret_cast<const char*>(p + i), len);
    i += len;
    return s;
  }
  std::map<std::string, std::string> map() {
    auto len = get<std::uint32_t>();
    need(len);
    In sub{p + i, len, 0, what};
    std::map<std::string, std::string> m;
    while (sub.i < sub.n) {
      std::string k = sub.str();
      m[k] = sub.str();
    }
    i += len;
    return m;
  }
};

McapSchema parse_schema(const std::uint8_t* p, std::uint64_t n) {
  In in{p, n, 0, "schema"};
  McapSchema s;
  s.id = in.get<std::uint16_t>();
  s.name = in.str();
  s.encoding = in.str();
  s.data = in.str();  // uint32-prefixed bytes
  return s;
}

McapChannel parse_channel(const std::uint8_t* p, std::uint64_t n) {
  In in{p, n, 0, "channel"};
  McapChannel c;
  c.id = in.get<std::uint16_t>();
  c.schema_id = in.get<std::uint16_t>();
  c.topic = in.str();
  c.message_encoding = in.str();
  c.metadata = in.map();
  return c;
}

std::string hex_offset(std::uint64_t off) { return "offset " + std::to_string(off); }

}  // namespace

std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc) {
  static const auto t = make_crc_tables();
  auto* p = static_cast<const std::uint8_t*>(data);
  std::uint32_t c = crc ^ 0xFFFFFFFFu;
  static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__,
                "the slicing-by-8 CRC reads little-endian words");
  while (size >= 8) {
    std::uint32_t lo, hi;
    std::memcpy(&lo, p, 4);
    std::memcpy(&hi, p + 4, 4);
    lo ^= c;
    c = t[7][lo & 0xFF] ^ t[6][(lo >> 8) & 0xFF] ^ t[5][(lo >> 16) & 0xFF] ^ t[4][lo >> 24] ^
        t[3][hi & 0xFF] ^ t[2][(hi >> 8) & 0xFF] ^ t[1][(hi >> 16) & 0xFF] ^ t[0][hi >> 24];
    p += 8;
    size -= 8;
  }
  while (size--) c = t[0][(c ^ *p++) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

// =============================================================================================
// Writer

struct McapWriter::Impl {
  int fd = -1;
  std::string path;
  McapWriterOptions opt;
  std::uint64_t offset = 0;
  std::uint32_t data_crc = 0;
  bool closed = false;
  ZSTD_CCtx* zctx = nullptr;

  std::vector<McapSchema> schemas;
  std::vector<McapChannel> channels;
  std::vector<std::vector<std::uint8_t>> chunk_indexes;  // encoded records
  std::vector<std::pair<std::string, std::uint64_t>> metadata_index_pending;
  Buf metadata_index;

  // statistics
  std::uint64_t messages = 0;
  std::uint32_t chunks = 0, metadata_count = 0;
  std::uint64_t t_start = UINT64_MAX, t_end = 0;
  std::map<std::uint16_t, std::uint64_t> counts;

  // open chunk
  Buf records;
  std::uint64_t c_start = UINT64_MAX, c_end = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> index;
  std::vector<std::uint8_t> compressed;

  void put(const void* p, std::size_t n, bool data_section = true) {
    auto* c = static_cast<const std::uint8_t*>(p);
    std::size_t done = 0;
    while (done < n) {
      ssize_t w = ::write(fd, c + done, n - done);
      if (w < 0) {
        if (errno == EINTR) continue;
        throw McapError("cannot write '" + path + "': " + std::strerror(errno));
      }
      done += static_cast<std::size_t>(w);
    }
    if (data_section) data_crc = crc32(p, n, data_crc);
    offset += n;
  }
  void put(const Buf& b, bool data_section = true) { put(b.b.data(), b.b.size(), data_section); }

  void flush_chunk() {
    if (records.b.empty()) return;
    const std::uint8_t* payload = records.b.data();
    std::size_t payload_size = records.b.size();
    std::string compression;
    if (opt.compression == "zstd") {
      compressed.resize(ZSTD_compressBound(records.b.size()));
      std::size_t z = ZSTD_compressCCtx(zctx, compressed.data(), compressed.size(),
                                        records.b.data(), records.b.size(), opt.zstd_level);
      if (ZSTD_isError(z)) throw McapError(std::string("zstd: ") + ZSTD_getErrorName(z));
      payload = compressed.data();
      payload_size = z;
      compression = "zstd";
    }
    Buf h;
    std::size_t at = h.open(kChunk);
    h.u64(c_start);
    h.u64(c_end);
    h.u64(records.b.size());
    h.u32(crc32(records.b.data(), records.b.size()));
    h.str(compression);
    h.u64(payload_size);
    std::uint64_t len = h.b.size() - at - 8 + payload_size;
    std::memcpy(h.b.data() + at, &len, 8);
    const std::uint64_t chunk_start = offset;
    put(h);
    put(payload, payload_size);
    const std::uint64_t chunk_length = offset - chunk_start;

    // message indexes, one per channel present in the chunk
    std::map<std::uint16_t, std::uint64_t> index_offsets;
    const std::uint64_t index_start = offset;
    for (const auto& [ch, entries] : index) {
      Buf m;
      std::size_t mat = m.open(kMessageIndex);
      m.u16(ch);
      m.u32(static_cast<std::uint32_t>(entries.size() * 16));
      for (const auto& [t, o] : entries) {
        m.u64(t);
        m.u64(o);
      }
      m.close(mat);
      index_offsets[ch] = offset;
      put(m);
    }
    Buf ci;
    std::size_t cat = ci.open(kChunkIndex);
    ci.u64(c_start);
    ci.u64(c_end);
    ci.u64(chunk_start);
    ci.u64(chunk_length);
    ci.u32(static_cast<std::uint32_t>(index_offsets.size() * 10));
    for (const auto& [ch, o] : index_offsets) {
      ci.u16(ch);
      ci.u64(o);
    }
    ci.u64(offset - index_start);
    ci.str(compression);
    ci.u64(payload_size);
    ci.u64(records.b.size());
    ci.close(cat);
    chunk_indexes.push_back(std::move(ci.b));
    ++chunks;
    records.b.clear();
    index.clear();
    c_start = UINT64_MAX;
    c_end = 0;
  }
};

McapWriter::McapWriter(const std::string& path, McapWriterOptions options)
    : impl_(std::make_unique<Impl>()) {
  if (options.compression != "" && options.compression != "zstd")
    throw McapError("unknown MCAP compression '" + options.compression + "' (zstd or none)");
  impl_->path = path;
  impl_->opt = std::move(options);
  impl_->fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (impl_->fd < 0) throw McapError("cannot create '" + path + "': " + std::strerror(errno));
  if (impl_->opt.compression == "zstd") impl_->zctx = ZSTD_createCCtx();
  impl_->records.b.reserve(impl_->opt.chunk_size + (1 << 16));
  Buf h;
  h.raw(kMagic, 8);
  std::size_t at = h.open(kHeader);
  h.str(impl_->opt.profile);
  h.str(impl_->opt.library);
  h.close(at);
  impl_->put(h);
  offset_ = impl_->offset;
}

McapWriter::~McapWriter() {
  try {
    close();
  } catch (...) {
  }
  if (impl_->zctx) ZSTD_freeCCtx(impl_->zctx);
  if (impl_->fd >= 0) ::close(impl_->fd);
}

std::uint16_t McapWriter::add_schema(const std::string& name, const std::string& encoding,
                                     const std::string& data) {
  auto& I = *impl_;
  McapSchema s{static_cast<std::uint16_t>(I.schemas.size() + 1), name, encoding, data};
  Buf b;
  std::size_t at = b.open(kSchema);
  b.u16(s.id);
  b.str(s.name);
  b.str(s.encoding);
  b.str(s.data);
  b.close(at);
  I.put(b);  // outside chunks: readers of a truncated file see it before any message
  I.schemas.push_back(s);
  offset_ = I.offset;
  return s.id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, const std::string& topic,
                                      const std::string& message_encoding,
                                      const std::map<std::string, std::string>& metadata) {
  auto& I = *impl_;
  McapChannel c{static_cast<std::uint16_t>(I.channels.size()), schema_id, topic, message_encoding,
                metadata};
  Buf b;
  std::size_t at = b.open(kChannel);
  b.u16(c.id);
  b.u16(c.schema_id);
  b.str(c.topic);
  b.str(c.message_encoding);
  b.map(c.metadata);
  b.close(at);
  I.put(b);
  I.channels.push_back(c);
  offset_ = I.offset;
  return c.id;
}

void McapWriter::add_metadata(const std::string& name,
                              const std::map<std::string, std::string>& values) {
  auto& I = *impl_;
  I.flush_chunk();
  Buf b;
  std::size_t at = b.open(kMetadata);
  b.str(name);
  b.map(values);
  b.close(at);
  std::uint64_t start = I.offset;
  I.put(b);
  std::size_t mat = I.metadata_index.open(kMetadataIndex);
  I.metadata_index.u64(start);
  I.metadata_index.u64(b.b.size());
  I.metadata_index.str(name);
  I.metadata_index.close(mat);
  ++I.metadata_count;
  offset_ = I.offset;
}

void McapWriter::write(std::uint16_t channel, std::uint32_t sequence, std::uint64_t log_time,
                       std::uint64_t publish_time, const std::uint8_t* data, std::size_t size) {
  auto& I = *impl_;
  if (I.closed) throw McapError("write on a closed MCAP file");
  I.index[channel].emplace_back(log_time, I.records.b.size());
  std::size_t at = I.records.open(kMessage);
  I.records.u16(channel);
  I.records.u32(sequence);
  I.records.u64(log_time);
  I.records.u64(publish_time);
  I.records.raw(data, size);
  I.records.close(at);
  I.c_start = std::min(I.c_start, log_time);
  I.c_end = std::max(I.c_end, log_time);
  I.t_start = std::min(I.t_start, log_time);
  I.t_end = std::max(I.t_end, log_time);
  ++I.counts[channel];
  ++I.messages;
  ++message_count_;
  if (I.records.b.size() >= I.opt.chunk_size) I.flush_chunk();
  offset_ = I.offset;
}

bool McapWriter::closed() const { return impl_->closed; }

void McapWriter::close() {
  auto& I = *impl_;
  if (I.closed || I.fd < 0) return;
  I.closed = true;
  I.flush_chunk();
  Buf de;
  std::size_t at = de.open(kDataEnd);
  de.u32(I.data_crc);
  de.close(at);
  I.put(de, false);

  // summary section, one group per record kind, each remembered for the summary offsets
  const std::uint64_t summary_start = I.offset;
  std::uint32_t summary_crc = 0;
  std::vector<std::tuple<std::uint8_t, std::uint64_t, std::uint64_t>> groups;
  auto group = [&](std::uint8_t op, const Buf& b) {
    if (b.b.empty()) return;
    groups.emplace_back(op, I.offset, b.b.size());
    summary_crc = crc32(b.b.data(), b.b.size(), summary_crc);
    I.put(b, false);
  };
  Buf schemas, channels, stats, chunks;
  for (const auto& s : I.schemas) {
    std::size_t a = schemas.open(kSchema);
    schemas.u16(s.id);
    schemas.str(s.name);
    schemas.str(s.encoding);
    schemas.str(s.data);
    schemas.close(a);
  }
  for (const auto& c : I.channels) {
    std::size_t a = channels.open(kChannel);
    channels.u16(c.id);
    channels.u16(c.schema_id);
    channels.str(c.topic);
    channels.str(c.message_encoding);
    channels.map(c.metadata);
    channels.close(a);
  }
  {
    std::size_t a = stats.open(kStatistics);
    stats.u64(I.messages);
    stats.u16(static_cast<std::uint16_t>(I.schemas.size()));
    stats.u32(static_cast<std::uint32_t>(I.channels.size()));
    stats.u32(0);  // attachments
    stats.u32(I.metadata_count);
    stats.u32(I.chunks);
    stats.u64(I.messages ? I.t_start : 0);
    stats.u64(I.messages ? I.t_end : 0);
    stats.u32(static_cast<std::uint32_t>(I.counts.size() * 10));
    for (const auto& [ch, n] : I.counts) {
      stats.u16(ch);
      stats.u64(n);
    }
    stats.close(a);
  }
  for (const auto& ci : I.chunk_indexes) chunks.raw(ci.data(), ci.size());
  group(kSchema, schemas);
  group(kChannel, channels);
  group(kStatistics, stats);
  group(kChunkIndex, chunks);
  group(kMetadataIndex, I.metadata_index);

  const std::uint64_t summary_offset_start = I.offset;
  Buf so;
  for (const auto& [op, start, len] : groups) {
    std::size_t a = so.open(kSummaryOffset);
    so.u8(op);
    so.u64(start);
    so.u64(len);
    so.close(a);
  }
  summary_crc = crc32(so.b.data(), so.b.size(), summary_crc);
  I.put(so, false);

  Buf f;
  f.u8(kFooter);
  f.u64(20);
  f.u64(groups.empty() ? 0 : summary_start);
  f.u64(so.b.empty() ? 0 : summary_offset_start);
  summary_crc = crc32(f.b.data(), f.b.size(), summary_crc);
  f.u32(summary_crc);
  f.raw(kMagic, 8);
  I.put(f, false);
  offset_ = I.offset;
  if (::fsync(I.fd) != 0 && errno != EINVAL) {
    // a pipe or special file: nothing to sync
  }
}

// =============================================================================================
// Reader

McapReader::McapReader(const std::string& path) : path_(path) {
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw McapError("cannot open '" + path + "': " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw McapError("'" + path + "' is not a regular file");
  }
  size_ = static_cast<std::uint64_t>(st.st_size);
  if (size_ > 0) {
    void* m = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd, 0);
    if (m == MAP_FAILED) {
      ::close(fd);
      throw McapError("cannot map '" + path + "': " + std::strerror(errno));
    }
    base_ = static_cast<const std::uint8_t*>(m);
  }
  ::close(fd);
  auto fail = [&](const std::string& why) {
    if (base_) ::munmap(const_cast<std::uint8_t*>(base_), size_);
    base_ = nullptr;
    throw McapError("'" + path + "': " + why);
  };
  if (size_ < 8 || std::memcmp(base_, kMagic, 8) != 0) fail("not an MCAP file (bad magic)");
  // header
  if (size_ < 8 + 9) fail("not an MCAP file (no header record)");
  if (base_[8] != kHeader) fail("not an MCAP file (the first record is not a header)");
  std::uint64_t hlen;
  std::memcpy(&hlen, base_ + 9, 8);
  if (hlen > size_ - 17) fail("corrupt header record (length past the end of the file)");
  try {
    In in{base_ + 17, hlen, 0, "header"};
    in.str();
    in.str();
  } catch (const McapError& e) {
    fail(e.what());
  }
  data_begin_ = 17 + hlen;
  data_end_ = size_;

  // footer: the last 8 bytes are the magic, the 29 before them the footer record
  bool have_footer = false;
  if (size_ >= data_begin_ + 37 && std::memcmp(base_ + size_ - 8, kMagic, 8) == 0 &&
      base_[size_ - 37] == kFooter) {
    std::uint64_t flen, summary_start, summary_offset_start;
    std::uint32_t crc;
    const std::uint8_t* f = base_ + size_ - 37;
    std::memcpy(&flen, f + 1, 8);
    std::memcpy(&summary_start, f + 9, 8);
    std::memcpy(&summary_offset_start, f + 17, 8);
    std::memcpy(&crc, f + 25, 4);
    if (flen != 20) fail("corrupt footer (length " + std::to_string(flen) + ", expected 20)");
    if (summary_start != 0) {
      if (summary_start < data_begin_ || summary_start > size_ - 37)
        fail("corrupt footer (summary start " + std::to_string(summary_start) +
             " outside the file)");
      if (crc != 0) {
        std::uint32_t got = crc32(base_ + summary_start, size_ - 37 + 25 - summary_start);
        if (got != crc) fail("corrupt summary (CRC mismatch)");
      }
      try {
        read_summary(summary_start, summary_offset_start);
      } catch (const McapError& e) {
        fail(e.what());
      }
      data_end_ = summary_start;
    } else {
      data_end_ = size_ - 37;
    }
    have_footer = true;
  }
  if (!have_footer) {
    truncated_ = true;
    truncation_ = "no footer (the writer did not finish the file)";
  }
  try {
    scan_data();
  } catch (const McapError& e) {
    fail(e.what());
  }
}

McapReader::~McapReader() {
  if (base_) ::munmap(const_cast<std::uint8_t*>(base_), size_);
}

const McapChannel* McapReader::find_channel(const std::string& topic) const {
  for (const auto& [id, c] : channels_)
    if (c.topic == topic) return &c;
  return nullptr;
}

void McapReader::read_summary(std::uint64_t start, std::uint64_t summary_offset_start) {
  std::uint64_t end = summary_offset_start ? summary_offset_start : size_ - 37;
  if (end < start || end > size_ - 37)
    throw McapError("corrupt footer (summary offsets outside the file)");
  std::uint64_t i = start;
  while (i < end) {
    if (end - i < 9)
      throw McapError("corrupt summary (record header cut off at " + hex_offset(i) + ")");
    std::uint8_t op = base_[i];
    std::uint64_t len;
    std::memcpy(&len, base_ + i + 1, 8);
    if (len > end - i - 9)
      throw McapError("corrupt summary (record length past its end at " + hex_offset(i) + ")");
    const std::uint8_t* p = base_ + i + 9;
    if (op == kSchema) {
      auto s = parse_schema(p, len);
      schemas_[s.id] = s;
    } else if (op == kChannel) {
      auto c = parse_channel(p, len);
      channels_[c.id] = c;
    } else if (op == kStatistics) {
      In in{p, len, 0, "statistics"};
      McapStatistics s;
      s.message_count = in.get<std::uint64_t>();
      in.get<std::uint16_t>();
      in.get<std::uint32_t>();
      in.get<std::uint32_t>();
      in.get<std::uint32_t>();
      s.chunk_count = in.get<std::uint32_t>();
      s.message_start_time = in.get<std::uint64_t>();
      s.message_end_time = in.get<std::uint64_t>();
      auto mlen = in.get<std::uint32_t>();
      in.need(mlen);
      In m{p + in.i, mlen, 0, "statistics"};
      while (m.i < m.n) {
        auto ch = m.get<std::uint16_t>();
        s.channel_message_counts[ch] = m.get<std::uint64_t>();
      }
      stats_ = s;
    } else if (op == kChunkIndex) {
      ++chunk_indexes_;
    }
    i += 9 + len;
  }
}

// Walks the top-level records of the data section: schemas, channels and metadata outside
// chunks, and the end of the valid data (a record cut off = truncated).
void McapReader::scan_data() {
  std::uint64_t i = data_begin_;
  const std::uint64_t end = data_end_;
  while (i < end) {
    if (end - i < 9) {
      if (!truncated_)
        throw McapError("corrupt data section (record header cut off at " + hex_offset(i) + ")");
      truncation_ += "; the last record is cut off at " + hex_offset(i);
      data_end_ = i;
      return;
    }
    std::uint8_t op = base_[i];
    std::uint64_t len;
    std::memcpy(&len, base_ + i + 1, 8);
    if (op == 0 || (op > kDataEnd && op < 0x80))
      throw McapError("corrupt data section (unknown record opcode " + std::to_string(op) + " at " +
                      hex_offset(i) + ")");
    if (len > end - i - 9) {
      if (!truncated_)
        throw McapError("corrupt data section (record length past the end at " + hex_offset(i) +
                        ")");
      truncation_ += "; the last record is cut off at " + hex_offset(i);
      data_end_ = i;
      return;
    }
    const std::uint8_t* p = base_ + i + 9;
    if (op == kSchema) {
      auto s = parse_schema(p, len);
      schemas_.emplace(s.id, s);
    } else if (op == kChannel) {
      auto c = parse_channel(p, len);
      channels_.emplace(c.id, c);
    } else if (op == kMetadata) {
      In in{p, len, 0, "metadata"};
      std::string name = in.str();
      metadata_[name] = in.map();
    } else if (op == kDataEnd) {
      data_end_ = i;
      return;
    }
    i += 9 + len;
  }
}

McapStatistics McapReader::statistics() const {
  if (stats_) return *stats_;
  McapStatistics s;
  McapCursor c(*this);
  McapMessage m;
  bool first = true;
  while (c.next(m)) {
    ++s.message_count;
    ++s.channel_message_counts[m.channel];
    if (first || m.log_time < s.message_start_time) s.message_start_time = m.log_time;
    if (first || m.log_time > s.message_end_time) s.message_end_time = m.log_time;
    first = false;
  }
  return s;
}

// ---- cursor ----

struct McapCursor::Impl {
  const McapReader* r;
  std::uint64_t pos;                // next top-level record
  std::vector<std::uint8_t> chunk;  // decompressed records of the current chunk
  const std::uint8_t* recs = nullptr;
  std::uint64_t recs_size = 0, recs_pos = 0;
  std::uint64_t chunk_at = 0;
  ZSTD_DCtx* dctx = nullptr;
  ~Impl() {
    if (dctx) ZSTD_freeDCtx(dctx);
  }

  void open_chunk(const std::uint8_t* p, std::uint64_t len, std::uint64_t at) {
    In in{p, len, 0, "chunk"};
    in.get<std::uint64_t>();
    in.get<std::uint64_t>();
    auto usize = in.get<std::uint64_t>();
    auto ucrc = in.get<std::uint32_t>();
    std::string comp = in.str();
    auto rlen = in.get<std::uint64_t>();
    in.need(rlen);
    const std::uint8_t* data = p + in.i;
    const std::string where = "chunk at " + hex_offset(at);
    if (comp.empty()) {
      if (rlen != usize) throw McapError("corrupt " + where + " (size fields disagree)");
      recs = data;
    } else if (comp == "zstd") {
      if (usize > (std::uint64_t(1) << 34))
        throw McapError("corrupt " + where + " (implausible size)");
      chunk.resize(usize);
      if (!dctx) dctx = ZSTD_createDCtx();
      std::size_t z = ZSTD_decompressDCtx(dctx, chunk.data(), chunk.size(), data, rlen);
      if (ZSTD_isError(z) || z != usize)
        throw McapError("corrupt " + where + " (zstd: " +
                        std::string(ZSTD_isError(z) ? ZSTD_getErrorName(z) : "wrong size") + ")");
      recs = chunk.data();
    } else {
      throw McapError(where + " uses compression '" + comp +
                      "' (only zstd and none are supported)");
    }
    if (ucrc != 0 && crc32(recs, usize) != ucrc)
      throw McapError("corrupt " + where + " (CRC mismatch)");
    recs_size = usize;
    recs_pos = 0;
    chunk_at = at;
  }
};

McapCursor::McapCursor(const McapReader& reader) : impl_(std::make_unique<Impl>()) {
  impl_->r = &reader;
  impl_->pos = reader.data_begin();
}
McapCursor::~McapCursor() = default;
McapCursor::McapCursor(McapCursor&&) noexcept = default;

bool McapCursor::next(McapMessage& out) {
  auto& I = *impl_;
  const std::uint8_t* base = I.r->bytes();
  for (;;) {
    // inside a chunk
    while (I.recs && I.recs_pos < I.recs_size) {
      const std::uint64_t left = I.recs_size - I.recs_pos;
      const std::string where = "chunk at " + hex_offset(I.chunk_at);
      if (left < 9) throw McapError("corrupt " + where + " (record header cut off)");
      std::uint8_t op = I.recs[I.recs_pos];
      std::uint64_t len;
      std::memcpy(&len, I.recs + I.recs_pos + 1, 8);
      if (len > left - 9)
        throw McapError("corrupt " + where + " (record length past the chunk's end)");
      const std::uint8_t* p = I.recs + I.recs_pos + 9;
      I.recs_pos += 9 + len;
      if (op == kMessage) {
        if (len < 22) throw McapError("corrupt " + where + " (message record too short)");
        std::memcpy(&out.channel, p, 2);
        std::memcpy(&out.sequence, p + 2, 4);
        std::memcpy(&out.log_time, p + 6, 8);
        std::memcpy(&out.publish_time, p + 14, 8);
        out.data = p + 22;
        out.size = len - 22;
        return true;
      }
    }
    I.recs = nullptr;
    // next top-level record
    const std::uint64_t end = I.r->data_end();
    if (I.pos >= end || end - I.pos < 9) return false;
    std::uint8_t op = base[I.pos];
    std::uint64_t len;
    std::memcpy(&len, base + I.pos + 1, 8);
    if (len > end - I.pos - 9) return false;  // cut off (the reader noted the truncation)
    const std::uint8_t* p = base + I.pos + 9;
    std::uint64_t at = I.pos;
    I.pos += 9 + len;
    if (op == kMessage) {
      if (len < 22) throw McapError("corrupt message record at " + hex_offset(at));
      std::memcpy(&out.channel, p, 2);
      std::memcpy(&out.sequence, p + 2, 4);
      std::memcpy(&out.log_time, p + 6, 8);
      std::memcpy(&out.publish_time, p + 14, 8);
      out.data = p + 22;
      out.size = len - 22;
      return true;
    }
    if (op == kChunk) I.open_chunk(p, len, at);
    if (op == kDataEnd) return false;
  }
}

}  // namespace dfg::record

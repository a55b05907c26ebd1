#pragma once
// MCAP files (https://mcap.dev/spec), written and read against the public specification:
// magic, header, schema/channel records, chunks (optionally zstd-compressed) each followed by
// its message indexes, data end, a summary section (schemas, channels, statistics, chunk
// indexes, metadata indexes), summary offsets, footer, magic. CRC-32 everywhere the spec has one.
//
// The reader never trusts the file: every length is checked against the bytes present, chunk
// CRCs are verified, and a file without footer (the writer was killed) is read up to its last
// complete chunk and reported as truncated. Anything else malformed throws McapError.
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace dfg::record {

class McapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// CRC-32 (IEEE 802.3, zlib's), continued from `crc` (0 to start).
std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc = 0);

struct McapWriterOptions {
  std::string compression = "zstd";  ///< "zstd" or "" (none)
  int zstd_level = 1;
  std::size_t chunk_size = 1 << 20;  ///< uncompressed bytes of records per chunk
  std::string profile;               ///< header profile ("" : none)
  std::string library = "dfg";
};

class McapWriter {
 public:
  /// Creates (truncates) `path`; throws McapError when it cannot be written.
  McapWriter(const std::string& path, McapWriterOptions options = {});
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// Returns the schema id (>= 1).
  std::uint16_t add_schema(const std::string& name, const std::string& encoding,
                           const std::string& data);
  /// Returns the channel id.
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic,
                            const std::string& message_encoding,
                            const std::map<std::string, std::string>& metadata = {});
  void add_metadata(const std::string& name, const std::map<std::string, std::string>& values);
  void write(std::uint16_t channel, std::uint32_t sequence, std::uint64_t log_time,
             std::uint64_t publish_time, const std::uint8_t* data, std::size_t size);
  /// Flushes the open chunk, writes data end, summary and footer. Idempotent.
  void close();
  bool closed() const;

  std::uint64_t messages() const { return message_count_; }
  std::uint64_t bytes_written() const { return offset_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::uint64_t message_count_ = 0;
  std::uint64_t offset_ = 0;
};

struct McapSchema {
  std::uint16_t id = 0;
  std::string name, encoding, data;
};

struct McapChannel {
  std::uint16_t id = 0, schema_id = 0;
  std::string topic, message_encoding;
  std::map<std::string, std::string> metadata;
};

struct McapStatistics {
  std::uint64_t message_count = 0;
  std::uint32_t chunk_count = 0;
  std::uint64_t message_start_time = 0, message_end_time = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

struct McapMessage {
  std::uint16_t channel = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0, publish_time = 0;
  const std::uint8_t* data = nullptr;  ///< valid until the next call on the cursor
  std::size_t size = 0;
};

class McapReader;

/// Messages in file order (the order they were written).
class McapCursor {
 public:
  explicit McapCursor(const McapReader& reader);
  ~McapCursor();
  McapCursor(McapCursor&&) noexcept;
  /// The next message; false at the end (or where a truncated file stops). Throws McapError
  /// for a corrupt chunk or record.
  bool next(McapMessage& out);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class McapReader {
 public:
  /// Maps the file and reads its structure; throws McapError (not an MCAP file, corrupt).
  explicit McapReader(const std::string& path);
  ~McapReader();
  McapReader(const McapReader&) = delete;
  McapReader& operator=(const McapReader&) = delete;

  const std::map<std::uint16_t, McapSchema>& schemas() const { return schemas_; }
  const std::map<std::uint16_t, McapChannel>& channels() const { return channels_; }
  const std::map<std::string, std::map<std::string, std::string>>& metadata() const {
    return metadata_;
  }
  const McapChannel* find_channel(const std::string& topic) const;
  /// True when footer and summary are missing or unreadable: the data was read as far as it is
  /// complete.
  bool truncated() const { return truncated_; }
  /// Why the file counts as truncated ("" when it is complete).
  const std::string& truncation() const { return truncation_; }
  /// From the summary when present; otherwise counted by reading every chunk.
  McapStatistics statistics() const;
  std::size_t chunk_index_count() const { return chunk_indexes_; }
  const std::string& path() const { return path_; }

  McapCursor messages() const { return McapCursor(*this); }

  // internals for the cursor
  const std::uint8_t* bytes() const { return base_; }
  std::uint64_t data_begin() const { return data_begin_; }
  std::uint64_t data_end() const { return data_end_; }

 private:
  void scan_data();
  void read_summary(std::uint64_t summary_start, std::uint64_t summary_offset_start);

  std::string path_;
  const std::uint8_t* base_ = nullptr;
  std::uint64_t size_ = 0;
  std::uint64_t data_begin_ = 0, data_end_ = 0;
  bool truncated_ = false;
  std::string truncation_;
  std::optional<McapStatistics> stats_;
  std::size_t chunk_indexes_ = 0;
  std::map<std::uint16_t, McapSchema> schemas_;
  std::map<std::uint16_t, McapChannel> channels_;
  std::map<std::string, std::map<std::string, std::string>> metadata_;
};

}  // namespace dfg::record

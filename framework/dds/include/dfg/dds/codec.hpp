#pragma once
// Codecs: the conversion between a dfg message (C++ value type) and the C type that Cyclone's
// idlc generated from schemas/*.idl, one codec per message type, found by the dfg type name.
//
// Adding a message type to the wire: write its IDL in schemas/ (struct T and TCall), then one
// file in libs/msg/dds/src/ with a TypedCodec subclass and DFG_DDS_CODEC(...). The registry is
// here, the codecs in the library that defines the messages (libdfg_msg_dds), loaded with it.
//
// encode() does not copy payloads: the C sample's strings and sequences point into the C++
// message (and into an Arena for nested samples), valid while both live; dds_write serializes
// from there. decode() copies out of a (loaned) C sample and checks what the C++ side relies on
// (finite numbers where NaN is not allowed, consistent sizes, enum ranges, size limits); a
// sample that fails throws DecodeError with a short reason used in drop counters.
#include <dds/dds.h>

#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "dfg/message.hpp"

namespace dfg::dds {

/// Scratch memory of one encode (nested samples, converted arrays). Zeroed, max-aligned.
class Arena {
 public:
  void* alloc(std::size_t bytes);
  template <class T>
  T* make(std::size_t n = 1) {
    return static_cast<T*>(alloc(sizeof(T) * (n ? n : 1)));
  }

 private:
  std::vector<std::unique_ptr<std::max_align_t[]>> blocks_;
};

/// A sample that cannot become a dfg message. `reason` is short and stable (counter names):
/// "nan", "oversize", "inconsistent", "bad_enum", "bad_index", "unsupported".
class DecodeError : public std::runtime_error {
 public:
  DecodeError(std::string reason, const std::string& what)
      : std::runtime_error(what), reason_(std::move(reason)) {}
  const std::string& reason() const { return reason_; }

 private:
  std::string reason_;
};

class Codec {
 public:
  virtual ~Codec() = default;
  /// The dfg type name ("dfg.msg.Image").
  virtual std::string_view type_name() const = 0;
  /// The wire type: descriptor()->m_typename is the DDS type name ("dfg::msg::Image",
  /// "sensor_msgs::msg::dds_::Image_").
  virtual const dds_topic_descriptor_t* descriptor() const = 0;
  /// The service envelope TCall { CallHeader call; T body; }, or nullptr (ROS 2 mirror types).
  virtual const dds_topic_descriptor_t* call_descriptor() const = 0;
  virtual std::size_t call_body_offset() const = 0;
  /// True for the ROS 2 mirror codecs (their wire type is a ROS 2 message).
  virtual bool ros2() const = 0;

  /// Fills the zeroed C sample `sample` (descriptor()->m_size bytes) from `m`.
  virtual void encode(const Message& m, void* sample, Arena& arena) const = 0;
  /// A new message from a C sample; throws DecodeError for a sample that fails the checks.
  virtual MessagePtr decode(const void* sample) const = 0;
  /// A default-constructed message of the type.
  virtual MessagePtr make() const = 0;
  /// One line for humans (`dfg topic echo`): stamp, seq and the type's main fields.
  virtual std::string describe(const Message& m) const = 0;
};

/// Helper base: a codec between C++ message Msg and generated C type C.
template <class Msg, class C>
class TypedCodec : public Codec {
 public:
  TypedCodec(const dds_topic_descriptor_t& desc, const dds_topic_descriptor_t* call_desc,
             std::size_t body_offset, bool ros2 = false)
      : desc_(&desc), call_desc_(call_desc), body_offset_(body_offset), ros2_(ros2) {}

  std::string_view type_name() const final { return Msg::kTypeName; }
  const dds_topic_descriptor_t* descriptor() const final { return desc_; }
  const dds_topic_descriptor_t* call_descriptor() const final { return call_desc_; }
  std::size_t call_body_offset() const final { return body_offset_; }
  bool ros2() const final { return ros2_; }

  void encode(const Message& m, void* sample, Arena& arena) const final {
    to_c(static_cast<const Msg&>(m), *static_cast<C*>(sample), arena);
  }
  MessagePtr decode(const void* sample) const final {
    auto out = std::make_shared<Msg>();
    from_c(*static_cast<const C*>(sample), *out);
    return out;
  }
  MessagePtr make() const final { return std::make_shared<Msg>(); }
  std::string describe(const Message& m) const final { return text(static_cast<const Msg&>(m)); }

  virtual void to_c(const Msg& m, C& c, Arena& arena) const = 0;
  virtual void from_c(const C& c, Msg& m) const = 0;
  virtual std::string text(const Msg& m) const = 0;

 private:
  const dds_topic_descriptor_t* desc_;
  const dds_topic_descriptor_t* call_desc_;
  std::size_t body_offset_;
  bool ros2_;
};

/// The native codec of a dfg type ("dfg.msg.Image"), or nullptr when the type cannot cross hosts.
const Codec* find_codec(std::string_view dfg_type);
/// The ROS 2 codec of a dfg type (Image, Imu, Pose, VelocityCommand, PointCloud), or nullptr.
const Codec* find_ros2_codec(std::string_view dfg_type);
/// By DDS type name ("dfg::msg::Image", "sensor_msgs::msg::dds_::Image_"), or nullptr.
const Codec* find_codec_by_wire_type(std::string_view dds_type);
/// Every registered codec, native first, sorted by type name.
std::vector<const Codec*> all_codecs();

/// Registers a codec (done by DFG_DDS_CODEC at library load). Throws on a duplicate.
void register_codec(std::unique_ptr<Codec> codec);

struct CodecRegistrar {
  explicit CodecRegistrar(std::unique_ptr<Codec> codec) { register_codec(std::move(codec)); }
};

}  // namespace dfg::dds

#define DFG_DDS_CONCAT_(a, b) a##b
#define DFG_DDS_CONCAT(a, b) DFG_DDS_CONCAT_(a, b)
/// DFG_DDS_CODEC(CodecClass, constructor args...): registers one codec instance.
#define DFG_DDS_CODEC(CLASS, ...)                                                    \
  static const ::dfg::dds::CodecRegistrar DFG_DDS_CONCAT(dfg_dds_codec_, __LINE__) { \
    std::make_unique<CLASS>(__VA_ARGS__)                                             \
  }

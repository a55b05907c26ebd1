#pragma once
// Value: a parameter value as written in a graph file (null, bool, integer, double, string,
// list or map), and Params: the resolved parameters a node is constructed with.
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace dfg {

class Value {
 public:
  enum class Kind { kNull, kBool, kInt, kDouble, kString, kList, kMap };
  using List = std::vector<Value>;
  using Map = std::map<std::string, Value, std::less<>>;

  Value() = default;
  Value(bool b) : v_(b) {}                            // NOLINT(google-explicit-constructor)
  Value(int i) : v_(static_cast<std::int64_t>(i)) {}  // NOLINT
  Value(std::int64_t i) : v_(i) {}                    // NOLINT
  Value(double d) : v_(d) {}                          // NOLINT
  Value(const char* s) : v_(std::string(s)) {}        // NOLINT
  Value(std::string s) : v_(std::move(s)) {}          // NOLINT
  Value(List l) : v_(std::move(l)) {}                 // NOLINT
  Value(Map m) : v_(std::move(m)) {}                  // NOLINT
  template <class T>
  Value(const std::vector<T>& v) : v_(List(v.begin(), v.end())) {}  // NOLINT

  Kind kind() const { return static_cast<Kind>(v_.index()); }
  bool is_null() const { return kind() == Kind::kNull; }
  bool is_number() const { return kind() == Kind::kInt || kind() == Kind::kDouble; }

  bool as_bool() const;
  std::int64_t as_int() const;  ///< an integer, or a double with no fractional part
  double as_double() const;     ///< an integer or a double
  const std::string& as_string() const;
  const List& as_list() const;
  const Map& as_map() const;

  /// Member of a map, or nullptr when absent or when this is not a map.
  const Value* find(std::string_view key) const;

  /// Converts to T: bool, int, int64_t, double, std::string, std::vector<...> of those, Value.
  template <class T>
  T as() const;

  /// Compact YAML flow form, e.g. `{a: 1, b: [x, y]}`; strings are quoted only when needed.
  std::string to_string() const;
  /// As JSON text (null, true, 42, 0.5, "text", [...], {...}).
  std::string to_json() const;

  static const char* kind_name(Kind k);

  friend bool operator==(const Value& a, const Value& b) { return a.v_ == b.v_; }
  friend bool operator!=(const Value& a, const Value& b) { return !(a == b); }

 private:
  std::variant<std::monostate, bool, std::int64_t, double, std::string, List, Map> v_;
};

/// Thrown for a value of the wrong kind, a missing parameter, or one out of range.
class ValueError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {
template <class T>
struct ValueAs;
template <>
struct ValueAs<bool> {
  static bool get(const Value& v) { return v.as_bool(); }
};
template <>
struct ValueAs<std::int64_t> {
  static std::int64_t get(const Value& v) { return v.as_int(); }
};
template <>
struct ValueAs<int> {
  static int get(const Value& v) { return static_cast<int>(v.as_int()); }
};
template <>
struct ValueAs<double> {
  static double get(const Value& v) { return v.as_double(); }
};
template <>
struct ValueAs<float> {
  static float get(const Value& v) { return static_cast<float>(v.as_double()); }
};
template <>
struct ValueAs<std::string> {
  static std::string get(const Value& v) { return v.as_string(); }
};
template <>
struct ValueAs<Value> {
  static Value get(const Value& v) { return v; }
};
template <class E>
struct ValueAs<std::vector<E>> {
  static std::vector<E> get(const Value& v) {
    std::vector<E> out;
    for (const auto& e : v.as_list()) out.push_back(ValueAs<E>::get(e));
    return out;
  }
};
}  // namespace detail

template <class T>
T Value::as() const {
  return detail::ValueAs<T>::get(*this);
}

/// The parameters of one node instance: every declared parameter is present (defaults filled in
/// and checked against the contract before the node is constructed).
class Params {
 public:
  Params() = default;
  Params(std::initializer_list<std::pair<const std::string, Value>> init) : values_(init) {}
  explicit Params(Value::Map values) : values_(std::move(values)) {}

  bool has(std::string_view name) const { return values_.find(name) != values_.end(); }
  const Value& value(std::string_view name) const;

  template <class T>
  T get(std::string_view name) const {
    try {
      return value(name).as<T>();
    } catch (const ValueError& e) {
      throw ValueError("parameter '" + std::string(name) + "': " + e.what());
    }
  }

  void set(std::string name, Value v) { values_[std::move(name)] = std::move(v); }
  const Value::Map& all() const { return values_; }

 private:
  Value::Map values_;
};

}  // namespace dfg

#include "dfg/value.hpp"

#include "value_json.hpp"

#include <cmath>
#include <sstream>

namespace dfg {

const char* Value::kind_name(Kind k) {
  switch (k) {
    case Kind::kNull:
      return "null";
    case Kind::kBool:
      return "bool";
    case Kind::kInt:
      return "int";
    case Kind::kDouble:
      return "double";
    case Kind::kString:
      return "string";
    case Kind::kList:
      return "list";
    case Kind::kMap:
      return "map";
  }
  return "?";
}

static ValueError wrong_kind(const Value& v, const char* wanted) {
  return ValueError(std::string("expected ") + wanted + ", got " + Value::kind_name(v.kind()) +
                    " " + v.to_string());
}

bool Value::as_bool() const {
  if (auto* b = std::get_if<bool>(&v_)) return *b;
  throw wrong_kind(*this, "bool");
}

std::int64_t Value::as_int() const {
  if (auto* i = std::get_if<std::int64_t>(&v_)) return *i;
  if (auto* d = std::get_if<double>(&v_)) {
    if (std::isfinite(*d) && std::floor(*d) == *d && std::fabs(*d) < 9.2e18)
      return static_cast<std::int64_t>(*d);
  }
  throw wrong_kind(*this, "int");
}

double Value::as_double() const {
  if (auto* d = std::get_if<double>(&v_)) return *d;
  if (auto* i = std::get_if<std::int64_t>(&v_)) return static_cast<double>(*i);
  throw wrong_kind(*this, "number");
}

const std::string& Value::as_string() const {
  if (auto* s = std::get_if<std::string>(&v_)) return *s;
  throw wrong_kind(*this, "string");
}

const Value::List& Value::as_list() const {
  if (auto* l = std::get_if<List>(&v_)) return *l;
  throw wrong_kind(*this, "list");
}

const Value::Map& Value::as_map() const {
  if (auto* m = std::get_if<Map>(&v_)) return *m;
  throw wrong_kind(*this, "map");
}

const Value* Value::find(std::string_view key) const {
  auto* m = std::get_if<Map>(&v_);
  if (!m) return nullptr;
  auto it = m->find(key);
  return it == m->end() ? nullptr : &it->second;
}

static bool needs_quotes(const std::string& s) {
  if (s.empty()) return true;
  for (char c : s) {
    if (c == ',' || c == ':' || c == '[' || c == ']' || c == '{' || c == '}' || c == '#' ||
        c == '"' || c == '\'' || c == ' ')
      return true;
  }
  return s == "true" || s == "false" || s == "null" || s == "~";
}

std::string Value::to_string() const {
  std::ostringstream os;
  switch (kind()) {
    case Kind::kNull:
      os << "null";
      break;
    case Kind::kBool:
      os << (std::get<bool>(v_) ? "true" : "false");
      break;
    case Kind::kInt:
      os << std::get<std::int64_t>(v_);
      break;
    case Kind::kDouble: {
      os.precision(15);
      double d = std::get<double>(v_);
      os << d;
      if (std::isfinite(d) && std::floor(d) == d && std::fabs(d) < 1e15) os << ".0";
      break;
    }
    case Kind::kString: {
      const auto& s = std::get<std::string>(v_);
      if (needs_quotes(s)) {
        os << '"';
        for (char c : s) {
          if (c == '"' || c == '\\') os << '\\';
          os << c;
        }
        os << '"';
      } else {
        os << s;
      }
      break;
    }
    case Kind::kList: {
      os << '[';
      bool first = true;
      for (const auto& e : std::get<List>(v_)) {
        if (!first) os << ", ";
        first = false;
        os << e.to_string();
      }
      os << ']';
      break;
    }
    case Kind::kMap: {
      os << '{';
      bool first = true;
      for (const auto& [k, e] : std::get<Map>(v_)) {
        if (!first) os << ", ";
        first = false;
        os << k << ": " << e.to_string();
      }
      os << '}';
      break;
    }
  }
  return os.str();
}

const Value& Params::value(std::string_view name) const {
  auto it = values_.find(name);
  if (it == values_.end()) throw ValueError("no parameter '" + std::string(name) + "'");
  return it->second;
}

std::string Value::to_json() const { return detail::to_json(*this).dump(); }

}  // namespace dfg

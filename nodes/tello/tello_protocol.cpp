#include "tello_protocol.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace dfg::tello {

std::optional<TelloState> parse_state(const std::string& text, std::string* error) {
  auto fail = [&](std::string e) -> std::optional<TelloState> {
    if (error) *error = std::move(e);
    return std::nullopt;
  };
  std::map<std::string, double> kv;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find(';', pos);
    if (end == std::string::npos) end = text.size();
    std::string item = text.substr(pos, end - pos);
    pos = end + 1;
    while (!item.empty() && (item.back() == '\r' || item.back() == '\n' || item.back() == ' '))
      item.pop_back();
    while (!item.empty() && (item.front() == '\r' || item.front() == '\n' || item.front() == ' '))
      item.erase(0, 1);
    if (item.empty()) continue;
    const std::size_t colon = item.find(':');
    if (colon == std::string::npos || colon == 0)
      return fail("field without a key: '" + item + "'");
    const std::string key = item.substr(0, colon), val = item.substr(colon + 1);
    char* e = nullptr;
    const double v = std::strtod(val.c_str(), &e);
    if (val.empty() || *e != '\0' || !std::isfinite(v))
      return fail("bad value for " + key + ": '" + val + "'");
    kv[key] = v;
  }
  for (const char* k : {"pitch", "roll", "yaw", "vgx", "vgy", "vgz", "bat"})
    if (!kv.count(k)) return fail(std::string("missing field ") + k);
  TelloState s;
  s.pitch_deg = kv["pitch"];
  s.roll_deg = kv["roll"];
  s.yaw_deg = kv["yaw"];
  for (double a : {s.pitch_deg, s.roll_deg, s.yaw_deg})
    if (std::abs(a) > 180.0) return fail("angle out of range");
  s.vgx = kv["vgx"];
  s.vgy = kv["vgy"];
  s.vgz = kv["vgz"];
  s.battery = static_cast<int>(kv["bat"]);
  if (s.battery < 0 || s.battery > 100) return fail("battery out of range");
  if (kv.count("h")) s.height_cm = kv["h"];
  if (kv.count("tof")) s.tof_cm = kv["tof"];
  if (kv.count("baro")) s.baro_m = kv["baro"];
  if (kv.count("time")) s.time_s = kv["time"];
  return s;
}

std::string Rc::text() const {
  return "rc " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(c) + " " +
         std::to_string(d);
}

static int stick(double v, double max) {
  if (!(max > 0) || !std::isfinite(v)) return 0;
  return static_cast<int>(std::lround(std::clamp(v / max * 100.0, -100.0, 100.0)));
}

Rc to_rc(const msg::VelocityCommand& c, const RcLimits& lim) {
  Rc r;
  if (c.hover) return r;
  r.a = stick(-c.vy, lim.max_speed_xy);  // Q's y is left, the Tello's a is right
  r.b = stick(c.vx, lim.max_speed_xy);
  r.c = stick(c.vz, lim.max_speed_z);
  r.d = stick(-c.yaw_rate, lim.max_yaw_rate);  // Q's yaw is positive left, the Tello's clockwise
  return r;
}

}  // namespace dfg::tello

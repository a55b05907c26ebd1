#include "flight_log.hpp"

#include <spdlog/logger.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace dfg::flight_log {

void FlightLog::declare(Contract& c) {
  c.doc("Flight record: CSV of truth, estimate, clearance, commands and states; a summary at stop");
  c.input<msg::Pose>("truth", "true camera pose in W (drone_source/ground_truth)")
      .make_optional()
      .default_queue(1024);
  c.input<msg::Pose>("estimate", "estimated camera pose in W (pose_integrator/pose)")
      .make_optional()
      .default_queue(1024);
  c.input<msg::GroundTruthState>("truth_state",
                                 "collisions and clearance (drone_source/truth_state)")
      .make_optional()
      .default_queue(1024);
  c.input<msg::VelocityCommand>("cmd", "velocity commands sent to the drone")
      .make_optional()
      .default_queue(1024);
  c.input<msg::ControllerState>("state", "controller states and alerts")
      .make_optional()
      .default_queue(1024);
  c.input<msg::OccupancyMap>("map",
                             "the maps as they come (map/map): size, and age on arrival = the "
                             "key-image latency of its newest cloud")
      .make_optional()
      .default_queue(64);
  c.input<msg::MapQueryResult>(
       "check", "the collision-check replies the controller judged (controller/check)")
      .make_optional()
      .default_queue(1024);
  c.param<std::string>("file", "", "CSV file to write ('' for the summary only)");
  // The counters it raises with ctx.count (the README explains them): declared, so that a
  // test may read one that was not raised (yet) as 0, and a misspelt one fails.
  for (const char* name : {"collisions"}) c.counter(name);
}

FlightLog::FlightLog(const Params& p) : path_(p.get<std::string>("file")) {}

FlightLog::~FlightLog() {
  if (file_) std::fclose(file_);
}

void FlightLog::start(Context&) {
  if (path_.empty()) return;
  file_ = std::fopen(path_.c_str(), "w");
  if (!file_) throw std::runtime_error("cannot write '" + path_ + "': " + std::strerror(errno));
  std::fprintf(file_, "stamp_s,kind,x,y,z,a,b,c,text\n");
}

void FlightLog::row(Nanos stamp, const char* kind, const std::string& fields) {
  if (file_) std::fprintf(file_, "%.6f,%s,%s\n", to_seconds(stamp), kind, fields.c_str());
}

static std::string nums(std::initializer_list<double> v, const std::string& text = "") {
  std::string s;
  char buf[32];
  for (double d : v) {
    std::snprintf(buf, sizeof buf, "%.6g", d);
    s += std::string(buf) + ",";
  }
  for (std::size_t i = v.size(); i < 6; ++i) s += ",";
  std::string quoted = text;
  for (auto& ch : quoted)
    if (ch == ',' || ch == '\n') ch = ';';
  return s + quoted;
}

void FlightLog::process(Context& ctx) {
  const std::string_view t = ctx.trigger();
  Nanos stamp = 0;
  if (t == "truth") {
    auto p = ctx.input<msg::Pose>("truth");
    stamp = p->stamp;
    if (last_truth_) {
      double dx = p->T.t.x - last_truth_->x, dy = p->T.t.y - last_truth_->y,
             dz = p->T.t.z - last_truth_->z;
      s_.path_length += std::sqrt(dx * dx + dy * dy + dz * dz);
    }
    last_truth_ = p->T.t;
    s_.final_position = p->T.t;
    row(stamp, "truth", nums({p->T.t.x, p->T.t.y, p->T.t.z}));
  } else if (t == "estimate") {
    auto p = ctx.input<msg::Pose>("estimate");
    stamp = p->stamp;
    if (last_truth_) {  // truth arrives at the same rate or faster; the nearest earlier one
      double dx = p->T.t.x - last_truth_->x, dy = p->T.t.y - last_truth_->y,
             dz = p->T.t.z - last_truth_->z;
      sq_error_ += dx * dx + dy * dy + dz * dz;
      ++s_.estimates;
    }
    row(stamp, "estimate", nums({p->T.t.x, p->T.t.y, p->T.t.z}));
  } else if (t == "truth_state") {
    auto g = ctx.input<msg::GroundTruthState>("truth_state");
    stamp = g->stamp;
    s_.min_clearance = std::min(s_.min_clearance, g->nearest_distance);
    if (g->collided && !in_contact_) {
      ++s_.collisions;
      if (s_.first_collision.empty()) {
        s_.first_collision = g->obstacle;
        s_.first_collision_s = to_seconds(stamp - (t0_ < 0 ? stamp : t0_));
      }
      ctx.log().warn("collision with '{}' at {:.2f} s", g->obstacle, to_seconds(stamp));
    }
    in_contact_ = g->collided;
    row(stamp, "clearance",
        nums({g->nearest_distance, g->collided ? 1.0 : 0.0}, g->nearest_obstacle));
  } else if (t == "cmd") {
    auto c = ctx.input<msg::VelocityCommand>("cmd");
    stamp = c->stamp;
    row(stamp, "cmd", nums({c->vx, c->vy, c->vz, c->yaw_rate, c->hover ? 1.0 : 0.0}));
  } else if (t == "map") {
    // stamped on arrival: the map's own stamp is its newest cloud's (a key image's) measurement
    auto m = ctx.input<msg::OccupancyMap>("map");
    stamp = ctx.now();
    row(stamp, "map",
        nums({to_seconds(stamp - m->stamp), static_cast<double>(m->occupied_cells),
              static_cast<double>(m->free_cells), static_cast<double>(m->data.size()),
              static_cast<double>(m->clouds)}));
  } else if (t == "check") {
    auto q = ctx.input<msg::MapQueryResult>("check");
    stamp = q->query_stamp;
    row(stamp, "check",
        nums({q->map_empty ? std::nan("") : to_seconds(q->map_age), q->hit_rate,
              q->map_empty ? 1.0 : 0.0, static_cast<double>(q->rays), static_cast<double>(q->hits),
              q->unknown_rate}));
  } else if (t == "state") {
    auto s = ctx.input<msg::ControllerState>("state");
    stamp = s->stamp;
    row(stamp, "state",
        nums({s->hit_rate, static_cast<double>(s->level)}, s->state + ": " + s->reason));
  }
  if (t0_ < 0) t0_ = stamp;
  last_ = std::max(last_, stamp);
}

void FlightLog::stop(Context& ctx) {
  s_.duration_s = t0_ < 0 ? 0 : to_seconds(last_ - t0_);
  if (s_.estimates > 0) s_.rms_position_error = std::sqrt(sq_error_ / s_.estimates);
  if (file_) {
    std::fclose(file_);
    file_ = nullptr;
  }
  ctx.log().info(
      "flight: {:.1f} s, {} collision(s){}, smallest clearance {:.2f} m, path {:.2f} m, final "
      "position "
      "W ({:.2f}, {:.2f}, {:.2f}) (x right, y down, z forward), IMU position RMS error {:.2f} m",
      s_.duration_s, s_.collisions,
      s_.first_collision.empty() ? "" : " (first: '" + s_.first_collision + "')",
      s_.min_clearance > 1e8 ? 0.0 : s_.min_clearance, s_.path_length, s_.final_position.x,
      s_.final_position.y, s_.final_position.z, s_.rms_position_error);
  ctx.count("collisions", s_.collisions);
}

}  // namespace dfg::flight_log

DFG_NODE(dfg::flight_log::FlightLog, "flight_log")

#include "sim_backend.hpp"

#include <spdlog/logger.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "dfg_msg/control.hpp"
#include "dfg_msg/pose.hpp"
#include "dfg_msg/scalar.hpp"
#include "dfg_sim/frames.hpp"
#include "dfg_sim/scene_loader.hpp"
#include "paths.hpp"

namespace dfg::drone_source {

namespace {
constexpr double kGravity = 9.81;

std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t stream) {
  Rng r(seed ^ (stream * 0x9E3779B97F4A7C15ull));
  return r.next();
}

// Rotation vector of R (axis * angle).
Vec3 log_so3(const Mat3& R) {
  double c = std::clamp((R(0, 0) + R(1, 1) + R(2, 2) - 1) / 2, -1.0, 1.0);
  double th = std::acos(c);
  Vec3 w{R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1)};
  if (th < 1e-9) return w * 0.5;
  return w * (th / (2 * std::sin(th)));
}
}  // namespace

SimBackend::SimBackend(std::shared_ptr<const Scene> scene, const msg::CameraModel& camera,
                       const RenderSettings& render, const DynamicsParams& dyn,
                       const NavdataNoise& nav, const RawNoise& raw, const SimSettings& s,
                       const AltitudeSensorSettings& sonar)
    : scene_(std::move(scene)),
      s_(s),
      dyn_(dyn, scene_->start_position, scene_->start_yaw, mix_seed(s.seed, 1)),
      imu_(nav, raw, mix_seed(s.seed, 2)),
      sonar_(sonar, mix_seed(s.seed, 3)) {
  if (s_.fps > 0) renderer_ = std::make_unique<Renderer>(scene_, camera, render);
  const OperatorScript& op = scene_->op;
  switch (s_.operator_mode) {
    case SimSettings::OperatorMode::kScene:
      operator_on_ = op.present;
      direct_ = op.present && op.mode == OperatorScript::Mode::kDirect;
      break;
    case SimSettings::OperatorMode::kAssisted:
      operator_on_ = op.present;
      break;
    case SimSettings::OperatorMode::kDirect:
      operator_on_ = direct_ = op.present;
      break;
    case SimSettings::OperatorMode::kOff:
      break;
  }
  T_WS_ = camera_in_S(dyn_.grid_state()).inverse();
  notes_ = scene_->warnings;
}

Rigid SimBackend::camera_in_S(const DroneState& s) { return Rigid{s.R_SQ() * R_QC(), s.p}; }

void SimBackend::start(Context& ctx) {
  t0_ = ctx.now();
  for (const auto& n : notes_) ctx.log().warn("{}", n);
  ctx.log().info("simulating scene '{}' ({} objects){}", scene_->name, scene_->objects.size(),
                 operator_on_ ? (direct_ ? ", operator script flown directly"
                                         : ", operator script on operator_cmd")
                              : "");
  ctx.at("first", t0_);
  ctx.every("imu", std::max<Nanos>(1, from_seconds(1.0 / s_.imu_rate_hz)));
  if (renderer_) ctx.every("camera", std::max<Nanos>(1, from_seconds(1.0 / s_.fps)));
  if (s_.sonar_rate_hz > 0)
    ctx.every("sonar", std::max<Nanos>(1, from_seconds(1.0 / s_.sonar_rate_hz)));
  if (operator_on_)
    ctx.every("operator", std::max<Nanos>(1, from_seconds(1.0 / scene_->op.rate_hz)));
  double duration = s_.duration > 0 ? s_.duration : scene_->duration;
  if (duration > 0) ctx.at("end", t0_ + from_seconds(duration));
}

void SimBackend::advance(double t) {
  // hover when commands stop: the command ends at last_cmd + timeout, exactly
  if (have_cmd_ && !direct_ && t > last_cmd_t_ + s_.cmd_timeout) {
    dyn_.advance_to(last_cmd_t_ + s_.cmd_timeout);
    dyn_.set_command({});
    have_cmd_ = false;
  }
  dyn_.advance_to(t);
}

void SimBackend::process(Context& ctx) {
  const std::string_view trig = ctx.trigger();
  const double t = sim_time(ctx);
  if (trig == "cmd") {
    advance(t);
    on_cmd(ctx);
    return;
  }
  if (trig == "end") {
    ctx.log().info("scene '{}' ends after {:.1f} s of simulated time", scene_->name, t);
    ctx.finish();
    return;
  }
  advance(t);
  if (trig == "operator") {
    on_operator(ctx);
    return;
  }
  if (trig == "sonar") {  // the truth is published at the IMU's and camera's stamps only
    publish_height(ctx, dyn_.state_at(t));
    return;
  }
  DroneState st = dyn_.state_at(t);
  publish_truth(ctx, st);
  if (s_.stop_on_collision && in_contact_ && !dyn_.frozen()) {
    dyn_.freeze(t);
    st = dyn_.state_at(t);
  }
  if (trig == "imu" || trig == "first") publish_imu(ctx, st);
  if ((trig == "camera" || trig == "first") && renderer_) publish_image(ctx, st);
  if (trig == "first" && s_.sonar_rate_hz > 0) publish_height(ctx, st);
}

// A reading that is missing (out of range, no echo) is not published, as a real altimeter's
// driver would leave it out; it is counted.
void SimBackend::publish_height(Context& ctx, const DroneState& st) {
  const auto h = sonar_.measure(*scene_, st.p, st.R_SQ(), st.t);
  if (!h) {
    ctx.count("height_missing");
    return;
  }
  msg::Scalar m;
  m.stamp = ctx.now();
  m.value = *h;
  ctx.publish("height", m);
}

void SimBackend::on_cmd(Context& ctx) {
  auto c = ctx.input<msg::VelocityCommand>("cmd");
  if (!c) return;
  if (direct_) {
    ctx.count("cmd_ignored_direct_operator");
    if (!warned_cmd_ignored_) {
      ctx.log().warn(
          "cmd input ignored: the scene's operator script flies the drone directly "
          "(operator_mode)");
      warned_cmd_ignored_ = true;
    }
    return;
  }
  if (!std::isfinite(c->vx) || !std::isfinite(c->vy) || !std::isfinite(c->vz) ||
      !std::isfinite(c->yaw_rate)) {
    ctx.count("dropped_nan_command");
    ctx.log().warn("velocity command with NaN/inf dropped (stamp {})", c->stamp);
    return;
  }
  DroneCommand d{c->vx, c->vy, c->vz, c->yaw_rate};
  if (c->hover) d = {};
  if (c->action != msg::VelocityCommand::Action::kNone) {
    ctx.count("unsupported_action");
    if (!warned_action_) {
      ctx.log().warn(
          "take-off/land/emergency actions are not simulated (the drone starts airborne); it "
          "hovers");
      warned_action_ = true;
    }
    d = {};
  }
  dyn_.set_command(d);
  have_cmd_ = true;
  last_cmd_t_ = sim_time(ctx);
}

void SimBackend::on_operator(Context& ctx) {
  const double t = sim_time(ctx);
  const OperatorCommand* oc = scene_->op.active(t);
  if (!oc) {
    if (direct_ && t >= scene_->op.end) dyn_.set_command({});
    return;
  }
  msg::VelocityCommand m;
  m.stamp = ctx.now();
  m.vx = oc->hover ? 0 : oc->vx;
  m.vy = oc->hover ? 0 : oc->vy;
  m.vz = oc->hover ? 0 : oc->vz;
  m.yaw_rate = oc->hover ? 0 : oc->yaw_rate;
  m.hover = oc->hover;
  if (direct_) dyn_.set_command({m.vx, m.vy, m.vz, m.yaw_rate});
  ctx.publish("operator_cmd", m);
}

void SimBackend::publish_imu(Context& ctx, const DroneState& st) {
  const Mat3 R_SQ = st.R_SQ();
  msg::Imu m;
  if (!s_.raw_imu) {
    Vec3 v_Q = R_SQ.transposed() * st.v;
    m = imu_.navdata(st.t, st.roll, st.pitch, st.yaw, v_Q);
  } else {
    // mean angular rate and specific force over the interval since the previous sample
    Vec3 gyro, accel;
    if (have_prev_imu_ && st.t > prev_imu_.t) {
      double dt = st.t - prev_imu_.t;
      gyro = log_so3(prev_imu_.R_SQ().transposed() * R_SQ) / dt;
      accel = R_SQ.transposed() * ((st.v - prev_imu_.v) / dt + Vec3{0, 0, kGravity});
    } else {
      accel = R_SQ.transposed() * Vec3{0, 0, kGravity};
    }
    m = imu_.raw(gyro, accel);
    Rigid T_CQ{R_QC().transposed(), Vec3{}};
    m.imu_to_camera = to_msg(T_CQ);
  }
  prev_imu_ = st;
  have_prev_imu_ = true;
  m.stamp = ctx.now();
  ctx.publish("imu", m);
}

void SimBackend::publish_truth(Context& ctx, const DroneState& st) {
  const Nanos stamp = ctx.now();
  // contact with anything (the ground included), clearance to obstacles
  Scene::Proximity any = scene_->nearest(st.p, st.t, false);
  bool contact = any.object >= 0 && any.distance - s_.body_radius <= 0;
  if (contact && !in_contact_) {
    ctx.count("collisions");
    ctx.log().warn("collision with '{}' at t = {:.3f} s",
                   scene_->objects[static_cast<std::size_t>(any.object)].name, st.t);
  }
  in_contact_ = contact;
  if (stamp == last_truth_stamp_) return;
  last_truth_stamp_ = stamp;

  Rigid T_WC = T_WS_ * camera_in_S(st);
  msg::Pose pose;
  pose.stamp = stamp;
  pose.T = to_msg(T_WC);
  pose.frame_id = "world";
  ctx.publish("ground_truth", pose);

  Scene::Proximity obs = scene_->nearest(st.p, st.t, true);
  msg::GroundTruthState g;
  g.stamp = stamp;
  g.collided = contact;
  g.obstacle = contact ? scene_->objects[static_cast<std::size_t>(any.object)].name : "";
  g.nearest_distance = obs.object >= 0 ? std::max(0.0, obs.distance - s_.body_radius)
                                       : std::numeric_limits<double>::infinity();
  g.nearest_obstacle =
      obs.object >= 0 ? scene_->objects[static_cast<std::size_t>(obs.object)].name : "";
  g.position_world = to_msg(T_WC.t);
  ctx.publish("truth_state", g);
}

void SimBackend::publish_image(Context& ctx, const DroneState& st) {
  msg::Image img;
  msg::Image depth;
  renderer_->render(camera_in_S(st), st.t, mix_seed(s_.seed, 1000 + frame_++), img,
                    s_.publish_depth ? &depth : nullptr);
  img.stamp = ctx.now();
  img.frame_id = "camera";
  if (s_.publish_depth) {
    depth.stamp = img.stamp;
    depth.frame_id = "camera";
  }
  ctx.publish("image", std::move(img));
  if (s_.publish_depth) ctx.publish("depth", std::move(depth));
}

std::unique_ptr<SimBackend> SimBackend::from_params(const Params& p, const std::string& graph_dir) {
  std::shared_ptr<Scene> scene;
  const std::string file = p.get<std::string>("scene");
  if (file.empty()) {
    const std::string share = share_dir();
    scene = std::make_shared<Scene>(
        load_scene_text(default_scene_text(), "(built-in default scene: graphs/scenes/pylons.yaml)",
                        share.empty() ? std::string() : share + "/scenes",
                        sim::SceneTextures::kOnDemand, {data_root(), share}));
  } else {
    std::vector<std::string> bases;
    if (!p.get<std::string>("base_dir").empty()) bases.push_back(p.get<std::string>("base_dir"));
    if (!graph_dir.empty()) bases.push_back(graph_dir);
    bases.push_back(".");
    bases.push_back(share_dir());  // the shipped scenes: "scenes/pylons.yaml"
    std::vector<std::string> tried;
    auto found = resolve_path(file, bases, tried);
    if (!found) {
      std::string list;
      for (const auto& t : tried) list += "\n  " + t;
      throw std::runtime_error("drone_source: scene file '" + file +
                               "' not found; looked at:" + list);
    }
    // Textures on demand: a long track's hundreds of printed posts would otherwise all be built
    // (5.6 MB each) at start; the renderer builds those in view (libs/sim texture_cache.hpp).
    scene = std::make_shared<Scene>(
        load_scene_file(*found, {data_root(), share_dir()}, sim::SceneTextures::kOnDemand));
  }

  msg::CameraModel cam;
  cam.width = p.get<int>("width");
  cam.height = p.get<int>("height");
  cam.fx = p.get<double>("fx");
  cam.fy = p.get<double>("fy");
  cam.cx = p.get<double>("cx") < 0 ? (cam.width - 1) / 2.0 : p.get<double>("cx");
  cam.cy = p.get<double>("cy") < 0 ? (cam.height - 1) / 2.0 : p.get<double>("cy");
  cam.k1 = p.get<double>("k1");
  cam.k2 = p.get<double>("k2");
  cam.p1 = p.get<double>("p1");
  cam.p2 = p.get<double>("p2");
  cam.k3 = p.get<double>("k3");

  RenderSettings rs;
  rs.encoding = p.get<std::string>("encoding") == "gray" ? msg::Image::Encoding::kGray8
                                                         : msg::Image::Encoding::kBgr8;
  rs.noise_std = p.get<double>("noise_std");
  rs.threads = p.get<int>("render_threads");

  DynamicsParams dp;
  dp.velocity_tau = p.get<double>("velocity_tau");
  dp.yaw_rate_tau = p.get<double>("yaw_rate_tau");
  dp.tilt_tau = p.get<double>("tilt_tau");
  dp.max_tilt = deg2rad(p.get<double>("max_tilt_deg"));
  dp.turbulence_velocity = p.get<double>("turbulence_velocity");
  dp.turbulence_yaw_rate = p.get<double>("turbulence_yaw_rate");
  dp.turbulence_time = p.get<double>("turbulence_time");
  dp.altitude_hold_tau = p.get<double>("altitude_hold_tau");
  dp.step = p.get<double>("physics_step");

  const NavdataNoise nav = navdata_noise_from(p);
  const RawNoise raw = raw_noise_from(p);

  SimSettings s;
  s.fps = p.get<double>("fps");
  s.imu_rate_hz = p.get<double>("imu_rate_hz");
  s.sonar_rate_hz = p.get<double>("sonar_rate_hz");
  s.raw_imu = p.get<std::string>("imu_kind") == "raw";
  s.publish_depth = p.get<bool>("publish_depth");
  s.cmd_timeout = p.get<double>("cmd_timeout");
  s.body_radius = p.get<double>("body_radius");
  s.duration = p.get<double>("duration");
  const std::string om = p.get<std::string>("operator_mode");
  s.operator_mode = om == "assisted" ? SimSettings::OperatorMode::kAssisted
                    : om == "direct" ? SimSettings::OperatorMode::kDirect
                    : om == "off"    ? SimSettings::OperatorMode::kOff
                                     : SimSettings::OperatorMode::kScene;
  s.stop_on_collision = p.get<std::string>("on_collision") == "stop";
  s.seed = static_cast<std::uint64_t>(p.get<std::int64_t>("seed"));
  AltitudeSensorSettings sonar;
  sonar.noise = p.get<double>("sonar_noise");
  sonar.min_range = p.get<double>("sonar_min_range");
  sonar.max_range = p.get<double>("sonar_max_range");
  sonar.dropout = p.get<double>("sonar_dropout");
  sonar.beam_half_angle = deg2rad(p.get<double>("sonar_beam_half_angle_deg"));
  return std::make_unique<SimBackend>(scene, cam, rs, dp, nav, raw, s, sonar);
}

}  // namespace dfg::drone_source

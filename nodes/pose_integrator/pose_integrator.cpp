#include "pose_integrator.hpp"

#include <cmath>

#include <spdlog/logger.h>

namespace dfg::pose_integrator {

namespace {
bool finite(const msg::Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

bool rotation_valid(const Eigen::Matrix3d& R) {
  return (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-4 &&
         R.determinant() > 0;
}
}  // namespace

// Far beyond any real sensor (consumer IMUs saturate at about 35 rad/s and 160 m/s^2, navdata
// angles are within +-pi), yet small enough that no sum of v*dt or a*dt^2 over int64 stamps
// reaches infinity.
constexpr double kMaxAngle = 100.0;        // rad (navdata rot_*)
constexpr double kMaxSpeed = 1000.0;       // m/s (navdata v_*)
constexpr double kMaxRate = 1000.0;        // rad/s (raw gyro)
constexpr double kMaxSpecificForce = 1e4;  // m/s^2 (raw accel)
constexpr double kMaxLeverArm = 1000.0;    // m (imu_to_camera.t)

bool imu_plausible(const msg::Imu& m) {
  auto within = [](double v, double lim) { return std::abs(v) <= lim; };
  auto within3 = [&](const msg::Vec3& v, double lim) {
    return within(v.x, lim) && within(v.y, lim) && within(v.z, lim);
  };
  if (m.kind == msg::Imu::Kind::kNavdata)
    return within(m.rot_x, kMaxAngle) && within(m.rot_y, kMaxAngle) && within(m.rot_z, kMaxAngle) &&
           within(m.v_x, kMaxSpeed) && within(m.v_y, kMaxSpeed) && within(m.v_z, kMaxSpeed);
  return within3(m.gyro, kMaxRate) && within3(m.accel, kMaxSpecificForce) &&
         within3(m.imu_to_camera.t, kMaxLeverArm);
}

Eigen::Vector3d up_in_first_camera(double rot_x, double rot_y) {
  // up in Q: R_SQ^T z_S = Rx^T Ry^T z_S (yaw leaves z alone); to C with eq. 3.1's axes
  // (x_C = -y_Q, y_C = -z_Q, z_C = x_Q)
  const double sr = std::sin(rot_x), cr = std::cos(rot_x), sp = std::sin(rot_y),
               cp = std::cos(rot_y);
  const Eigen::Vector3d up_q(-sp, sr * cp, cr * cp);
  return {-up_q.y(), -up_q.z(), up_q.x()};
}

bool imu_finite(const msg::Imu& m) {
  if (m.kind == msg::Imu::Kind::kNavdata)
    return std::isfinite(m.rot_x) && std::isfinite(m.rot_y) && std::isfinite(m.rot_z) &&
           std::isfinite(m.v_x) && std::isfinite(m.v_y) && std::isfinite(m.v_z);
  for (double r : m.imu_to_camera.R)
    if (!std::isfinite(r)) return false;
  return finite(m.gyro) && finite(m.accel) && finite(m.imu_to_camera.t);
}

void PoseIntegrator::declare(Contract& c) {
  c.doc(
      "Integrates IMU messages (navdata angles+velocities, or raw gyro+accel) to the camera "
      "pose in the world frame W = camera frame at start-up (thesis 3.2)");
  c.input<msg::Imu>("imu", "navdata (thesis kind) or raw IMU messages, stamps strictly increasing")
      .default_queue(1024);
  c.input<msg::Scalar>("height",
                       "optional: altitude (m) above the surface below (ar_drone2's, tello's or "
                       "the simulator's height), fused into the vertical position")
      .make_optional()
      .default_queue(64);
  c.output<msg::Pose>("pose", "camera pose in W at every accepted IMU message, stamp = IMU stamp");
  c.param("initial_offset", "angles",
          "navdata: how the start-up attitude is removed: 'angles' subtracts the initial angles "
          "(the thesis), 'rotation' uses R0^T*R (exact for a tilted start)")
      .one_of({"angles", "rotation"});
  c.param<double>("still_start_s", 0.0,
                  "navdata: the first seconds the drone is still (on the ground, or hovering): "
                  "W's attitude is the mean of their angles, and the pose the identity until "
                  "they end; 0: the first message's angles (the thesis)")
      .range(0.0, 600.0);
  c.param<double>("still_angle_std_max", 0.01,
                  "navdata: an angle's standard deviation (rad) over the still start above "
                  "which it is reported as moving")
      .range(0.0, 10.0);
  c.param<double>("static_duration_s", 2.0,
                  "raw: the first seconds the IMU is assumed still (gyro bias, gravity direction)")
      .range(0.01, 600.0);
  c.param<double>(
       "gravity_norm", 9.81,
       "raw: local gravity in m/s^2; 0 takes the measured norm of the static specific force")
      .range(0.0, 20.0);
  c.param<bool>(
      "estimate_bias", true,
      "raw: take the gyro bias (and the accelerometer bias along gravity) from the static "
      "window; false when the IMU data is already bias-compensated");
  c.param<double>("max_dt_s", 1.0,
                  "a gap between messages above this is counted and logged (still integrated)")
      .range(1e-6, 3600.0);
  c.param<double>(
       "static_gyro_std_max", 0.1,
       "raw: gyro standard deviation (rad/s) above which the static start is reported as moving")
      .range(0.0, 100.0);
  c.param<double>(
       "static_accel_std_max", 1.0,
       "raw: accel standard deviation (m/s^2) above which the static start is reported as moving")
      .range(0.0, 1000.0);
  c.param<double>("height_noise", 0.02, "height: std of a reading (m)").range(1e-4, 10);
  c.param<double>("height_velocity_noise", 0.05,
                  "height: white noise of the integrated vertical motion (m/sqrt(s))")
      .range(1e-6, 10);
  c.param<double>("height_bias_walk", 0.005,
                  "height: random walk of the vertical velocity bias (m/s/sqrt(s))")
      .range(0, 10);
  c.param<double>("height_initial_bias", 0.05,
                  "height: std of the vertical velocity bias before the first reading (m/s)")
      .range(0, 10);
  c.param<double>("height_step", 0.1,
                  "height: a change between two readings that the integrated vertical motion "
                  "does not explain by more than this (m) is a new surface below (a box flown "
                  "over), not a climb or a descent")
      .range(0.01, 100);
  c.param<double>("height_gate_sigma", 4.0,
                  "height: a reading whose innovation is beyond this many std is not fused")
      .range(1, 100);
  c.param<int>("height_reanchor_after", 3,
               "height: so many readings in a row beyond the gate are a new surface below")
      .range(1, 1000);
  c.param<double>("height_max_age_s", 0.5,
                  "height: a reading older than this behind the last IMU message is dropped")
      .range(0.001, 60);
  // The counters it raises with ctx.count (the README explains them): declared, so that a
  // test may read one that was not raised (yet) as 0, and a misspelt one fails.
  for (const char* name :
       {"dropped_bad_extrinsic", "dropped_duplicate_stamp", "dropped_implausible",
        "dropped_kind_mismatch", "dropped_nan", "dropped_out_of_order", "dropped_unknown_kind",
        "extrinsic_changed", "large_gap", "static_init_samples", "static_start_moving",
        "height_fused", "height_new_surface", "height_rejected", "height_before_pose",
        "dropped_height_nan", "dropped_height_implausible", "dropped_height_out_of_order",
        "dropped_height_stale"})
    c.counter(name);
  c.counter("still_start_moving");
}

PoseIntegrator::PoseIntegrator(const Params& p)
    : offset_(p.get<std::string>("initial_offset") == "rotation" ? InitialOffset::kRotation
                                                                 : InitialOffset::kAngles),
      static_duration_(p.get<double>("static_duration_s")),
      gravity_norm_(p.get<double>("gravity_norm")),
      estimate_bias_(p.get<bool>("estimate_bias")),
      max_dt_(p.get<double>("max_dt_s")),
      static_gyro_std_max_(p.get<double>("static_gyro_std_max")),
      static_accel_std_max_(p.get<double>("static_accel_std_max")),
      still_angle_std_max_(p.get<double>("still_angle_std_max")),
      navdata_(offset_, from_seconds(p.get<double>("still_start_s"))),
      altitude_([&p] {
        AltitudeFilterSettings a;
        a.height_noise = p.get<double>("height_noise");
        a.velocity_noise = p.get<double>("height_velocity_noise");
        a.bias_walk = p.get<double>("height_bias_walk");
        a.initial_bias = p.get<double>("height_initial_bias");
        a.step = p.get<double>("height_step");
        a.gate_sigma = p.get<double>("height_gate_sigma");
        a.reanchor_after = p.get<int>("height_reanchor_after");
        return a;
      }()),
      height_max_age_(p.get<double>("height_max_age_s")) {}

void PoseIntegrator::on_height(Context& ctx, const msg::Scalar& h) {
  if (!std::isfinite(h.value)) {
    ctx.count("dropped_height_nan");
    ctx.log().warn("height reading at {} is NaN/Inf: dropped", h.stamp);
    return;
  }
  // 0 is a drone on the ground; below, or beyond any altimeter, it is corrupt
  if (h.value < 0 || h.value > 1000) {
    ctx.count("dropped_height_implausible");
    ctx.log().warn("height reading at {} of {} m: dropped", h.stamp, h.value);
    return;
  }
  if (have_height_ && h.stamp <= last_height_stamp_) {
    ctx.count("dropped_height_out_of_order");
    ctx.log().warn("height reading at {} is not newer than the last one ({}): dropped", h.stamp,
                   last_height_stamp_);
    return;
  }
  if (!have_up_) {  // before the first IMU message (or the raw static start): nothing to correct
    ctx.count("height_before_pose");
    return;
  }
  if (to_seconds(elapsed(h.stamp, last_pose_stamp_)) > height_max_age_) {
    ctx.count("dropped_height_stale");
    return;
  }
  have_height_ = true;
  last_height_stamp_ = h.stamp;
  const double before = altitude_.surface();
  switch (altitude_.update(h.value)) {
    case AltitudeFilter::Update::kFirst:
      ctx.log().info("first height reading {:.2f} m: the surface below is {:.2f} m along up in W",
                     h.value, altitude_.surface());
      ctx.count("height_fused");
      break;
    case AltitudeFilter::Update::kFused:
      ctx.count("height_fused");
      break;
    case AltitudeFilter::Update::kRejected:
      ctx.count("height_rejected");
      break;
    case AltitudeFilter::Update::kNewSurface:
      ctx.count("height_new_surface");
      ctx.count("height_fused");
      ctx.log().info(
          "height reading {:.2f} m at {} jumped: the surface below moved by {:+.2f} m (an object "
          "flown over or left); the altitude estimate is kept",
          h.value, h.stamp, altitude_.surface() - before);
      break;
  }
}

void PoseIntegrator::set_up(const Eigen::Vector3d& up, const Eigen::Vector3d& t) {
  have_up_ = true;
  up_ = up.normalized();
  last_t_ = t;
  altitude_.predict(up_.dot(t), 0);  // z starts where the integrator is
}

bool PoseIntegrator::accept(Context& ctx, const msg::Imu& imu) {
  if (imu.kind != msg::Imu::Kind::kNavdata && imu.kind != msg::Imu::Kind::kRaw) {
    ctx.count("dropped_unknown_kind");
    ctx.log().warn("IMU message at {} has unknown kind {}: dropped", imu.stamp,
                   static_cast<int>(imu.kind));
    return false;
  }
  if (!imu_finite(imu)) {
    ctx.count("dropped_nan");
    ctx.log().warn("IMU message at {} holds NaN/Inf: dropped", imu.stamp);
    return false;
  }
  if (!imu_plausible(imu)) {
    ctx.count("dropped_implausible");
    ctx.log().warn("IMU message at {} holds values beyond any IMU's range: dropped", imu.stamp);
    return false;
  }
  if (have_last_ && imu.stamp == last_stamp_) {
    ctx.count("dropped_duplicate_stamp");
    ctx.log().warn("IMU message at {} repeats the previous stamp: dropped", imu.stamp);
    return false;
  }
  if (have_last_ && imu.stamp < last_stamp_) {
    ctx.count("dropped_out_of_order");
    ctx.log().warn("IMU message at {} is older than the last one ({}): dropped", imu.stamp,
                   last_stamp_);
    return false;
  }
  if (kind_ && imu.kind != *kind_) {
    ctx.count("dropped_kind_mismatch");
    ctx.log().warn("IMU message at {} is of another kind than the first one: dropped", imu.stamp);
    return false;
  }
  if (imu.kind == msg::Imu::Kind::kRaw) {
    const Eigen::Matrix3d R =
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(imu.imu_to_camera.R.data());
    if (!rotation_valid(R)) {
      ctx.count("dropped_bad_extrinsic");
      ctx.log().warn("IMU message at {}: imu_to_camera.R is not a rotation: dropped", imu.stamp);
      return false;
    }
    if (strapdown_ && !(imu.imu_to_camera == extrinsic_)) {
      ctx.count("extrinsic_changed");
      ctx.log().warn(
          "IMU message at {}: imu_to_camera differs from the first message's; the first is kept",
          imu.stamp);
    }
  }
  return true;
}

void PoseIntegrator::process(Context& ctx) {
  if (auto h = ctx.input<msg::Scalar>("height")) on_height(ctx, *h);
  auto in = ctx.input<msg::Imu>("imu");
  if (!in) return;
  const msg::Imu& imu = *in;
  if (!accept(ctx, imu)) return;

  if (have_last_ && to_seconds(elapsed(last_stamp_, imu.stamp)) > max_dt_) {
    ctx.count("large_gap");
    ctx.log().warn("IMU gap of {:.3f} s before {} (max_dt_s {})",
                   to_seconds(elapsed(last_stamp_, imu.stamp)), imu.stamp, max_dt_);
  }
  have_last_ = true;
  last_stamp_ = imu.stamp;
  kind_ = imu.kind;

  if (imu.kind == msg::Imu::Kind::kNavdata) {
    navdata_.add({imu.stamp, imu.rot_x, imu.rot_y, imu.rot_z, imu.v_x, imu.v_y, imu.v_z});
    if (!have_up_ && navdata_.initialized()) {
      set_up(up_in_first_camera(navdata_.rot_x0(), navdata_.rot_y0()), navdata_.t());
      if (navdata_.still_samples() > 1) {
        ctx.log().info("still start: {} samples, W's attitude their mean (angle std {:.5f} rad)",
                       navdata_.still_samples(), navdata_.still_angle_std());
        if (navdata_.still_angle_std() > still_angle_std_max_) {
          ctx.count("still_start_moving");
          ctx.log().warn(
              "the still start was not still (angle std {:.4f} rad): W's attitude is off by "
              "about as much",
              navdata_.still_angle_std());
        }
      }
    }
    publish(ctx, imu.stamp, navdata_.R(), navdata_.t());
    return;
  }

  if (!strapdown_) {
    extrinsic_ = imu.imu_to_camera;
    const Eigen::Matrix3d R_ci =
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(imu.imu_to_camera.R.data());
    const Eigen::Vector3d t_ci(imu.imu_to_camera.t.x, imu.imu_to_camera.t.y, imu.imu_to_camera.t.z);
    strapdown_ = std::make_unique<StrapdownIntegrator>(static_duration_, gravity_norm_, R_ci, t_ci,
                                                       estimate_bias_);
  }
  RawSample s;
  s.stamp = imu.stamp;
  s.gyro = {imu.gyro.x, imu.gyro.y, imu.gyro.z};
  s.accel = {imu.accel.x, imu.accel.y, imu.accel.z};
  if (!strapdown_->initialized()) ctx.count("static_init_samples");
  if (strapdown_->add(s)) {
    const StaticStartStats& st = strapdown_->static_stats();
    ctx.log().info(
        "static start: {} samples over {:.2f} s, gyro bias ({:.5f} {:.5f} {:.5f}) rad/s, accel "
        "bias "
        "along gravity {:.4f} m/s^2, gravity in W ({:.3f} {:.3f} {:.3f})",
        st.samples, st.duration, st.gyro_bias.x(), st.gyro_bias.y(), st.gyro_bias.z(),
        st.accel_bias.norm(), st.gravity_w.x(), st.gravity_w.y(), st.gravity_w.z());
    set_up(-st.gravity_w, strapdown_->t_wc());
    if (st.gyro_std > static_gyro_std_max_ || st.accel_std > static_accel_std_max_) {
      ctx.count("static_start_moving");
      ctx.log().warn(
          "the static start was not still (gyro std {:.4f} rad/s, accel std {:.4f} m/s^2): "
          "bias and gravity are unreliable",
          st.gyro_std, st.accel_std);
    }
  }
  // While the static window is collected the camera is by assumption at the origin of W.
  publish(ctx, imu.stamp, strapdown_->R_wc(), strapdown_->t_wc());
}

void PoseIntegrator::publish(Context& ctx, Nanos stamp, const Eigen::Matrix3d& R,
                             const Eigen::Vector3d& t_integrated) {
  Eigen::Vector3d t = t_integrated;
  if (have_up_) {
    const double dt =
        have_pose_stamp_ ? std::max(0.0, to_seconds(elapsed(last_pose_stamp_, stamp))) : 0.0;
    altitude_.predict(up_.dot(t_integrated - last_t_), dt);
    last_t_ = t_integrated;
    // without readings the pose is the integrator's, bit for bit
    if (altitude_.has_reading()) t += up_ * (altitude_.z() - up_.dot(t_integrated));
  }
  last_pose_stamp_ = stamp;
  have_pose_stamp_ = true;
  msg::Pose out;
  out.stamp = stamp;
  Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(out.T.R.data()) = R;
  out.T.t = {t.x(), t.y(), t.z()};
  ctx.publish("pose", std::move(out));
}

}  // namespace dfg::pose_integrator

DFG_NODE(dfg::pose_integrator::PoseIntegrator, "pose_integrator")

#include "dfg_sim/imu_model.hpp"

#include <algorithm>
#include <cmath>

namespace dfg::sim {

ImuModel::ImuModel(const NavdataNoise& nav, const RawNoise& raw, std::uint64_t seed)
    : nav_(nav), raw_(raw), rng_(seed) {
  vbias_ = {nav_.velocity_bias * rng_.normal(), nav_.velocity_bias * rng_.normal(),
            nav_.velocity_bias * rng_.normal()};
  gbias_ = {raw_.gyro_bias * rng_.normal(), raw_.gyro_bias * rng_.normal(),
            raw_.gyro_bias * rng_.normal()};
  abias_ = {raw_.accel_bias * rng_.normal(), raw_.accel_bias * rng_.normal(),
            raw_.accel_bias * rng_.normal()};
}

msg::Imu ImuModel::navdata(double t, double rot_x, double rot_y, double rot_z, const Vec3& v_Q) {
  double dt = started_ ? std::max(0.0, t - last_t_) : 0.0;
  started_ = true;
  last_t_ = t;
  if (dt > 0) {
    double sq = std::sqrt(dt);
    vbias_ += Vec3{nav_.velocity_bias_walk * sq * rng_.normal(),
                   nav_.velocity_bias_walk * sq * rng_.normal(),
                   nav_.velocity_bias_walk * sq * rng_.normal()};
    yaw_bias_ += nav_.yaw_bias_walk * sq * rng_.normal();
  }
  msg::Imu m;
  m.kind = msg::Imu::Kind::kNavdata;
  m.rot_x = wrap_pi(rot_x + nav_.angle_noise * rng_.normal());
  m.rot_y = std::clamp(rot_y + nav_.angle_noise * rng_.normal(), -kPi / 2, kPi / 2);
  m.rot_z = wrap_pi(rot_z + yaw_bias_ + nav_.angle_noise * rng_.normal());
  m.v_x = v_Q.x + vbias_.x + nav_.velocity_noise * rng_.normal();
  m.v_y = v_Q.y + vbias_.y + nav_.velocity_noise * rng_.normal();
  m.v_z = v_Q.z + vbias_.z + nav_.velocity_noise * rng_.normal();
  return m;
}

msg::Imu ImuModel::raw(const Vec3& gyro, const Vec3& accel) {
  msg::Imu m;
  m.kind = msg::Imu::Kind::kRaw;
  m.gyro = {gyro.x + gbias_.x + raw_.gyro_noise * rng_.normal(),
            gyro.y + gbias_.y + raw_.gyro_noise * rng_.normal(),
            gyro.z + gbias_.z + raw_.gyro_noise * rng_.normal()};
  m.accel = {accel.x + abias_.x + raw_.accel_noise * rng_.normal(),
             accel.y + abias_.y + raw_.accel_noise * rng_.normal(),
             accel.z + abias_.z + raw_.accel_noise * rng_.normal()};
  return m;
}

NavdataNoise navdata_noise_from(const Params& p) {
  NavdataNoise nav;
  nav.velocity_noise = p.get<double>("navdata_velocity_noise");
  nav.velocity_bias = p.get<double>("navdata_velocity_bias");
  nav.velocity_bias_walk = p.get<double>("navdata_velocity_bias_walk");
  nav.angle_noise = p.get<double>("navdata_angle_noise");
  nav.yaw_bias_walk = p.get<double>("navdata_yaw_bias_walk");
  return nav;
}

RawNoise raw_noise_from(const Params& p) {
  RawNoise raw;
  raw.gyro_noise = p.get<double>("raw_gyro_noise");
  raw.gyro_bias = p.get<double>("raw_gyro_bias");
  raw.accel_noise = p.get<double>("raw_accel_noise");
  raw.accel_bias = p.get<double>("raw_accel_bias");
  return raw;
}

}  // namespace dfg::sim

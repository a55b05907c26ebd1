#pragma once
// The closed-loop flight simulator behind drone_source's `backend: sim`: scene, renderer,
// dynamics, IMU model and altimeter driven by the node's timers (camera at fps, IMU at
// imu_rate_hz, altimeter at sonar_rate_hz, the scripted operator at its rate), with velocity
// commands from the `cmd` input.
#include <memory>
#include <string>
#include <vector>

#include "backend.hpp"
#include "dfg/value.hpp"
#include "dfg_sim/dynamics.hpp"
#include "dfg_sim/imu_model.hpp"
#include "dfg_sim/renderer.hpp"
#include "dfg_sim/scene.hpp"

namespace dfg::drone_source {

struct SimSettings {
  double fps = 10;
  double imu_rate_hz = 170;
  double sonar_rate_hz = 25;  ///< the altimeter's readings on `height`; 0: none
  bool raw_imu = false;
  bool publish_depth = false;
  double cmd_timeout = 0.5;
  double body_radius = 0.25;
  double duration = 0;  ///< s; 0: the scene's
  enum class OperatorMode { kScene, kAssisted, kDirect, kOff } operator_mode = OperatorMode::kScene;
  bool stop_on_collision = false;
  std::uint64_t seed = 1;
};

class SimBackend final : public Backend {
 public:
  SimBackend(std::shared_ptr<const Scene> scene, const msg::CameraModel& camera,
             const RenderSettings& render, const DynamicsParams& dyn, const NavdataNoise& nav,
             const RawNoise& raw, const SimSettings& s, const AltitudeSensorSettings& sonar = {});
  /// From the node's parameters (resolves and loads the scene file; throws on errors).
  /// `graph_dir`: the graph file's folder (NodeEnv), where a relative scene file is looked up
  /// after `base_dir`.
  static std::unique_ptr<SimBackend> from_params(const Params& p, const std::string& graph_dir);

  void start(Context& ctx) override;
  void process(Context& ctx) override;

  const Scene& scene() const { return *scene_; }
  /// The camera pose in S for a drone state (camera at the centre of gravity, turned by R_QC).
  static Rigid camera_in_S(const DroneState& s);

 private:
  double sim_time(const Context& ctx) const { return to_seconds(ctx.now() - t0_); }
  void advance(double t);
  void publish_imu(Context& ctx, const DroneState& st);
  void publish_truth(Context& ctx, const DroneState& st);
  void publish_image(Context& ctx, const DroneState& st);
  void publish_height(Context& ctx, const DroneState& st);
  void on_cmd(Context& ctx);
  void on_operator(Context& ctx);

  std::shared_ptr<const Scene> scene_;
  std::unique_ptr<Renderer> renderer_;
  SimSettings s_;
  Dynamics dyn_;
  ImuModel imu_;
  AltitudeSensor sonar_;
  bool direct_ = false, operator_on_ = false;
  Nanos t0_ = 0;
  Rigid T_WS_;  // S -> W
  bool have_cmd_ = false;
  double last_cmd_t_ = 0;
  Nanos last_truth_stamp_ = -1;
  bool in_contact_ = false;
  std::uint64_t frame_ = 0;
  bool have_prev_imu_ = false;
  DroneState prev_imu_;
  bool warned_cmd_ignored_ = false, warned_action_ = false;
  std::vector<std::string> notes_;
};

}  // namespace dfg::drone_source

#include "drone_source.hpp"

#include "dataset_backend.hpp"
#include "dfg_msg/control.hpp"
#include "dfg_msg/image.hpp"
#include "dfg_msg/imu.hpp"
#include "dfg_msg/pose.hpp"
#include "dfg_msg/scalar.hpp"
#include "sim_backend.hpp"

namespace dfg::drone_source {

void DroneSource::declare(Contract& c) {
  c.doc(
       "Camera frames, IMU navdata and ground truth from a closed-loop flight simulator (default) "
       "or a "
       "EuRoC / TUM RGB-D dataset replay (thesis 3.2, 6.1)")
      .source();
  c.input<msg::VelocityCommand>("cmd",
                                "velocity command in Q (the controller's output; sim only), "
                                "held until cmd_timeout, then the drone hovers")
      .make_optional()
      .default_queue(4);
  c.output<msg::Image>("image",
                       "camera frame (sim: rendered, BGR8 or GRAY8; dataset: the recorded file)");
  c.output<msg::Image>(
      "depth", "sim only, when publish_depth: z-depth in m (kDepth32F, 0 where nothing is hit)");
  c.output<msg::Imu>("imu",
                     "navdata (rot_x/y/z, v_x/y/z in Q; for EuRoC derived from the ground truth) "
                     "or raw gyro/accel");
  c.output<msg::Scalar>("height",
                        "sim only: altitude (m) above whatever is below the drone (floor or an "
                        "object), from the simulated ultrasonic altimeter at sonar_rate_hz; a "
                        "missing reading is not published (as ar_drone2's and tello's height)");
  c.output<msg::Pose>("ground_truth", "true camera pose in W (the camera frame at start-up)");
  c.output<msg::GroundTruthState>(
      "truth_state", "sim only: collision flag + obstacle name, clearance to the nearest obstacle");
  c.output<msg::VelocityCommand>(
      "operator_cmd", "sim only: the scene's scripted operator commands (assisted flights)");

  c.param("backend", "sim", "sim: the flight simulator; dataset: replay a recorded folder")
      .one_of({"sim", "dataset"});
  c.param<std::int64_t>("seed", 1,
                        "seed of every random process (turbulence, IMU noise, image noise)")
      .range(0, 1e15);
  c.param(
      "base_dir", "",
      "folder relative scene/dataset paths resolve against first (e.g. the graph file's folder)");
  c.param("imu_kind", "navdata",
          "navdata: AR.Drone-like angles + velocity; raw: gyro + accelerometer")
      .one_of({"navdata", "raw"});
  c.param("encoding", "auto", "image encoding: auto (sim: bgr; dataset: as recorded), gray or bgr")
      .one_of({"auto", "gray", "bgr"});
  // navdata noise
  c.param<double>("navdata_velocity_noise", 0.02, "m/s, white noise on v_x/y/z").range(0, 10);
  c.param<double>("navdata_velocity_bias", 0.008,
                  "m/s, std of the initial velocity bias (per axis)")
      .range(0, 10);
  c.param<double>("navdata_velocity_bias_walk", 0.0025,
                  "m/s/sqrt(s), random walk of the velocity bias")
      .range(0, 10);
  c.param<double>("navdata_angle_noise", 0.002, "rad, white noise on rot_x/y/z").range(0, 1);
  c.param<double>("navdata_yaw_bias_walk", 0.002, "rad/sqrt(s), random-walk drift of rot_z")
      .range(0, 1);
  c.param<double>("raw_gyro_noise", 0.003, "rad/s, white noise on the raw gyro (sim)").range(0, 10);
  c.param<double>("raw_gyro_bias", 0.002, "rad/s, std of the raw gyro's constant bias (sim)")
      .range(0, 10);
  c.param<double>("raw_accel_noise", 0.05, "m/s^2, white noise on the raw accelerometer (sim)")
      .range(0, 100);
  c.param<double>("raw_accel_bias", 0.03,
                  "m/s^2, std of the raw accelerometer's constant bias (sim)")
      .range(0, 100);

  // sim
  c.param("scene", "", "sim: scene file (YAML; '' = built-in graphs/scenes/pylons.yaml)");
  c.param<double>("fps", 10.0, "sim: camera frame rate (0: no camera)").range(0, 1000);
  c.param<int>("width", 640, "sim: image width (px)").range(16, 8192);
  c.param<int>("height", 360, "sim: image height (px)").range(16, 8192);
  c.param<double>("fx", 565.0, "sim: focal length x (px)").range(1, 1e5);
  c.param<double>("fy", 565.0, "sim: focal length y (px)").range(1, 1e5);
  c.param<double>("cx", -1.0, "sim: principal point x (px; -1: image centre)").range(-1, 1e5);
  c.param<double>("cy", -1.0, "sim: principal point y (px; -1: image centre)").range(-1, 1e5);
  c.param<double>("k1", -0.25, "sim: radial distortion k1").range(-10, 10);
  c.param<double>("k2", 0.06, "sim: radial distortion k2").range(-10, 10);
  c.param<double>("p1", 0.0005, "sim: tangential distortion p1").range(-1, 1);
  c.param<double>("p2", -0.0003, "sim: tangential distortion p2").range(-1, 1);
  c.param<double>("k3", 0.0, "sim: radial distortion k3").range(-10, 10);
  c.param<double>("noise_std", 2.0, "sim: image sensor noise (grey levels, std)").range(0, 100);
  c.param<bool>("publish_depth", false, "sim: also publish the depth image");
  c.param<int>("render_threads", 0,
               "sim: threads that render a frame (0: one per core, at most 8; the frame is the "
               "same for any number)")
      .range(0, 64);
  c.param<double>("imu_rate_hz", 170.0, "sim: IMU message rate").range(1, 10000);
  c.param<double>("sonar_rate_hz", 25.0, "sim: altimeter readings per second (0: none)")
      .range(0, 1000);
  c.param<double>("sonar_noise", 0.02, "sim: altimeter white noise (m, std)").range(0, 10);
  c.param<double>("sonar_min_range", 0.25, "sim: altimeter's nearest echo (m)").range(0, 100);
  c.param<double>("sonar_max_range", 6.0, "sim: altimeter's farthest echo (m)").range(0.01, 100);
  c.param<double>("sonar_dropout", 0.02, "sim: probability that a reading in range is missing")
      .range(0, 1);
  c.param<double>("sonar_beam_half_angle_deg", 11.5,
                  "sim: half-angle of the altimeter's beam; the nearest echo in it wins (0: a ray)")
      .range(0, 60);
  c.param<double>("velocity_tau", 0.4,
                  "sim: time constant of the velocity response to commands (s)")
      .range(0, 10);
  c.param<double>("yaw_rate_tau", 0.25, "sim: time constant of the yaw-rate response (s)")
      .range(0, 10);
  c.param<double>("tilt_tau", 0.15, "sim: time constant of roll/pitch (s)").range(0, 10);
  c.param<double>("max_tilt_deg", 20.0, "sim: largest roll/pitch").range(0, 60);
  c.param<double>("turbulence_velocity", 0.03,
                  "sim: gusts, std of the velocity disturbance per axis (m/s)")
      .range(0, 10);
  c.param<double>("turbulence_yaw_rate", 0.01, "sim: std of the yaw-rate disturbance (rad/s)")
      .range(0, 10);
  c.param<double>("turbulence_time", 1.0, "sim: correlation time of the disturbances (s)")
      .range(0.001, 1000);
  c.param<double>("altitude_hold_tau", 0.0,
                  "sim: the drone's altitude loop (AR.Drone: ultrasonic sensors) takes the gusts' "
                  "vertical drift back with this time constant (s); 0: no hold, the drift adds up")
      .range(0, 1000);
  c.param<double>("physics_step", 0.001, "sim: integration step (s)").range(1e-5, 0.1);
  c.param<double>("cmd_timeout", 0.5, "sim: hover when no command came for this long (s)")
      .range(0.001, 1e6);
  c.param<double>("body_radius", 0.25, "sim: radius of the drone's body sphere for collisions (m)")
      .range(0.01, 5);
  c.param<double>(
       "duration", 0.0,
       "sim: simulated seconds before the source finishes (0: the scene's; 0 there: never)")
      .range(0, 1e9);
  c.param("operator_mode", "scene",
          "sim: scripted operator: scene (as the scene file says), assisted (publish on "
          "operator_cmd only), "
          "direct (the simulator flies it, cmd ignored), off")
      .one_of({"scene", "assisted", "direct", "off"});
  c.param("on_collision", "continue",
          "sim: continue (fly on, flagged) or stop (the drone stays where it hit)")
      .one_of({"continue", "stop"});

  // dataset
  c.param("dataset", "",
          "dataset: folder (EuRoC: contains mav0/; TUM: rgb.txt or rgb/); relative to base_dir, "
          "the working directory, then $DFG_DATA or the installation's share/dfg/data");
  c.param("dataset_format", "auto", "dataset: auto, euroc or tum").one_of({"auto", "euroc", "tum"});
  c.param("euroc_camera", "cam0", "dataset: EuRoC camera folder").one_of({"cam0", "cam1"});
  c.param("ground_truth_file", "",
          "dataset: ground-truth file relative to the folder ('' = look for one)");
  c.param<std::vector<double>>("tum_intrinsics", {},
                               "dataset: TUM fx, fy, cx, cy (required for a TUM folder, which "
                               "does not say them; TUM's freiburg3: [535.4, 539.2, 320.1, 247.6])");
  c.param<std::vector<double>>("tum_distortion", {0, 0, 0, 0, 0},
                               "dataset: TUM k1, k2, p1, p2, k3");
  c.param("replay_span", "all", "dataset: all streams in full, or only [first image, last image]")
      .one_of({"all", "images"});
  c.param("replay_clock", "auto",
          "dataset: stamps (timers at the recorded stamps: as fast as possible under the "
          "deterministic clock), "
          "now (start now, at replay_speed), auto (stamps when the clock is before the recording, "
          "else now)")
      .one_of({"auto", "stamps", "now"});
  c.param<double>("replay_speed", 1.0, "dataset: speed factor of a replay on the wall clock")
      .range(0.001, 1000);
  c.param("progress", "auto", "dataset: progress bar on stderr (auto: when it is a terminal)")
      .one_of({"auto", "on", "off"});
  // The counters it raises with ctx.count (the README explains them): declared, so that a
  // test may read one that was not raised (yet) as 0, and a misspelt one fails.
  for (const char* name : {"cmd_ignored_direct_operator", "collisions", "dropped_nan_command",
                           "height_missing", "dropped_out_of_order_rows",
                           "dropped_unreadable_image", "image_size_differs_from_calibration",
                           "missing_images", "navdata_outside_ground_truth", "unsupported_action"})
    c.counter(name);
}

DroneSource::DroneSource(const Params& p, const NodeEnv& env) {
  if (p.get<std::string>("backend") == "dataset")
    backend_ = DatasetBackend::from_params(p, env.graph_dir());
  else
    backend_ = SimBackend::from_params(p, env.graph_dir());
}

void DroneSource::start(Context& ctx) { backend_->start(ctx); }
void DroneSource::process(Context& ctx) { backend_->process(ctx); }

}  // namespace dfg::drone_source

DFG_NODE(dfg::drone_source::DroneSource, "drone_source")

#pragma once
// What drone_source delegates to: the simulator or the dataset replay. Both run on timers of
// the node's Context (ctx.every / ctx.at), so they follow the deterministic clock and wall time.
#include "dfg/context.hpp"
#include "dfg_datasets/euroc.hpp"
#include "dfg_datasets/recording.hpp"
#include "dfg_datasets/tum.hpp"
#include "dfg_sim/altitude_sensor.hpp"
#include "dfg_sim/dynamics.hpp"
#include "dfg_sim/frames.hpp"
#include "dfg_sim/imu_model.hpp"
#include "dfg_sim/renderer.hpp"
#include "dfg_sim/scene_loader.hpp"

namespace dfg::drone_source {

// The simulator (libs/sim), the dataset readers (libs/datasets) and the geometry they share, as
// this node uses them.
using datasets::ImageRecord;
using datasets::ImuRecord;
using datasets::load_euroc;
using datasets::load_tum;
using datasets::Recording;
using datasets::StampedPose;
using geometry::deg2rad;
using geometry::Mat3;
using geometry::Rigid;
using geometry::rot_x;
using geometry::rot_y;
using geometry::rot_z;
using geometry::to_matrix;
using geometry::Vec3;
using sim::AltitudeSensor;
using sim::AltitudeSensorSettings;
using sim::CameraModel;
using sim::default_scene_text;
using sim::DroneCommand;
using sim::DroneState;
using sim::Dynamics;
using sim::DynamicsParams;
using sim::euler_zyx;
using sim::EulerZYX;
using sim::ImuModel;
using sim::load_scene_file;
using sim::load_scene_text;
using sim::navdata_noise_from;
using sim::NavdataNoise;
using sim::OperatorCommand;
using sim::OperatorScript;
using sim::R_QC;
using sim::raw_noise_from;
using sim::RawNoise;
using sim::Renderer;
using sim::RenderSettings;
using sim::Rng;
using sim::Scene;
using sim::SceneError;
using sim::to_msg;

class Backend {
 public:
  virtual ~Backend() = default;
  virtual void start(Context& ctx) = 0;
  virtual void process(Context& ctx) = 0;
};

}  // namespace dfg::drone_source

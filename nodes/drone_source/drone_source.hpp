#pragma once
// drone_source: camera frames, IMU messages and ground truth, from a closed-loop flight simulator
// (backend: sim, the default) or a recorded dataset (backend: dataset, EuRoC MAV or TUM RGB-D).
// Thesis 3.2 and 6.1: it stands in for the Parrot AR.Drone 2.0 (front camera 640x360 at 10 fps,
// navdata at about 170 Hz, body-frame velocity commands).
#include <memory>

#include "backend.hpp"
#include "dfg/node.hpp"
#include "dfg/node_env.hpp"

namespace dfg::drone_source {

class DroneSource final : public Node {
 public:
  static void declare(Contract& c);
  DroneSource(const Params& p, const NodeEnv& env);
  void start(Context& ctx) override;
  void process(Context& ctx) override;

  Backend& backend() { return *backend_; }

 private:
  std::unique_ptr<Backend> backend_;
};

}  // namespace dfg::drone_source

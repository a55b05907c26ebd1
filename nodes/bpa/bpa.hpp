#pragma once
#include <string>

#include "dfg/node.hpp"
#include "dfg_msg/vision.hpp"

namespace dfg::bpa {

/// Node "bpa": ball-pivoting densification of a sparse point cloud (thesis 4.2.3).
class Bpa final : public Node {
 public:
  static void declare(Contract& c);
  explicit Bpa(const Params& p);
  void process(Context& ctx) override;

 private:
  double rho_, spacing_;
  std::int64_t max_samples_;
  bool use_viewpoints_;
  std::string ply_dir_;
};

}  // namespace dfg::bpa

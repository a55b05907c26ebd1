#pragma once
#include <cstdio>
#include <string>

#include "dfg/node.hpp"
#include "dfg_msg/scalar.hpp"

namespace dfg::demo {

/// A sink: logs values, and writes "stamp seq value" lines to a file when `file` is set.
class Printer final : public Node {
 public:
  static void declare(Contract& c);
  explicit Printer(const Params& p);
  ~Printer() override;
  void start(Context& ctx) override;
  void process(Context& ctx) override;
  void stop(Context& ctx) override;

 private:
  std::int64_t every_, seen_ = 0;
  std::string path_;
  std::FILE* file_ = nullptr;
};

}  // namespace dfg::demo

#include "printer.hpp"

#include <spdlog/logger.h>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace dfg::demo {

void Printer::declare(Contract& c) {
  c.doc("Sink: logs every n-th value; optionally writes 'stamp seq value' lines to a file");
  c.input<msg::Scalar>("in").default_queue(64);
  c.param<int>("every", 1, "log one value in this many (0: never log)").at_least(0);
  c.param<std::string>("file", "", "file to write every value to ('' for none)");
}

Printer::Printer(const Params& p)
    : every_(p.get<std::int64_t>("every")), path_(p.get<std::string>("file")) {}

Printer::~Printer() {
  if (file_) std::fclose(file_);
}

void Printer::start(Context&) {
  if (path_.empty()) return;
  file_ = std::fopen(path_.c_str(), "w");
  if (!file_) throw std::runtime_error("cannot write '" + path_ + "': " + std::strerror(errno));
}

void Printer::process(Context& ctx) {
  auto in = ctx.input<msg::Scalar>("in");
  ++seen_;
  if (every_ > 0 && seen_ % every_ == 0)
    ctx.log().info("stamp {:.3f} s  seq {}  value {}", to_seconds(in->stamp), in->seq, in->value);
  if (file_)
    std::fprintf(file_, "%lld %llu %.17g\n", static_cast<long long>(in->stamp),
                 static_cast<unsigned long long>(in->seq), in->value);
}

void Printer::stop(Context& ctx) {
  if (file_) {
    std::fclose(file_);
    file_ = nullptr;
  }
  ctx.log().info("received {} values", seen_);
}

}  // namespace dfg::demo

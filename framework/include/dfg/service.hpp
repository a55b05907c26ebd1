#pragma once
// The result of a service call: a reply, or the reason there is none.
#include <memory>
#include <string>

namespace dfg {

enum class CallStatus {
  kOk,
  kTimeout,      ///< no reply within the caller's timeout (server busy, slow, or gone)
  kUnavailable,  ///< no server is wired or reachable
  kServerError,  ///< the server's handler threw; `error` has its text
};
const char* to_string(CallStatus s);

template <class Reply>
struct CallResult {
  CallStatus status = CallStatus::kUnavailable;
  std::shared_ptr<const Reply> reply;  ///< set when status == kOk
  std::string error;                   ///< human-readable reason otherwise

  bool ok() const { return status == CallStatus::kOk; }
  explicit operator bool() const { return ok(); }
  const Reply& operator*() const { return *reply; }
  const Reply* operator->() const { return reply.get(); }
};

}  // namespace dfg

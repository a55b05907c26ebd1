#pragma once
// Services across hosts: a request topic and a reply topic per service ("dfg/<server>/<service>/
// request" and ".../reply"), both of the envelope type TCall { CallHeader call; T body; }. A
// client stamps each request with its id (its request writer's GUID) and a call id, and waits
// for the reply with that pair up to its timeout; late replies are dropped and counted.
#include <dds/dds.h>

#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include "dfg/dds/codec.hpp"
#include "dfg/dds/endpoint.hpp"
#include "dfg/dds/participant.hpp"
#include "dfg/service.hpp"

namespace dfg::dds {

std::string service_topic(const std::string& server_node, const std::string& service,
                          const char* kind);

class ServiceClient {
 public:
  ServiceClient(Participant& p, const std::string& server_node, const std::string& service,
                const Codec& request, const Codec& reply, Stats* stats);
  ~ServiceClient();
  ServiceClient(const ServiceClient&) = delete;
  ServiceClient& operator=(const ServiceClient&) = delete;

  /// Sends the request and blocks until its reply or `timeout` (-> kTimeout).
  CallResult<Message> call(const MessagePtr& request, Nanos timeout);
  int servers() const { return matched_.load(); }

 private:
  struct Pending {
    bool done = false;
    CallResult<Message> result;
  };
  static void on_reply(dds_entity_t, void*);
  static void on_matched(dds_entity_t, const dds_publication_matched_status_t, void*);
  std::string request_topic_, reply_topic_;
  const Codec* request_;
  const Codec* reply_;
  Stats* stats_;
  dds_entity_t writer_ = 0, reader_ = 0;
  unsigned char id_[16] = {};
  std::atomic<int> matched_{0};
  std::mutex mu_;
  std::condition_variable cv_;
  std::uint64_t next_call_ = 0;
  std::map<std::uint64_t, Pending*> pending_;
};

class ServiceServer {
 public:
  using Handler = std::function<CallResult<Message>(MessagePtr, Nanos)>;
  /// Requests are served one at a time on a thread of the server's own (never on Cyclone's
  /// receive thread), with `handler` (HostLink: Executor::call_service). While paused, requests
  /// are answered kUnavailable.
  ServiceServer(Participant& p, const std::string& server_node, const std::string& service,
                const Codec& request, const Codec& reply, Handler handler, Stats* stats,
                bool paused = false);
  ~ServiceServer();
  ServiceServer(const ServiceServer&) = delete;
  ServiceServer& operator=(const ServiceServer&) = delete;

  void resume() { paused_.store(false); }
  void pause() { paused_.store(true); }
  std::int64_t served() const { return served_.load(); }
  /// Matched remote clients (request writers) now, and ever.
  int matched() const { return matched_.load(); }
  std::int64_t ever_matched() const { return ever_matched_.load(); }

 private:
  struct Request {
    unsigned char client[16];
    std::uint64_t call_id;
    Nanos timeout;
    MessagePtr msg;
    std::string error;  // decode failure
  };
  static void on_request(dds_entity_t, void*);
  static void on_matched(dds_entity_t, const dds_subscription_matched_status_t, void*);
  void loop();
  void reply(const Request& r, const CallResult<Message>& result);
  std::string request_topic_, reply_topic_;
  const Codec* request_;
  const Codec* reply_;
  Handler handler_;
  Stats* stats_;
  dds_entity_t writer_ = 0, reader_ = 0;
  std::atomic<bool> paused_;
  std::atomic<std::int64_t> served_{0}, ever_matched_{0};
  std::atomic<int> matched_{0};
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<Request> queue_;
  bool stop_ = false;
  std::thread worker_;
};

}  // namespace dfg::dds

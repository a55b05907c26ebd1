#include "dfg/dds/service.hpp"

#include <spdlog/logger.h>

#include <chrono>
#include <cstring>

#include "dfg_common.h"

namespace dfg::dds {

std::string service_topic(const std::string& server_node, const std::string& service,
                          const char* kind) {
  return topic_name(server_node, service) + "/" + kind;
}

namespace {

TopicQos service_qos() {
  TopicQos q;
  q.reliable = true;
  q.depth = 64;
  q.max_blocking = from_millis(100);
  return q;
}

/// Writes an envelope: header fields, then the body encoded by `codec` (or its default message).
dds_return_t write_call(dds_entity_t writer, const Codec& codec, const unsigned char client[16],
                        std::uint64_t call_id, Nanos timeout, CallStatus status,
                        const std::string& error, const Message& body) {
  Arena arena;
  void* env = arena.alloc(codec.call_descriptor()->m_size);
  auto* h = static_cast<dfg_msg_CallHeader*>(env);
  std::memcpy(h->client, client, 16);
  h->call_id = call_id;
  h->timeout = timeout;
  h->status = static_cast<std::uint8_t>(status);
  h->error = const_cast<char*>(error.c_str());
  codec.encode(body, static_cast<char*>(env) + codec.call_body_offset(), arena);
  return dds_write(writer, env);
}

const Codec& need_call(const Codec& c) {
  if (!c.call_descriptor())
    throw std::invalid_argument("dds: type " + std::string(c.type_name()) +
                                " has no call envelope");
  return c;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Client

ServiceClient::ServiceClient(Participant& p, const std::string& server_node,
                             const std::string& service, const Codec& request, const Codec& reply,
                             Stats* stats)
    : request_topic_(service_topic(server_node, service, "request")),
      reply_topic_(service_topic(server_node, service, "reply")),
      request_(&need_call(request)),
      reply_(&need_call(reply)),
      stats_(stats) {
  dds_qos_t* q = make_qos(service_qos());
  dds_listener_t* wl = dds_create_listener(this);
  dds_lset_publication_matched(wl, &ServiceClient::on_matched);
  writer_ =
      dds_create_writer(p.publisher(), p.topic(request_topic_, request.call_descriptor()), q, wl);
  dds_delete_listener(wl);
  dds_listener_t* rl = dds_create_listener(this);
  dds_lset_data_available(rl, &ServiceClient::on_reply);
  reader_ =
      dds_create_reader(p.subscriber(), p.topic(reply_topic_, reply.call_descriptor()), q, rl);
  dds_delete_listener(rl);
  dds_delete_qos(q);
  if (writer_ < 0 || reader_ < 0)
    throw std::runtime_error("dds: cannot create the client endpoints of " + request_topic_ + ": " +
                             dds_strretcode(writer_ < 0 ? writer_ : reader_) +
                             security_hint(writer_ < 0 ? writer_ : reader_));
  dds_guid_t guid;
  check(dds_get_guid(writer_, &guid), "client id");
  std::memcpy(id_, guid.v, 16);
}

ServiceClient::~ServiceClient() {
  if (reader_ > 0) dds_delete(reader_);
  if (writer_ > 0) dds_delete(writer_);
}

void ServiceClient::on_matched(dds_entity_t, const dds_publication_matched_status_t s, void* arg) {
  auto* self = static_cast<ServiceClient*>(arg);
  {
    std::lock_guard<std::mutex> lock(self->mu_);
    self->matched_.store(static_cast<int>(s.current_count));
  }
  self->cv_.notify_all();
}

CallResult<Message> ServiceClient::call(const MessagePtr& request, Nanos timeout) {
  using Clock = std::chrono::steady_clock;
  auto deadline = Clock::now() + std::chrono::nanoseconds(std::max<Nanos>(timeout, 0));
  CallResult<Message> r;
  Pending slot;
  std::uint64_t id;
  std::unique_lock<std::mutex> lock(mu_);
  // A server is reachable once its request reader and its reply writer are matched with ours.
  auto reachable = [this] {
    dds_subscription_matched_status_t st;
    return matched_.load() > 0 &&
           dds_get_subscription_matched_status(reader_, &st) == DDS_RETCODE_OK &&
           st.current_count > 0;
  };
  while (!reachable()) {
    if (cv_.wait_until(lock, std::min(deadline, Clock::now() + std::chrono::milliseconds(10))) ==
            std::cv_status::timeout &&
        Clock::now() >= deadline) {
      r.status = CallStatus::kTimeout;
      r.error = "no server for '" + request_topic_ + "' discovered within the " +
                std::to_string(to_seconds(timeout)) + " s timeout";
      return r;
    }
  }
  id = ++next_call_;
  pending_[id] = &slot;
  lock.unlock();
  dds_return_t rc;
  try {
    rc = write_call(writer_, *request_, id_, id, timeout, CallStatus::kOk, "", *request);
  } catch (const std::exception& e) {
    rc = DDS_RETCODE_ERROR;
    if (stats_) stats_->count("dds_encode_failed/" + request_topic_, e.what());
  }
  lock.lock();
  if (rc < 0) {
    pending_.erase(id);
    r.status = CallStatus::kUnavailable;
    r.error = std::string("request not sent: ") + dds_strretcode(rc);
    return r;
  }
  cv_.wait_until(lock, deadline, [&] { return slot.done; });
  pending_.erase(id);
  if (slot.done) return std::move(slot.result);
  r.status = CallStatus::kTimeout;
  r.error = "no reply from '" + request_topic_ + "' within the " +
            std::to_string(to_seconds(timeout)) + " s timeout";
  return r;
}

void ServiceClient::on_reply(dds_entity_t reader, void* arg) {
  auto* self = static_cast<ServiceClient*>(arg);
  constexpr int kBatch = 8;
  void* samples[kBatch];
  dds_sample_info_t infos[kBatch];
  for (;;) {
    std::fill(std::begin(samples), std::end(samples), nullptr);
    int n = dds_take(reader, samples, infos, kBatch, kBatch);
    if (n <= 0) return;
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const auto* h = static_cast<const dfg_msg_CallHeader*>(samples[i]);
      if (std::memcmp(h->client, self->id_, 16) != 0) continue;  // another client's reply
      CallResult<Message> res;
      res.status = h->status <= 3 ? static_cast<CallStatus>(h->status) : CallStatus::kServerError;
      if (res.status == CallStatus::kOk) {
        try {
          res.reply = self->reply_->decode(static_cast<const char*>(samples[i]) +
                                           self->reply_->call_body_offset());
        } catch (const DecodeError& e) {
          if (self->stats_)
            self->stats_->count("dds_dropped_" + e.reason() + "/" + self->reply_topic_, e.what());
          res.status = CallStatus::kServerError;
          res.error = std::string("reply dropped: ") + e.what();
        }
      } else {
        res.error = h->error ? h->error : "";
      }
      std::lock_guard<std::mutex> lock(self->mu_);
      auto it = self->pending_.find(h->call_id);
      if (it == self->pending_.end()) {
        if (self->stats_)
          self->stats_->count("dds_late_replies/" + self->reply_topic_,
                              "reply after the client's timeout");
        continue;
      }
      it->second->result = std::move(res);
      it->second->done = true;
      self->cv_.notify_all();
    }
    dds_return_loan(reader, samples, n);
    if (n < kBatch) return;
  }
}

// ---------------------------------------------------------------------------------------------
// Server

ServiceServer::ServiceServer(Participant& p, const std::string& server_node,
                             const std::string& service, const Codec& request, const Codec& reply,
                             Handler handler, Stats* stats, bool paused)
    : request_topic_(service_topic(server_node, service, "request")),
      reply_topic_(service_topic(server_node, service, "reply")),
      request_(&need_call(request)),
      reply_(&need_call(reply)),
      handler_(std::move(handler)),
      stats_(stats),
      paused_(paused) {
  worker_ = std::thread([this] { loop(); });
  dds_qos_t* q = make_qos(service_qos());
  writer_ =
      dds_create_writer(p.publisher(), p.topic(reply_topic_, reply.call_descriptor()), q, nullptr);
  dds_listener_t* rl = dds_create_listener(this);
  dds_lset_data_available(rl, &ServiceServer::on_request);
  dds_lset_subscription_matched(rl, &ServiceServer::on_matched);
  reader_ =
      dds_create_reader(p.subscriber(), p.topic(request_topic_, request.call_descriptor()), q, rl);
  dds_delete_listener(rl);
  dds_delete_qos(q);
  if (writer_ < 0 || reader_ < 0) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      stop_ = true;
    }
    cv_.notify_all();
    worker_.join();
    throw std::runtime_error("dds: cannot create the server endpoints of " + request_topic_ + ": " +
                             dds_strretcode(writer_ < 0 ? writer_ : reader_) +
                             security_hint(writer_ < 0 ? writer_ : reader_));
  }
}

ServiceServer::~ServiceServer() {
  if (reader_ > 0) dds_delete(reader_);
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  worker_.join();
  if (writer_ > 0) {
    dds_wait_for_acks(writer_, from_millis(500));
    dds_delete(writer_);
  }
}

void ServiceServer::on_matched(dds_entity_t, const dds_subscription_matched_status_t s, void* arg) {
  auto* self = static_cast<ServiceServer*>(arg);
  self->matched_.store(static_cast<int>(s.current_count));
  self->ever_matched_.store(static_cast<std::int64_t>(s.total_count));
}

void ServiceServer::on_request(dds_entity_t reader, void* arg) {
  auto* self = static_cast<ServiceServer*>(arg);
  constexpr int kBatch = 8;
  void* samples[kBatch];
  dds_sample_info_t infos[kBatch];
  for (;;) {
    std::fill(std::begin(samples), std::end(samples), nullptr);
    int n = dds_take(reader, samples, infos, kBatch, kBatch);
    if (n <= 0) return;
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const auto* h = static_cast<const dfg_msg_CallHeader*>(samples[i]);
      Request r;
      std::memcpy(r.client, h->client, 16);
      r.call_id = h->call_id;
      r.timeout = h->timeout;
      try {
        r.msg = self->request_->decode(static_cast<const char*>(samples[i]) +
                                       self->request_->call_body_offset());
      } catch (const DecodeError& e) {
        if (self->stats_)
          self->stats_->count("dds_dropped_" + e.reason() + "/" + self->request_topic_, e.what());
        r.error = std::string("request dropped: ") + e.what();
      }
      {
        std::lock_guard<std::mutex> lock(self->mu_);
        self->queue_.push_back(std::move(r));
      }
      self->cv_.notify_one();
    }
    dds_return_loan(reader, samples, n);
    if (n < kBatch) return;
  }
}

void ServiceServer::loop() {
  for (;;) {
    Request r;
    {
      std::unique_lock<std::mutex> lock(mu_);
      cv_.wait(lock, [this] { return stop_ || !queue_.empty(); });
      if (stop_) return;
      r = std::move(queue_.front());
      queue_.pop_front();
    }
    CallResult<Message> res;
    if (!r.error.empty()) {
      res.status = CallStatus::kServerError;
      res.error = r.error;
    } else if (paused_.load()) {
      res.status = CallStatus::kUnavailable;
      res.error = "the server's host is not running";
    } else {
      try {
        res = handler_(r.msg, r.timeout);
      } catch (const std::exception& e) {
        res.status = CallStatus::kServerError;
        res.error = e.what();
      }
    }
    reply(r, res);
    ++served_;
  }
}

void ServiceServer::reply(const Request& r, const CallResult<Message>& result) {
  MessagePtr body = result.ok() && result.reply ? result.reply : reply_->make();
  CallStatus st = result.ok() && !result.reply ? CallStatus::kServerError : result.status;
  dds_return_t rc;
  try {
    rc = write_call(writer_, *reply_, r.client, r.call_id, r.timeout, st, result.error, *body);
  } catch (const std::exception& e) {
    if (stats_) stats_->count("dds_encode_failed/" + reply_topic_, e.what());
    return;
  }
  if (rc < 0 && stats_) stats_->count("dds_write_failed/" + reply_topic_, dds_strretcode(rc));
}

}  // namespace dfg::dds

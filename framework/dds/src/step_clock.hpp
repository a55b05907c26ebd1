#pragma once
// The distributed deterministic clock of a split graph (StepClock over DDS).
//
// Every host runs its nodes under the deterministic clock and all hosts take the same simulated
// instants, in rounds. In round r each host, having handled instant T:
//   1. publishes "done r" with how many messages it has written on each cross-host topic, waits
//      for every other host's "done r", then for those messages (the counts say when all are
//      in: data and status travel on different topics, which DDS does not order), and hands
//      them to its executor: they are delivered at T, as in one process;
//   2. publishes "next r" with its earliest pending event (T again when messages arrived),
//      waits for everyone's, and goes on at the earliest of all; when every host has finished
//      (sources done, nothing in flight, nothing arrived) the run ends everywhere.
// Service calls across hosts are served only while the serving host waits here, between two
// instants: the server answers from its state after the instant, whatever the wall-clock
// speed of either host. A caller waits for its reply however long it takes (sim time stands
// still meanwhile); a call cycle within one instant between two hosts cannot be served.
// Cross-host topics are reliable and KEEP_ALL under this clock, so that the counts hold.
#include <dds/dds.h>

#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "dfg/executor.hpp"
#include "dfg/graph.hpp"
#include "dfg/message.hpp"
#include "dfg/service.hpp"

namespace spdlog {
class logger;
}

namespace dfg::dds {

class Participant;
class Subscriber;

class DdsStepClock final : public StepClock {
 public:
  /// `hosts`: every host of the graph with nodes; `topics`: every cross-host topic of the graph
  /// with the host that writes it (the same list on every host).
  DdsStepClock(Participant& p, std::string graph, std::string host, std::vector<std::string> hosts,
               std::vector<std::pair<std::string, std::string>> topics,
               std::shared_ptr<spdlog::logger> log);
  ~DdsStepClock() override;
  DdsStepClock(const DdsStepClock&) = delete;
  DdsStepClock& operator=(const DdsStepClock&) = delete;

  /// Index of a cross-host topic, -1 if it is not one.
  int topic_index(const std::string& topic) const;
  /// The executor the received messages go to; the subscriber of each topic this host reads.
  void attach(Executor& ex, std::map<int, const Subscriber*> readers);
  /// By the writers' taps after a successful write.
  void count_sent(int topic);
  /// By the readers' callbacks: delivered to the executor at the next round.
  void receive(std::vector<std::pair<std::string, std::string>> targets, MessagePtr m);
  /// By a service server's thread: runs `task` on the executor's thread between two instants.
  CallResult<Message> serve(std::function<CallResult<Message>()> task);
  /// Waits until every other host's clock endpoints are matched (or `interrupted`).
  bool wait_for_peers(const std::atomic<bool>& interrupted);

  Nanos next_step(Nanos done, Nanos next_local, bool finished) override;
  void leave() override;

 private:
  struct Status {
    std::uint64_t round = 0;
    int phase = 0;
    Nanos time = 0;
    bool finished = false, leaving = false;
    std::vector<std::uint64_t> sent;
  };
  void publish(int phase, Nanos time, bool finished, bool leaving);
  void take_statuses();
  /// Serves calls and takes statuses until `ready()`; throws after a long silence.
  void wait(const std::function<bool()>& ready, const char* what);
  const Status* status_of(const std::string& host, int phase) const;

  std::string graph_, host_;
  std::vector<std::string> peers_;
  std::vector<std::pair<std::string, std::string>> topics_;  // name, writing host
  std::shared_ptr<spdlog::logger> log_;
  dds_entity_t topic_ = 0, writer_ = 0, reader_ = 0, waitset_ = 0, readcond_ = 0, guard_ = 0;
  Executor* ex_ = nullptr;
  std::map<int, const Subscriber*> readers_;
  std::vector<std::atomic<std::uint64_t>> sent_;
  std::uint64_t round_ = 0;
  std::atomic<bool> left_{false};
  std::map<std::string, std::map<std::pair<std::uint64_t, int>, Status>> statuses_;
  std::map<std::string, bool> gone_;  // hosts that left

  std::mutex inbox_mu_;
  std::vector<std::pair<std::vector<std::pair<std::string, std::string>>, MessagePtr>> inbox_;

  struct Task {
    std::function<CallResult<Message>()> fn;
    CallResult<Message> result;
    bool done = false;
  };
  std::mutex tasks_mu_;
  std::condition_variable tasks_cv_;
  std::deque<std::shared_ptr<Task>> tasks_;
};

}  // namespace dfg::dds

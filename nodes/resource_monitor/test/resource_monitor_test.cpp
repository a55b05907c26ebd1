// resource_monitor against what the test itself does to its process: a descriptor it opens,
// a thread it starts and memory it touches show in the next sample.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <unistd.h>

#include <condition_variable>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "dfg/testing.hpp"
#include "process_stats.hpp"
#include "resource_monitor.hpp"

using dfg::from_seconds;
using dfg::resource_monitor::ProcessStats;
using dfg::resource_monitor::ResourceMonitor;
using dfg::testing::NodeRunner;

namespace {

std::vector<std::vector<long long>> read_rows(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "clock_s,wall_s,rss_kb,rss_peak_kb,vm_kb,fds,threads");
  std::vector<std::vector<long long>> rows;
  while (std::getline(in, line)) {
    std::vector<long long> row;
    std::stringstream s(line);
    std::string cell;
    int col = 0;
    while (std::getline(s, cell, ',')) {
      // the clock in ms, the rest as they are (wall_s is not compared)
      row.push_back(col == 0 ? std::llround(std::stod(cell) * 1000)
                             : std::llround(std::stod(cell)));
      ++col;
    }
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

TEST(ProcessStats, ParsesTheKernelsStatusText) {
  const std::string text =
      "Name:\tdfg\nVmPeak:\t  900 kB\nVmSize:\t  812344 kB\nVmHWM:\t   95120 kB\n"
      "VmRSS:\t   90500 kB\nThreads:\t7\n";
  auto s = dfg::resource_monitor::parse_status(text);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->rss_kb, 90500);
  EXPECT_EQ(s->rss_peak_kb, 95120);
  EXPECT_EQ(s->vm_kb, 812344);
  EXPECT_EQ(s->threads, 7);
  EXPECT_FALSE(dfg::resource_monitor::parse_status("VmRSS:\t1 kB\nThreads:\t1\n"))
      << "VmHWM missing";
  EXPECT_FALSE(dfg::resource_monitor::parse_status("VmSize:\nVmHWM:\t1\nVmRSS:\t1\nThreads:\t1\n"))
      << "a key without a number";
}

TEST(ResourceMonitor, SamplesEveryPeriodAndSeesAnOpenedFileAThreadAndTouchedMemory) {
  const std::string path = testing::TempDir() + "/resource_monitor_test.csv";
  auto r = NodeRunner::of<ResourceMonitor>({{"period_s", 0.5}, {"file", path}});
  r.start();                        // sample at 0
  r.advance_to(from_seconds(0.5));  // and at 0.5 s
  const auto base = dfg::resource_monitor::read_process_stats();
  ASSERT_TRUE(base);

  const int fd = ::open("/dev/null", O_RDONLY);
  ASSERT_GE(fd, 0);
  std::mutex mu;
  std::condition_variable cv;
  bool release = false;
  std::thread waiter([&] {
    std::unique_lock<std::mutex> lock(mu);
    cv.wait(lock, [&] { return release; });
  });
  std::vector<char> block(64 << 20);
  for (std::size_t i = 0; i < block.size(); i += 4096) block[i] = 1;  // 64 MiB resident

  r.advance_to(from_seconds(1.0));  // sample at 1 s
  {
    std::lock_guard<std::mutex> lock(mu);
    release = true;
  }
  cv.notify_one();
  waiter.join();
  ::close(fd);
  r.stop();  // a last sample

  auto rows = read_rows(path);
  ASSERT_EQ(rows.size(), 4u);  // 0, 0.5, 1.0 s and the one at stop
  EXPECT_EQ(rows[0][0], 0);
  EXPECT_EQ(rows[1][0], 500);
  EXPECT_EQ(rows[2][0], 1000);
  for (const auto& row : rows) {
    ASSERT_EQ(row.size(), 7u);
    EXPECT_GT(row[2], 0);       // rss
    EXPECT_GE(row[3], row[2]);  // peak >= rss
    EXPECT_GE(row[5], 3);       // stdin, stdout, stderr at least (the CSV too)
    EXPECT_GE(row[6], 1);
  }
  EXPECT_EQ(rows[2][5], base->fds + 1) << "the descriptor opened for the test";
  EXPECT_EQ(rows[2][6], base->threads + 1) << "the thread started for the test";
  EXPECT_GE(rows[2][2], base->rss_kb + 60 * 1024) << "64 MiB touched";
  EXPECT_EQ(rows[3][5], base->fds);
  EXPECT_EQ(rows[3][6], base->threads);
  EXPECT_EQ(r.counter("samples"), 4);
  EXPECT_EQ(r.counter("fds_max"), base->fds + 1);
  EXPECT_EQ(r.counter("threads_max"), base->threads + 1);
  EXPECT_GE(r.counter("rss_max_kb"), base->rss_kb + 60 * 1024);
  volatile char keep = block[4096];  // the block lives until here
  (void)keep;
  std::remove(path.c_str());
}

TEST(ResourceMonitor, AFileThatCannotBeWrittenIsAStartError) {
  auto r = NodeRunner::of<ResourceMonitor>({{"file", "/nonexistent/dir/resources.csv"}});
  EXPECT_THROW(r.start(), std::runtime_error);
}

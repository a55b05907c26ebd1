// What the live view costs (Google Benchmark; never run by ctest):
//  - a camera frame as the view sends it (JPEG at the default quality 75, then the CDR message),
//    beside a bare cv::imencode of the same image: the view's own overhead over the encoder;
//    on a real 640x480 colour frame (TUM RGB-D, from $DFG_DATA or ../shared/data) when present,
//    else on a synthetic 640x360 frame (said in the label);
//  - the delay from ViewServer::write() to a client's receive on the loopback, for a 100 B
//    message and a 40 KB JPEG-sized one (manual time: the round of one message).
#define ASIO_STANDALONE
#include <benchmark/benchmark.h>
#include <websocketpp/client.hpp>
#include <websocketpp/config/asio_no_tls_client.hpp>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <thread>

#include "dfg_msg/image.hpp"
#include "dfg_view/output_view.hpp"
#include "dfg_view/protocol.hpp"
#include "dfg_view/view_server.hpp"
#include "temp_files.hpp"

namespace {

using namespace dfg;

/// The first TUM key frame, or a synthetic frame with edges and texture.
std::pair<msg::Image, std::string> camera_frame() {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(dfg::test_support::data_dir()) /
                       "tum_rgbd_fr3_long_office_household_keyframes" / "rgb";
  cv::Mat bgr;
  std::string label = "synthetic 640x360";
  if (fs::is_directory(dir)) {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir)) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    if (!files.empty()) bgr = cv::imread(files.front().string(), cv::IMREAD_COLOR);
    if (!bgr.empty())
      label = "TUM frame " + std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows);
  }
  if (bgr.empty()) {
    bgr = cv::Mat(360, 640, CV_8UC3);
    cv::randu(bgr, 0, 255);
    cv::GaussianBlur(bgr, bgr, cv::Size(7, 7), 2);
    for (int k = 0; k < 20; ++k)
      cv::rectangle(bgr, cv::Rect(k * 30, k * 15, 60, 40), cv::Scalar(20 * k, 255 - 10 * k, 90),
                    -1);
  }
  msg::Image img;
  img.width = bgr.cols;
  img.height = bgr.rows;
  img.step = static_cast<std::int32_t>(bgr.step);
  img.encoding = msg::Image::Encoding::kBgr8;
  img.data.assign(bgr.data, bgr.data + bgr.step * static_cast<std::size_t>(bgr.rows));
  img.frame_id = "camera";
  return {img, label};
}

void BM_CameraFrameAsTheViewSendsIt(benchmark::State& state) {
  auto [img, label] = camera_frame();
  auto view = view::make_output_view("dfg.msg.Image", "source", "image", {});
  std::size_t bytes = 0;
  for (auto _ : state) {
    view->convert(
        img, [](std::size_t) { return true; },
        [&](std::size_t, std::vector<std::uint8_t> b) { bytes = b.size(); });
  }
  state.SetLabel(label);
  state.counters["message_bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_CameraFrameAsTheViewSendsIt)->Unit(benchmark::kMillisecond);

void BM_BareImencode(benchmark::State& state) {
  auto [img, label] = camera_frame();
  cv::Mat m(img.height, img.width, CV_8UC3, img.data.data(), static_cast<std::size_t>(img.step));
  std::vector<std::uint8_t> out;
  for (auto _ : state) {
    cv::imencode(".jpg", m, out, {cv::IMWRITE_JPEG_QUALITY, 75});
    benchmark::DoNotOptimize(out.data());
  }
  state.SetLabel(label);
  state.counters["jpeg_bytes"] = static_cast<double>(out.size());
}
BENCHMARK(BM_BareImencode)->Unit(benchmark::kMillisecond);

using WsClient = websocketpp::client<websocketpp::config::asio_client>;

/// write() on the server to on_message in a client, on the loopback.
void BM_PublishToClientReceive(benchmark::State& state) {
  view::ServerOptions so;
  so.port = 0;
  view::ViewServer server(so);
  static const view::Schema schema{"std_msgs/msg/UInt8MultiArray", "uint8[] data\n"};
  const auto ch = server.add_channel({"/bench", &schema});
  server.start();

  std::mutex mu;
  std::condition_variable cv;
  std::uint64_t received = 0;
  bool open = false;
  WsClient c;
  c.clear_access_channels(websocketpp::log::alevel::all);
  c.clear_error_channels(websocketpp::log::elevel::all);
  c.init_asio();
  c.set_open_handler([&](websocketpp::connection_hdl) {
    std::lock_guard<std::mutex> l(mu);
    open = true;
    cv.notify_all();
  });
  c.set_message_handler([&](websocketpp::connection_hdl, WsClient::message_ptr m) {
    if (m->get_opcode() != websocketpp::frame::opcode::binary) return;
    std::lock_guard<std::mutex> l(mu);
    ++received;
    cv.notify_all();
  });
  websocketpp::lib::error_code ec;
  auto con = c.get_connection("ws://127.0.0.1:" + std::to_string(server.port()) + "/", ec);
  con->add_subprotocol(view::ws::kSubprotocol, ec);
  c.connect(con);
  std::thread t([&] { c.run(); });
  {
    std::unique_lock<std::mutex> l(mu);
    cv.wait_for(l, std::chrono::seconds(5), [&] { return open; });
  }
  c.send(con, R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":0}]})",
         websocketpp::frame::opcode::text, ec);
  while (!server.wants(ch)) std::this_thread::sleep_for(std::chrono::milliseconds(1));

  const std::vector<std::uint8_t> payload(static_cast<std::size_t>(state.range(0)), 7);
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    std::unique_lock<std::mutex> l(mu);
    const auto want = received + 1;
    l.unlock();
    server.write(ch, 0, 0, payload);
    l.lock();
    cv.wait(l, [&] { return received >= want; });
    state.SetIterationTime(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  c.close(con, websocketpp::close::status::normal, "", ec);
  c.stop();
  t.join();
  server.stop();
}
BENCHMARK(BM_PublishToClientReceive)
    ->Arg(100)
    ->Arg(40000)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();

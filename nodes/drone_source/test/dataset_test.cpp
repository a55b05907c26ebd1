// Dataset replay on the real data in ../shared/data: the EuRoC excerpt replays with the stamps of
// its csv files, the ground truth in W (the first camera frame), navdata derived from the ground
// truth that the thesis' integration turns back into the trajectory; missing and unreadable
// image files are reported and skipped; a missing folder is a clear error.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "dfg/testing.hpp"
#include "dfg_msg/control.hpp"
#include "dfg_msg/image.hpp"
#include "drone_source.hpp"
#include "test_util.hpp"

using dfg::msg::Image;
using dfg::msg::Imu;
using dfg::msg::Pose;
using dfg::testing::NodeRunner;
using namespace dfg::drone_source::test;
namespace fs = std::filesystem;

namespace {

std::string euroc() { return data_dir() + "/euroc_v1_01_easy_micro"; }
std::string tum() { return data_dir() + "/tum_rgbd_fr3_long_office_household_keyframes"; }

std::vector<std::int64_t> csv_stamps(const std::string& path) {
  std::vector<std::int64_t> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') out.push_back(std::stoll(line.substr(0, line.find(','))));
  return out;
}

#define REQUIRE_DATA(dir) \
  if (!fs::is_directory(dir)) GTEST_SKIP() << "data folder absent: " << dir

}  // namespace

TEST(Dataset, EurocReplaysWithTheStampsOfItsCsvFiles) {
  REQUIRE_DATA(euroc());
  auto r = NodeRunner::of<dfg::drone_source::DroneSource>({{"backend", "dataset"},
                                                           {"dataset", euroc()},
                                                           {"navdata_velocity_noise", 0.0},
                                                           {"navdata_velocity_bias", 0.0},
                                                           {"navdata_velocity_bias_walk", 0.0},
                                                           {"navdata_angle_noise", 0.0},
                                                           {"navdata_yaw_bias_walk", 0.0}});
  r.advance_to(std::numeric_limits<dfg::Nanos>::max() / 2);
  EXPECT_TRUE(r.finished());
  EXPECT_EQ(r.counter("missing_images"), 0);

  // images: every row of cam0/data.csv, in order, with its stamp, the file's pixels, sensor.yaml's
  // calibration
  auto cam = csv_stamps(euroc() + "/mav0/cam0/data.csv");
  auto images = r.outputs<Image>("image");
  ASSERT_EQ(images.size(), cam.size());
  for (std::size_t i = 0; i < cam.size(); ++i) ASSERT_EQ(images[i]->stamp, cam[i]);
  cv::Mat f = cv::imread(euroc() + "/mav0/cam0/data/" + std::to_string(cam[3]) + ".png",
                         cv::IMREAD_GRAYSCALE);
  ASSERT_EQ(images[3]->width, 752);
  ASSERT_EQ(images[3]->height, 480);
  ASSERT_EQ(images[3]->encoding, Image::Encoding::kGray8);
  EXPECT_TRUE(std::equal(f.datastart, f.dataend, images[3]->data.begin()));
  EXPECT_DOUBLE_EQ(images[0]->camera.fx, 458.654);
  EXPECT_DOUBLE_EQ(images[0]->camera.cy, 248.375);
  EXPECT_DOUBLE_EQ(images[0]->camera.k1, -0.28340811);

  // ground truth: every row of the re-estimated csv, stamped by it, W = the first camera frame
  auto gt_rows = csv_stamps(euroc() + "/groundtruth/V1_01_easy.csv");
  auto gt = r.outputs<Pose>("ground_truth");
  ASSERT_EQ(gt.size(), gt_rows.size());
  for (std::size_t i = 0; i < gt.size(); i += 97) ASSERT_EQ(gt[i]->stamp, gt_rows[i]);
  ASSERT_EQ(gt[0]->stamp, cam[0]);  // this ground truth has a row per camera stamp
  for (int i = 0; i < 9; ++i)
    EXPECT_NEAR(gt[0]->T.R[static_cast<std::size_t>(i)], (i % 4 == 0) ? 1.0 : 0.0, 1e-9);
  EXPECT_NEAR(std::abs(gt[0]->T.t.x) + std::abs(gt[0]->T.t.y) + std::abs(gt[0]->T.t.z), 0, 1e-9);
  // the excerpt's 95 images are static (README: displacement below 2 mm)
  const Pose* at_last_image = nullptr;
  for (const auto& p : gt)
    if (p->stamp == cam.back()) at_last_image = p.get();
  ASSERT_TRUE(at_last_image);
  EXPECT_LT(std::hypot(at_last_image->T.t.x, at_last_image->T.t.y, at_last_image->T.t.z), 0.003);

  // navdata at the IMU's stamps (those the ground truth covers), monotonic
  auto imu_rows = csv_stamps(euroc() + "/mav0/imu0/data.csv");
  auto imu = r.outputs<Imu>("imu");
  ASSERT_GT(imu.size(), 28000u);
  std::size_t k = 0;
  for (const auto& m : imu) {
    while (k < imu_rows.size() && imu_rows[k] < m->stamp) ++k;
    ASSERT_LT(k, imu_rows.size());
    ASSERT_EQ(imu_rows[k], m->stamp);
    ASSERT_EQ(m->kind, Imu::Kind::kNavdata);
  }
  EXPECT_EQ(imu.front()->stamp, std::max(imu_rows.front(), gt_rows.front()));

  // the derived navdata is consistent with eqs. 3.1-3.4: integrated, it retraces the ground truth
  ThesisIntegrator integ;
  std::size_t j = 0;
  double err2 = 0, path = 0, maxe = 0;
  int n = 0;
  double prev[3] = {0, 0, 0};
  for (const auto& m : imu) {
    integ.add(*m);
    while (j + 1 < gt.size() && gt[j]->stamp < m->stamp) ++j;
    if (gt[j]->stamp != m->stamp) continue;  // compare where both have a sample (20 Hz)
    const auto& t = gt[j]->T.t;
    double e = std::hypot(integ.x[0] - t.x, integ.x[1] - t.y, integ.x[2] - t.z);
    err2 += e * e, maxe = std::max(maxe, e), ++n;
    path += std::hypot(t.x - prev[0], t.y - prev[1], t.z - prev[2]);
    prev[0] = t.x, prev[1] = t.y, prev[2] = t.z;
  }
  std::printf(
      "EuRoC V1_01: %.1f m path over %.1f s; derived navdata integrated: RMS %.3f m, max %.3f m "
      "(%d samples)\n",
      path, dfg::to_seconds(imu.back()->stamp - imu.front()->stamp), std::sqrt(err2 / n), maxe, n);
  EXPECT_GT(path, 40.0);
  EXPECT_LT(std::sqrt(err2 / n), 0.05);
  EXPECT_LT(maxe, 0.10);
}

TEST(Dataset, MissingImageFilesAreReportedAndSkipped) {
  REQUIRE_DATA(euroc());
  // cam1's list has 99 rows; the last 4 files are absent from the excerpt
  auto r = NodeRunner::of<dfg::drone_source::DroneSource>({{"backend", "dataset"},
                                                           {"dataset", euroc()},
                                                           {"euroc_camera", "cam1"},
                                                           {"replay_span", "images"}});
  r.advance_to(std::numeric_limits<dfg::Nanos>::max() / 2);
  EXPECT_TRUE(r.finished());
  EXPECT_EQ(r.counter("missing_images"), 4);
  auto rows = csv_stamps(euroc() + "/mav0/cam1/data.csv");
  ASSERT_EQ(rows.size(), 99u);
  auto images = r.outputs<Image>("image");
  ASSERT_EQ(images.size(), 95u);
  for (std::size_t i = 0; i < images.size(); ++i) EXPECT_EQ(images[i]->stamp, rows[i]);
  EXPECT_DOUBLE_EQ(images[0]->camera.fx, 457.587);
  // replay_span images: the other streams are cut to [first image, last image]
  for (const auto& m : r.outputs<Imu>("imu")) {
    EXPECT_GE(m->stamp, rows.front());
    EXPECT_LE(m->stamp, rows[94]);
  }
}

TEST(Dataset, UnreadableImageAndOutOfOrderRowsAreDroppedAndCounted) {
  REQUIRE_DATA(euroc());
  // a two-image EuRoC folder with one good and one corrupt PNG
  fs::path d = temp_dir() / "euroc_corrupt";
  fs::create_directories(d / "mav0/cam0/data");
  fs::copy_file(euroc() + "/mav0/cam0/sensor.yaml", d / "mav0/cam0/sensor.yaml",
                fs::copy_options::overwrite_existing);
  auto cam = csv_stamps(euroc() + "/mav0/cam0/data.csv");
  fs::copy_file(euroc() + "/mav0/cam0/data/" + std::to_string(cam[0]) + ".png",
                d / "mav0/cam0/data/a.png", fs::copy_options::overwrite_existing);
  std::ofstream(d / "mav0/cam0/data/b.png") << "not a png";
  std::ofstream(d / "mav0/cam0/data.csv")
      << "#timestamp [ns],filename\n100,a.png\n200,b.png\n150,a.png\n";
  auto r = NodeRunner::of<dfg::drone_source::DroneSource>(
      {{"backend", "dataset"}, {"dataset", d.string()}});
  r.advance_to(1000);
  EXPECT_TRUE(r.finished());
  EXPECT_EQ(r.counter("dropped_unreadable_image"), 1);
  EXPECT_EQ(r.counter("dropped_out_of_order_rows"), 1);  // the third row goes back in time
  auto images = r.outputs<Image>("image");
  ASSERT_EQ(images.size(), 1u);
  EXPECT_EQ(images[0]->stamp, 100);
  EXPECT_TRUE(r.outputs<Pose>("ground_truth").empty());  // no ground truth in this folder
}

TEST(Dataset, EurocRawImuIsAsRecordedWithTheCalibratedExtrinsic) {
  REQUIRE_DATA(euroc());
  auto r = NodeRunner::of<dfg::drone_source::DroneSource>({{"backend", "dataset"},
                                                           {"dataset", euroc()},
                                                           {"imu_kind", "raw"},
                                                           {"replay_span", "images"}});
  r.advance_to(std::numeric_limits<dfg::Nanos>::max() / 2);
  auto imu = r.outputs<Imu>("imu");
  ASSERT_GT(imu.size(), 900u);
  // first row of imu0/data.csv
  EXPECT_EQ(imu[0]->stamp, 1403715273262142976);
  EXPECT_EQ(imu[0]->kind, Imu::Kind::kRaw);
  EXPECT_DOUBLE_EQ(imu[0]->gyro.z, 0.07749261878854824);
  EXPECT_DOUBLE_EQ(imu[0]->accel.x, 9.0874956666666655);
  // X_C = R_BS^T (X_B - t_BS): R row 0 = column 0 of T_BS's rotation
  EXPECT_NEAR(imu[0]->imu_to_camera.R[0], 0.0148655429818, 1e-12);
  EXPECT_NEAR(imu[0]->imu_to_camera.R[1], 0.999557249008, 1e-12);
  // gravity in the camera frame: the camera looks roughly level, so it is mostly along -y_C... as
  // recorded
  const auto& R = imu[0]->imu_to_camera.R;
  double ay = R[3] * imu[0]->accel.x + R[4] * imu[0]->accel.y + R[5] * imu[0]->accel.z;
  EXPECT_LT(ay, -8.0);  // specific force points up, i.e. along the camera's -y (y is down)
}

TEST(Dataset, TumFolderWithoutRgbTxtIsStampedByFileNames) {
  REQUIRE_DATA(tum());
  auto r = NodeRunner::of<dfg::drone_source::DroneSource>(
      {{"backend", "dataset"},
       {"dataset", tum()},
       {"tum_intrinsics", std::vector<double>{535.4, 539.2, 320.1, 247.6}}});
  r.advance_to(std::numeric_limits<dfg::Nanos>::max() / 2);
  EXPECT_TRUE(r.finished());
  auto images = r.outputs<Image>("image");
  ASSERT_EQ(images.size(), 17u);
  std::vector<std::int64_t> names;
  for (const auto& e : fs::directory_iterator(tum() + "/rgb")) {
    std::string s = e.path().stem().string();
    auto dot = s.find('.');
    std::string frac = s.substr(dot + 1);
    frac.resize(9, '0');
    names.push_back(std::stoll(s.substr(0, dot)) * 1000000000LL + std::stoll(frac));
  }
  std::sort(names.begin(), names.end());
  for (std::size_t i = 0; i < images.size(); ++i) EXPECT_EQ(images[i]->stamp, names[i]);
  EXPECT_EQ(images[0]->encoding, Image::Encoding::kBgr8);
  EXPECT_EQ(images[0]->width, 640);
  EXPECT_EQ(images[0]->height, 480);
  EXPECT_DOUBLE_EQ(images[0]->camera.fx, 535.4);
  EXPECT_DOUBLE_EQ(images[0]->camera.cy, 247.6);
  EXPECT_FALSE(images[0]->camera.distorted());
  EXPECT_TRUE(r.outputs<Imu>("imu").empty());  // no ground truth, so no derived navdata
}

TEST(Dataset, TumWithoutIntrinsicsIsAnErrorThatSaysWhatToSet) {
  REQUIRE_DATA(tum());
  try {
    NodeRunner::of<dfg::drone_source::DroneSource>({{"backend", "dataset"}, {"dataset", tum()}});
    FAIL() << "a TUM folder without tum_intrinsics must not replay with made-up intrinsics";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("set tum_intrinsics"), std::string::npos) << m;
    EXPECT_NE(m.find("freiburg3 [535.4, 539.2, 320.1, 247.6]"), std::string::npos) << m;
  }
}

TEST(Dataset, MissingFolderIsAClearErrorNamingThePath) {
  try {
    NodeRunner::of<dfg::drone_source::DroneSource>(
        {{"backend", "dataset"}, {"dataset", "/nonexistent/euroc_folder"}});
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/euroc_folder"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
  EXPECT_THROW(NodeRunner::of<dfg::drone_source::DroneSource>({{"backend", "dataset"}}),
               std::runtime_error);
  // a folder that is neither format
  try {
    NodeRunner::of<dfg::drone_source::DroneSource>(
        {{"backend", "dataset"}, {"dataset", fs::temp_directory_path().string()}});
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("neither a EuRoC"), std::string::npos) << e.what();
  }
}

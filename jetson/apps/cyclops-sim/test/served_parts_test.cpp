// The served simulator's parts without processes: its camera socket read by the truck's `sim:`
// camera, and its lidar's view of the world.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <opencv2/core.hpp>
#include <thread>

#include "cyclops/common/clock.hpp"
#include "cyclops/drivers/sim_camera.hpp"
#include "cyclops/perception/mat_image.hpp"
#include "cyclops/sim/world.hpp"
#include "frame_server.hpp"
#include "world_scan_source.hpp"

namespace cyclops::apps {
namespace {

std::string TempSocket(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          (name + "-" + std::to_string(getpid()) + ".sock"))
      .string();
}

// Grabs until a frame comes or a second has passed.
std::optional<CameraFrame> GrabOne(drivers::SimCamera& camera, FrameServer& server) {
  for (int k = 0; k < 200; ++k) {
    server.Flush();
    auto got = camera.Grab();
    EXPECT_TRUE(got.ok()) << got.status().message();
    if (got.ok() && got->has_value()) {
      return std::move(got).value();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return std::nullopt;
}

TEST(FrameServer, CarriesFramesToTheTrucksSimCameraAndDropsWhatItCannotSendAtOnce) {
  const std::string path = TempSocket("cyclops-frames");
  auto server = FrameServer::Listen(path);
  ASSERT_TRUE(server.ok()) << server.status().message();
  SteadyClock clock;
  cv::Mat frame(48, 64, CV_8UC1);
  cv::randu(frame, 0, 255);
  (*server)->Offer(frame, 1);  // no reader yet: dropped, and counted
  EXPECT_EQ((*server)->counters().dropped, 1u);

  auto camera = drivers::SimCamera::Open(path, 64, 48, clock, std::chrono::seconds(2));
  ASSERT_TRUE(camera.ok()) << camera.status().message();
  for (int k = 0; k < 100 && !(*server)->connected(); ++k) {
    (*server)->Flush();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE((*server)->connected());
  (*server)->Offer(frame, 2);
  const auto got = GrabOne(**camera, **server);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(cv::norm(perception::MatView(got->image), frame, cv::NORM_INF), 0.0);
  EXPECT_EQ((*server)->counters().sent, 1u);
  (*server)->Offer(frame, 3);
  ASSERT_TRUE(GrabOne(**camera, **server).has_value());
  EXPECT_EQ((*server)->counters().sent, 2u);
  EXPECT_EQ((*server)->counters().dropped, 1u);  // only the one before the reader came
  EXPECT_EQ((*camera)->counters().dropped, 0u);

  // A reader that goes away is noticed, and the next one is served afresh.
  camera->reset();
  (*server)->Offer(frame, 4);
  (*server)->Offer(frame, 5);
  EXPECT_FALSE((*server)->connected());
  server->reset();
  EXPECT_FALSE(std::filesystem::exists(path));
}

// Two trucks on a straight road, the second 1.5 m behind the first's trailer.
sim::World TwoTrucksInLine() {
  std::vector<sim::TruckSpec> specs;
  sim::TruckSpec lead = sim::TruckSpec::ForTruck(0, "LV");
  lead.start.rear_axle = {10.0, 0.0};
  specs.push_back(lead);
  sim::TruckSpec follower = sim::TruckSpec::ForTruck(1, "FV1");
  const auto& g = lead.geometry;
  const double trailer_rear_x = 10.0 - (g.trailer_length_m + g.hitch_offset_m + g.trailer_rear_m);
  follower.start.rear_axle = {trailer_rear_x - 1.5 - follower.geometry.lidar_forward_m, 0.0};
  specs.push_back(follower);
  return sim::World(sim::Track("straight", {sim::StraightRoad(40.0)}), specs, 1);
}

TEST(WorldScanSource, SeesTheTrailerAheadWhereTheDeviceLooksForward) {
  const sim::World world = TwoTrucksInLine();
  WorldScanSource view(1, 180.0, 7);
  EXPECT_EQ(view.At(0, 180.0).quality, 0) << "nothing before the first world";
  view.Update(world);
  // Mounted with its 0 direction backwards, the device looks forward at 180 degrees.
  const auto ahead = view.At(0, 180.0);
  ASSERT_GT(ahead.quality, 0);
  EXPECT_NEAR(ahead.range_m, 1.5, 0.01);
  // To its left there is nothing on an empty road; straight back, its own trailer.
  EXPECT_EQ(view.At(0, 90.0).quality, 0);
  const auto back = view.At(0, 0.0);
  ASSERT_GT(back.quality, 0);
  EXPECT_LT(back.range_m, 1.0);
}

}  // namespace
}  // namespace cyclops::apps

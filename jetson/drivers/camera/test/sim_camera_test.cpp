#include "cyclops/drivers/sim_camera.hpp"

#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <opencv2/core.hpp>
#include <span>
#include <thread>
#include <vector>

#include "cyclops/common/frame_wire.hpp"
#include "cyclops/drivers/camera.hpp"
#include "cyclops/perception/mat_image.hpp"

namespace cyclops::drivers {
namespace {

using std::chrono::milliseconds;

// The test plays `cyclops-sim serve`: it listens on a socket in a fresh directory, accepts the
// camera and writes frames to it.
class SimServer : public ::testing::Test {
 protected:
  void SetUp() override {
    // mkdtemp rather than the test's name: a socket path has at most 107 bytes.
    std::string dir = (std::filesystem::temp_directory_path() / "cyclops_sim_XXXXXX").string();
    ASSERT_NE(::mkdtemp(dir.data()), nullptr);
    dir_ = dir;
    path_ = (dir_ / "camera.sock").string();
  }
  void TearDown() override {
    CloseClient();
    if (listener_ >= 0) {
      ::close(listener_);
    }
    std::filesystem::remove_all(dir_);
  }

  // Binds the socket; with `listen`, also accepts connections (without, it refuses them).
  void Bind(bool listen = true) {
    listener_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    ASSERT_GE(listener_, 0);
    sockaddr_un address{};
    address.sun_family = AF_UNIX;
    ASSERT_LT(path_.size(), sizeof(address.sun_path));
    std::copy(path_.begin(), path_.end(), address.sun_path);
    ASSERT_EQ(::bind(listener_, reinterpret_cast<const sockaddr*>(&address), sizeof(address)), 0);
    if (listen) {
      ASSERT_EQ(::listen(listener_, 1), 0);
    }
  }
  void Accept() {
    client_ = ::accept(listener_, nullptr, nullptr);
    ASSERT_GE(client_, 0);
  }
  void CloseClient() {
    if (client_ >= 0) {
      ::close(client_);
      client_ = -1;
    }
  }
  void Write(std::span<const std::uint8_t> bytes) {
    std::size_t done = 0;
    while (done < bytes.size()) {
      // MSG_NOSIGNAL: a camera that stopped reading must fail the test, not kill it.
      const ssize_t n = ::send(client_, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL);
      ASSERT_GT(n, 0);
      done += static_cast<std::size_t>(n);
    }
  }
  // A frame whose pixel i is (i + 7 * sequence) mod 251: a pattern that shows any byte out of
  // place.
  static cv::Mat Pattern(int width_px, int height_px, int channels, std::uint32_t sequence) {
    cv::Mat image(height_px, width_px, channels == 3 ? CV_8UC3 : CV_8UC1);
    const std::size_t bytes = image.total() * image.elemSize();
    for (std::size_t i = 0; i < bytes; ++i) {
      image.data[i] = static_cast<std::uint8_t>((i + std::size_t{7} * sequence) % 251u);
    }
    return image;
  }
  void Send(const cv::Mat& image, std::uint32_t sequence) {
    FrameHeader header;
    header.width_px = static_cast<std::uint32_t>(image.cols);
    header.height_px = static_cast<std::uint32_t>(image.rows);
    header.channels = static_cast<std::uint32_t>(image.channels());
    header.sequence = sequence;
    header.capture_ns = 1'000'000ull * sequence;
    Write(EncodeFrameHeader(header));
    Write(std::span(image.data, image.total() * image.elemSize()));
  }
  // Opens the camera on the socket, 64 x 48, and accepts it.
  std::unique_ptr<SimCamera> Connect() {
    Bind();
    auto camera = SimCamera::Open(path_, 64, 48, steady_, milliseconds(500));
    EXPECT_TRUE(camera.ok()) << camera.status().message();
    if (!camera.ok()) {
      return nullptr;
    }
    Accept();
    return std::move(camera).value();
  }
  // Whether `done` came true within a few seconds.
  template <typename Done>
  static bool Eventually(Done done) {
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (!done()) {
      if (std::chrono::steady_clock::now() > give_up) {
        return false;
      }
      std::this_thread::sleep_for(milliseconds(1));
    }
    return true;
  }
  // The error Grab() comes to, after any frames before it.
  static std::string ErrorOf(CameraSource& camera) {
    std::string error;
    EXPECT_TRUE(Eventually([&] {
      const auto frame = camera.Grab();
      if (!frame.ok()) {
        error = frame.status().message();
      }
      return !error.empty();
    }));
    return error;
  }
  static bool Same(const cv::Mat& a, const cv::Mat& b) {
    return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0.0;
  }

  std::filesystem::path dir_;
  std::string path_;
  int listener_ = -1;
  int client_ = -1;
  SteadyClock steady_;
};

TEST_F(SimServer, FramesArriveWithTheirPixelsIntactAndGrabReturnsTheNewest) {
  Bind();
  // Through OpenCamera, as cyclops-truck opens it.
  auto camera = OpenCamera("sim:" + path_, {64, 48, 30.0, ""}, steady_);
  ASSERT_TRUE(camera.ok()) << camera.status().message();
  Accept();
  const TimePoint before = steady_.Now();
  for (std::uint32_t k = 0; k < 3; ++k) {
    Send(Pattern(64, 48, 1, k), k);
  }
  ASSERT_TRUE(Eventually([&] { return (*camera)->counters().captured == 3; }));
  const auto frame = (*camera)->Grab();
  ASSERT_TRUE(frame.ok()) << frame.status().message();
  ASSERT_TRUE(frame->has_value());
  EXPECT_EQ(perception::MatView((*frame)->image).type(), CV_8UC1);
  EXPECT_TRUE(Same(perception::MatView((*frame)->image), Pattern(64, 48, 1, 2)));
  // Stamped on arrival, on the camera's clock.
  EXPECT_GE((*frame)->stamp, before);
  EXPECT_LE((*frame)->stamp, steady_.Now());
  const CameraCounters c = (*camera)->counters();
  EXPECT_EQ(c.captured, 3u);
  EXPECT_EQ(c.delivered, 1u);
  EXPECT_EQ(c.skipped, 2u);
  EXPECT_EQ(c.dropped, 0u);
}

TEST_F(SimServer, ABgrFrameIsAThreeChannelImage) {
  auto camera = Connect();
  ASSERT_NE(camera, nullptr);
  Send(Pattern(64, 48, 3, 0), 0);
  std::optional<CameraFrame> frame;
  ASSERT_TRUE(Eventually([&] {
    auto grabbed = camera->Grab();
    EXPECT_TRUE(grabbed.ok()) << grabbed.status().message();
    frame = grabbed.ok() ? std::move(*grabbed) : std::nullopt;
    return frame.has_value();
  }));
  EXPECT_EQ(perception::MatView(frame->image).type(), CV_8UC3);
  EXPECT_TRUE(Same(perception::MatView(frame->image), Pattern(64, 48, 3, 0)));
}

TEST_F(SimServer, AJumpInTheSequenceCountsTheFramesTheSimulatorDropped) {
  auto camera = Connect();
  ASSERT_NE(camera, nullptr);
  for (const std::uint32_t k : {10u, 11u, 15u, 16u, 20u}) {
    Send(Pattern(64, 48, 1, k), k);
  }
  ASSERT_TRUE(Eventually([&] { return camera->counters().captured == 5; }));
  // 12..14 and 17..19; the frames before the first one received are not this camera's loss.
  EXPECT_EQ(camera->counters().dropped, 6u);
}

TEST_F(SimServer, AFrameOfAnotherSizeThanTheCalibrationsIsRefusedAndEndsTheReading) {
  auto camera = Connect();
  ASSERT_NE(camera, nullptr);
  Send(Pattern(32, 24, 1, 0), 0);
  const std::string error = ErrorOf(*camera);
  EXPECT_NE(error.find("camera sim:" + path_), std::string::npos) << error;
  EXPECT_NE(error.find("a 32 x 24 frame, the calibration is for 64 x 48"), std::string::npos)
      << error;
  // It stays refused: a frame of the right size after it is not read.
  Send(Pattern(64, 48, 1, 1), 1);
  std::this_thread::sleep_for(milliseconds(50));
  EXPECT_FALSE(camera->Grab().ok());
  EXPECT_EQ(camera->counters().captured, 0u);
}

TEST_F(SimServer, ACorruptHeaderIsAnError) {
  auto camera = Connect();
  ASSERT_NE(camera, nullptr);
  const std::vector<std::uint8_t> garbage(kFrameHeaderBytes, 0xAB);
  Write(garbage);
  const std::string error = ErrorOf(*camera);
  EXPECT_NE(error.find("camera sim:" + path_), std::string::npos) << error;
  EXPECT_NE(error.find("magic"), std::string::npos) << error;
}

TEST_F(SimServer, TheSimulatorClosingTheStreamIsAnErrorAfterTheLastFrame) {
  auto camera = Connect();
  ASSERT_NE(camera, nullptr);
  Send(Pattern(64, 48, 1, 0), 0);
  ASSERT_TRUE(Eventually([&] { return camera->counters().captured == 1; }));
  CloseClient();
  const auto last = camera->Grab();
  ASSERT_TRUE(last.ok());
  EXPECT_TRUE(last->has_value());
  EXPECT_NE(ErrorOf(*camera).find("the simulator closed the stream"), std::string::npos);
}

TEST_F(SimServer, TheSimulatorClosingInTheMiddleOfAFrameIsAnError) {
  auto camera = Connect();
  ASSERT_NE(camera, nullptr);
  FrameHeader header;
  header.width_px = 64;
  header.height_px = 48;
  Write(EncodeFrameHeader(header));
  Write(std::vector<std::uint8_t>(100, 1));
  CloseClient();
  EXPECT_NE(ErrorOf(*camera).find("the simulator closed the stream"), std::string::npos);
  EXPECT_EQ(camera->counters().captured, 0u);
}

TEST_F(SimServer, GrabNeverWaitsForAFrame) {
  auto camera = Connect();
  ASSERT_NE(camera, nullptr);
  // Half a header: the reader is in the middle of a frame.
  Write(std::vector<std::uint8_t>(kFrameHeaderBytes / 2, 'C'));
  for (int k = 0; k < 20; ++k) {
    const auto start = std::chrono::steady_clock::now();
    const auto frame = camera->Grab();
    EXPECT_LT(std::chrono::steady_clock::now() - start, milliseconds(10));
    ASSERT_TRUE(frame.ok()) << frame.status().message();
    EXPECT_FALSE(frame->has_value());
  }
}

TEST_F(SimServer, OpeningASocketNobodyListensOnFailsAfterTheRetryNamingThePath) {
  const auto start = std::chrono::steady_clock::now();
  auto missing = SimCamera::Open(path_, 64, 48, steady_, milliseconds(200));
  const auto waited = std::chrono::steady_clock::now() - start;
  ASSERT_FALSE(missing.ok());
  EXPECT_GE(waited, milliseconds(200));
  EXPECT_LT(waited, std::chrono::seconds(2));
  EXPECT_NE(missing.status().message().find("sim:" + path_), std::string::npos);
  EXPECT_NE(missing.status().message().find("No such file or directory"), std::string::npos)
      << missing.status().message();

  Bind(/*listen=*/false);
  auto refused = SimCamera::Open(path_, 64, 48, steady_, milliseconds(100));
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.status().message().find("sim:" + path_), std::string::npos);
  EXPECT_NE(refused.status().message().find("refused"), std::string::npos)
      << refused.status().message();
}

TEST_F(SimServer, ASimulatorThatStartsLateIsConnectedOnceItListens) {
  std::thread simulator([this] {
    std::this_thread::sleep_for(milliseconds(150));
    Bind();
  });
  auto camera = SimCamera::Open(path_, 64, 48, steady_, std::chrono::seconds(5));
  simulator.join();
  ASSERT_TRUE(camera.ok()) << camera.status().message();
  Accept();
  Send(Pattern(64, 48, 1, 0), 0);
  EXPECT_TRUE(Eventually([&] { return (*camera)->counters().captured == 1; }));
}

TEST(SimCamera, RefusesASocketPathTooLongForUnixSockets) {
  SteadyClock clock;
  auto camera = SimCamera::Open("/tmp/" + std::string(200, 'x'), 64, 48, clock);
  ASSERT_FALSE(camera.ok());
  EXPECT_NE(camera.status().message().find("107 bytes"), std::string::npos)
      << camera.status().message();
}

}  // namespace
}  // namespace cyclops::drivers

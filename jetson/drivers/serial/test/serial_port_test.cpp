#include "cyclops/drivers/serial_port.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <cstdlib>
#include <string>
#include <vector>

namespace cyclops::drivers {
namespace {

using std::chrono::milliseconds;

// The far end of a serial cable: the master side of a pty.
class Pty {
 public:
  Pty() {
    master_ = posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK);
    EXPECT_GE(master_, 0);
    EXPECT_EQ(grantpt(master_), 0);
    EXPECT_EQ(unlockpt(master_), 0);
    slave_ = ptsname(master_);
  }
  ~Pty() { Close(); }
  Pty(const Pty&) = delete;
  Pty& operator=(const Pty&) = delete;

  void Close() {
    if (master_ >= 0) {
      close(master_);
      master_ = -1;
    }
  }
  void Send(const std::vector<std::uint8_t>& bytes) {
    ASSERT_EQ(write(master_, bytes.data(), bytes.size()), static_cast<ssize_t>(bytes.size()));
  }
  std::vector<std::uint8_t> Receive(std::size_t expected) {
    std::vector<std::uint8_t> out;
    for (int tries = 0; tries < 100 && out.size() < expected; ++tries) {
      pollfd fd{master_, POLLIN, 0};
      poll(&fd, 1, 10);
      std::array<std::uint8_t, 256> buffer{};
      const ssize_t n = read(master_, buffer.data(), buffer.size());
      if (n > 0) {
        out.insert(out.end(), buffer.begin(), buffer.begin() + n);
      }
    }
    return out;
  }
  const std::string& slave() const { return slave_; }

 private:
  int master_ = -1;
  std::string slave_;
};

std::vector<std::uint8_t> ReadFor(SerialPort& port, std::size_t expected) {
  std::vector<std::uint8_t> out;
  for (int tries = 0; tries < 100 && out.size() < expected; ++tries) {
    std::array<std::uint8_t, 256> buffer{};
    const Result<std::size_t> n = port.Read(buffer, milliseconds(10));
    if (n.ok()) {
      out.insert(out.end(), buffer.begin(), buffer.begin() + static_cast<long>(*n));
    }
  }
  return out;
}

TEST(SerialPort, CarriesBinaryBytesBothWays) {
  Pty pty;
  auto port = SerialPort::Open(pty.slave());
  ASSERT_TRUE(port.ok()) << port.status().message();
  const std::vector<std::uint8_t> frame = {0x00, 0x7E, 0x7D, 0xFF, 0x0A, 0x0D, 0x11, 0x13, 0x00};
  ASSERT_TRUE((*port)->Write(frame).ok());
  EXPECT_EQ(pty.Receive(frame.size()), frame);
  pty.Send(frame);
  EXPECT_EQ(ReadFor(**port, frame.size()), frame);
}

TEST(SerialPort, ReadTimesOutWithNothing) {
  Pty pty;
  auto port = SerialPort::Open(pty.slave());
  ASSERT_TRUE(port.ok()) << port.status().message();
  std::array<std::uint8_t, 16> buffer{};
  const Result<std::size_t> n = (*port)->Read(buffer, milliseconds(5));
  ASSERT_TRUE(n.ok());
  EXPECT_EQ(*n, 0u);
}

TEST(SerialPort, NamesAMissingPort) {
  auto port = SerialPort::Open("/dev/nonexistent");
  ASSERT_FALSE(port.ok());
  EXPECT_EQ(port.status().code(), StatusCode::kNotFound);
  EXPECT_EQ(port.status().message(), "/dev/nonexistent: no such device");
}

TEST(SerialPort, RefusesWhatIsNotASerialPort) {
  auto file = SerialPort::Open("/etc/hostname");
  ASSERT_FALSE(file.ok());
  EXPECT_EQ(file.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(file.status().message().find("not a serial port"), std::string::npos);
  auto null = SerialPort::Open("/dev/null");
  ASSERT_FALSE(null.ok());
  EXPECT_NE(null.status().message().find("/dev/null: not a serial port"), std::string::npos);
}

TEST(SerialPort, RefusesAPortAnotherProcessHolds) {
  Pty pty;
  auto first = SerialPort::Open(pty.slave());
  ASSERT_TRUE(first.ok()) << first.status().message();
  auto second = SerialPort::Open(pty.slave());
  ASSERT_FALSE(second.ok());
  EXPECT_EQ(second.status().code(), StatusCode::kUnavailable);
  EXPECT_NE(second.status().message().find("busy"), std::string::npos);
}

TEST(SerialPort, ReportsPermissionDenied) {
  Pty pty;
  ASSERT_EQ(chmod(pty.slave().c_str(), 0600), 0);
  if (geteuid() != 0 && access(pty.slave().c_str(), R_OK | W_OK) == 0) {
    GTEST_SKIP() << "cannot make the pty unreadable for this user";
  }
  // As root, drop to an unprivileged user in a child: root ignores file modes.
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    if (geteuid() == 0 && (setgid(65534) != 0 || setuid(65534) != 0)) {
      _exit(3);
    }
    auto port = SerialPort::Open(pty.slave());
    const bool denied = !port.ok() && port.status().code() == StatusCode::kPermissionDenied &&
                        port.status().message().find("permission denied") != std::string::npos;
    _exit(denied ? 0 : 1);
  }
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

TEST(SerialPort, ReconnectsWhenTheDeviceComesBack) {
  ManualClock clock;
  const std::string link = ::testing::TempDir() + "cyclops-serial-test-link";
  unlink(link.c_str());
  auto first = std::make_unique<Pty>();
  ASSERT_EQ(symlink(first->slave().c_str(), link.c_str()), 0);
  auto port = SerialPort::Open(link, {}, &clock);
  ASSERT_TRUE(port.ok()) << port.status().message();

  first->Close();  // unplugged
  std::array<std::uint8_t, 16> buffer{};
  const Result<std::size_t> gone = (*port)->Read(buffer, milliseconds(50));
  ASSERT_FALSE(gone.ok());
  EXPECT_NE(gone.status().message().find("disconnected"), std::string::npos);
  EXPECT_FALSE((*port)->connected());
  EXPECT_FALSE((*port)->Write(std::vector<std::uint8_t>{1}).ok());

  Pty second;  // plugged back in, under the same name
  unlink(link.c_str());
  ASSERT_EQ(symlink(second.slave().c_str(), link.c_str()), 0);
  EXPECT_FALSE((*port)->Read(buffer, milliseconds(0)).ok());  // still inside the backoff
  clock.Advance(milliseconds(150));
  EXPECT_TRUE((*port)->Read(buffer, milliseconds(0)).ok());  // reopened
  EXPECT_TRUE((*port)->connected());
  second.Send({0x42, 0x00});
  EXPECT_EQ(ReadFor(**port, 2), (std::vector<std::uint8_t>{0x42, 0x00}));
  EXPECT_EQ((*port)->reconnects(), 1u);
  unlink(link.c_str());
}

}  // namespace
}  // namespace cyclops::drivers

#include "pty_channel.hpp"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <system_error>

namespace cyclops::fw::host {
namespace {

[[noreturn]] void Fail(const std::string& what) {
  throw std::system_error(errno, std::generic_category(), what);
}

}  // namespace

PtyChannel PtyChannel::Open(const std::string& link_path) {
  const int master = posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (master < 0) {
    Fail("posix_openpt");
  }
  if (grantpt(master) != 0 || unlockpt(master) != 0) {
    Fail("grantpt/unlockpt");
  }
  const char* name = ptsname(master);
  if (name == nullptr) {
    Fail("ptsname");
  }
  std::string slave_path = name;
  // Holding the slave open keeps the master readable while no host is attached, and raw mode
  // stops the line discipline from echoing or translating bytes before the host configures it.
  const int slave = open(slave_path.c_str(), O_RDWR | O_NOCTTY);
  if (slave < 0) {
    Fail("open " + slave_path);
  }
  termios tio{};
  if (tcgetattr(slave, &tio) != 0) {
    Fail("tcgetattr");
  }
  cfmakeraw(&tio);
  if (tcsetattr(slave, TCSANOW, &tio) != 0) {
    Fail("tcsetattr");
  }
  if (!link_path.empty()) {
    unlink(link_path.c_str());
    if (symlink(slave_path.c_str(), link_path.c_str()) != 0) {
      Fail("symlink " + link_path);
    }
  }
  return PtyChannel(master, slave, slave_path, link_path);
}

PtyChannel::PtyChannel(int master_fd, int slave_fd, std::string slave_path, std::string link_path)
    : master_fd_(master_fd),
      slave_fd_(slave_fd),
      slave_path_(std::move(slave_path)),
      link_path_(std::move(link_path)) {}

PtyChannel::PtyChannel(PtyChannel&& other) noexcept
    : master_fd_(other.master_fd_),
      slave_fd_(other.slave_fd_),
      slave_path_(std::move(other.slave_path_)),
      link_path_(std::move(other.link_path_)),
      tx_(other.tx_),
      tx_head_(other.tx_head_),
      tx_size_(other.tx_size_) {
  other.master_fd_ = -1;
  other.slave_fd_ = -1;
  other.link_path_.clear();
}

PtyChannel::~PtyChannel() {
  if (!link_path_.empty()) {
    unlink(link_path_.c_str());
  }
  if (slave_fd_ >= 0) {
    close(slave_fd_);
  }
  if (master_fd_ >= 0) {
    close(master_fd_);
  }
}

std::size_t PtyChannel::Read(std::span<std::uint8_t> buffer) {
  const ssize_t n = read(master_fd_, buffer.data(), buffer.size());
  return n > 0 ? static_cast<std::size_t>(n) : 0;
}

void PtyChannel::Write(std::span<const std::uint8_t> bytes) {
  for (const std::uint8_t b : bytes) {
    if (tx_size_ == kTxRingSize) {
      return;  // the core never writes more than WritableBytes()
    }
    tx_[(tx_head_ + tx_size_) % kTxRingSize] = b;
    ++tx_size_;
  }
  Flush();
}

void PtyChannel::Flush() {
  while (tx_size_ > 0) {
    const std::size_t contiguous = std::min(tx_size_, kTxRingSize - tx_head_);
    const ssize_t n = write(master_fd_, tx_.data() + tx_head_, contiguous);
    if (n <= 0) {
      return;  // EAGAIN: the host is not reading; bytes wait in the ring
    }
    tx_head_ = (tx_head_ + static_cast<std::size_t>(n)) % kTxRingSize;
    tx_size_ -= static_cast<std::size_t>(n);
  }
}

}  // namespace cyclops::fw::host

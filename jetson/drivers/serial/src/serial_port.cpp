#include "cyclops/drivers/serial_port.hpp"

#include <libserialport.h>
#include <poll.h>
#include <sys/file.h>
#include <sys/stat.h>

#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>

namespace cyclops::drivers {
namespace {

const SteadyClock kSteadyClock;

Status ErrnoStatus(const std::string& path, int error) {
  switch (error) {
    case ENOENT:
    case ENODEV:
    case ENXIO:
      return {StatusCode::kNotFound, path + ": no such device"};
    case EACCES:
    case EPERM:
      return {StatusCode::kPermissionDenied,
              path + ": permission denied (is the user in the 'dialout' group?)"};
    case EBUSY:
    case EWOULDBLOCK:
      return {StatusCode::kUnavailable, path + ": busy (another process has the port open)"};
    case ENOTTY:
      return {StatusCode::kInvalidArgument, path + ": not a serial port"};
    default:
      return {StatusCode::kUnavailable, path + ": " + std::strerror(error)};
  }
}

// libserialport reports the OS error for SP_ERR_FAIL and a message of its own otherwise.
Status SpStatus(const std::string& path, const char* what, sp_return result) {
  if (result == SP_ERR_FAIL) {
    const int error = sp_last_error_code();
    if (error == ENOTTY) {
      return {StatusCode::kInvalidArgument,
              path + ": not a serial port (" + what + ": the device has no modem lines)"};
    }
    return ErrnoStatus(path, error);
  }
  if (result == SP_ERR_MEM) {
    return {StatusCode::kInternal, path + ": " + what + ": out of memory"};
  }
  return {StatusCode::kInvalidArgument, path + ": " + what + " failed"};
}

struct Opened {
  sp_port* port;
  int fd;
};

Result<Opened> OpenConfigured(const std::string& path, const SerialOptions& options) {
  // libserialport looks ports up by their /dev name in sysfs: resolve links first, so that
  // udev's /dev/serial/by-id names work.
  char resolved[PATH_MAX];
  if (realpath(path.c_str(), resolved) == nullptr) {
    return ErrnoStatus(path, errno);
  }
  struct stat info {};
  if (stat(resolved, &info) != 0) {
    return ErrnoStatus(path, errno);
  }
  if (!S_ISCHR(info.st_mode)) {
    return Status(StatusCode::kInvalidArgument, path + ": not a serial port (not a device)");
  }
  sp_port* port = nullptr;
  if (sp_get_port_by_name(resolved, &port) != SP_OK) {
    return Status(StatusCode::kInvalidArgument,
                  path + ": not a serial port (no tty entry for " + resolved + " in sysfs)");
  }
  auto fail = [&](Status status) {
    sp_close(port);
    sp_free_port(port);
    return status;
  };
  if (const sp_return r = sp_open(port, SP_MODE_READ_WRITE); r != SP_OK) {
    sp_free_port(port);
    return SpStatus(path, "open", r);
  }
  int fd = -1;
  if (sp_get_port_handle(port, &fd) != SP_OK || fd < 0) {
    return fail(Status(StatusCode::kInternal, path + ": no file descriptor"));
  }
  // One owner per port: a second Cyclops process (or a second link) would interleave frames.
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    return fail(ErrnoStatus(path, errno));
  }
  struct Setting {
    const char* what;
    sp_return result;
  };
  const Setting settings[] = {
      {"set baud rate", sp_set_baudrate(port, options.baud_rate)},
      {"set 8 data bits", sp_set_bits(port, 8)},
      {"set no parity", sp_set_parity(port, SP_PARITY_NONE)},
      {"set 1 stop bit", sp_set_stopbits(port, 1)},
      {"set no flow control", sp_set_flowcontrol(port, SP_FLOWCONTROL_NONE)},
  };
  for (const Setting& s : settings) {
    if (s.result != SP_OK) {
      return fail(SpStatus(path, s.what, s.result));
    }
  }
  // Whatever arrived before we opened belongs to nobody.
  sp_flush(port, SP_BUF_BOTH);
  return Opened{port, fd};
}

}  // namespace

Result<std::unique_ptr<SerialPort>> SerialPort::Open(const std::string& path,
                                                     const SerialOptions& options,
                                                     const Clock* clock) {
  Result<Opened> opened = OpenConfigured(path, options);
  if (!opened.ok()) {
    return opened.status();
  }
  return std::unique_ptr<SerialPort>(new SerialPort(
      path, options, clock != nullptr ? *clock : kSteadyClock, opened->port, opened->fd));
}

SerialPort::SerialPort(std::string path, const SerialOptions& options, const Clock& clock,
                       sp_port* port, int fd)
    : path_(std::move(path)), options_(options), clock_(clock), port_(port), fd_(fd) {}

SerialPort::~SerialPort() {
  if (port_ != nullptr) {
    sp_close(port_);
    sp_free_port(port_);
  }
}

void SerialPort::Disconnect(const std::string& why) {
  sp_close(port_);
  sp_free_port(port_);
  port_ = nullptr;
  fd_ = -1;
  disconnect_reason_ = why;
  backoff_ = options_.reconnect_initial;
  next_attempt_ = clock_.Now() + backoff_;
}

bool SerialPort::TryReconnect() {
  if (clock_.Now() < next_attempt_) {
    return false;
  }
  Result<Opened> opened = OpenConfigured(path_, options_);
  if (!opened.ok()) {
    disconnect_reason_ = opened.status().message();
    backoff_ = std::min(backoff_ * 2, options_.reconnect_max);
    next_attempt_ = clock_.Now() + backoff_;
    return false;
  }
  port_ = opened->port;
  fd_ = opened->fd;
  ++reconnects_;
  return true;
}

Result<std::size_t> SerialPort::Read(std::span<std::uint8_t> buffer,
                                     std::chrono::milliseconds timeout) {
  if (port_ == nullptr && !TryReconnect()) {
    return Status(StatusCode::kUnavailable,
                  path_ + ": disconnected (" + disconnect_reason_ + "); reconnecting");
  }
  pollfd fd{fd_, POLLIN, 0};
  const int ready = poll(&fd, 1, static_cast<int>(timeout.count()));
  if (ready < 0) {
    return errno == EINTR ? Result<std::size_t>(std::size_t{0})
                          : Result<std::size_t>(ErrnoStatus(path_, errno));
  }
  if (ready == 0) {
    return std::size_t{0};
  }
  const sp_return n = sp_nonblocking_read(port_, buffer.data(), buffer.size());
  if (n < 0) {
    Status status = SpStatus(path_, "read", n);
    Disconnect(status.message());
    return status;
  }
  // Readable (or hung up) yet nothing to read: the other end is gone, as a pty whose master
  // closed or a USB adapter that was pulled.
  if (n == 0) {
    Disconnect("hung up");
    return Status(StatusCode::kUnavailable, path_ + ": disconnected (hung up)");
  }
  return static_cast<std::size_t>(n);
}

Status SerialPort::Write(std::span<const std::uint8_t> bytes) {
  if (port_ == nullptr) {
    return {StatusCode::kUnavailable, path_ + ": disconnected (" + disconnect_reason_ + ")"};
  }
  const auto timeout_ms = static_cast<unsigned>(options_.write_timeout.count());
  const sp_return n = sp_blocking_write(port_, bytes.data(), bytes.size(), timeout_ms);
  if (n < 0) {
    Status status = SpStatus(path_, "write", n);
    Disconnect(status.message());
    return status;
  }
  if (static_cast<std::size_t>(n) != bytes.size()) {
    return {StatusCode::kDeadlineExceeded, path_ + ": write timed out after " + std::to_string(n) +
                                               " of " + std::to_string(bytes.size()) + " bytes"};
  }
  return Status::Ok();
}

}  // namespace cyclops::drivers

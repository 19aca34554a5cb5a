#pragma once

// Runs a firmware image on QEMU's mps2-an500 with UART0 on a pty, for the firmware-in-the-loop
// tests: starts the emulator, finds the pty it announces, and stops it at the end.

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <regex>
#include <stdexcept>
#include <string>
#include <thread>

extern char** environ;

namespace cyclops::fil {

class QemuMachine {
 public:
  explicit QemuMachine(const std::string& image) {
    int out[2];
    if (pipe(out) != 0) {
      throw std::runtime_error("pipe");
    }
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
    posix_spawn_file_actions_adddup2(&actions, out[1], STDERR_FILENO);
    posix_spawn_file_actions_addclose(&actions, out[0]);
    const char* argv[] = {CYCLOPS_QEMU_SYSTEM_ARM,
                          "-M",
                          "mps2-an500",
                          "-display",
                          "none",
                          "-monitor",
                          "none",
                          "-serial",
                          "pty",
                          "-semihosting-config",
                          "enable=on,target=native",
                          "-kernel",
                          image.c_str(),
                          nullptr};
    const int rc = posix_spawn(&pid_, CYCLOPS_QEMU_SYSTEM_ARM, &actions, nullptr,
                               const_cast<char* const*>(argv), environ);
    posix_spawn_file_actions_destroy(&actions);
    close(out[1]);
    if (rc != 0) {
      close(out[0]);
      throw std::runtime_error("cannot start " CYCLOPS_QEMU_SYSTEM_ARM);
    }
    output_ = fdopen(out[0], "r");
    // "char device redirected to /dev/pts/N (label serial0)"
    const std::regex announced("redirected to (/dev/pts/[0-9]+)");
    char line[512];
    while (std::fgets(line, sizeof line, output_) != nullptr) {
      std::cmatch match;
      if (std::regex_search(line, match, announced)) {
        pty_ = match[1];
        break;
      }
    }
    if (pty_.empty()) {
      throw std::runtime_error("QEMU did not announce its pty");
    }
  }
  ~QemuMachine() {
    kill(pid_, SIGTERM);
    waitpid(pid_, nullptr, 0);
    if (output_ != nullptr) {
      std::fclose(output_);
    }
  }
  QemuMachine(const QemuMachine&) = delete;
  QemuMachine& operator=(const QemuMachine&) = delete;

  const std::string& pty() const { return pty_; }

 private:
  pid_t pid_ = 0;
  FILE* output_ = nullptr;
  std::string pty_;
};

}  // namespace cyclops::fil

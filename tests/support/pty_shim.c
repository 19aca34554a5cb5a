// Test-only LD_PRELOAD shim that lets Debian's libserialport 0.1.1 open a Linux pseudo-terminal,
// so tests drive the real libserialport code path against a pty.
//
// libserialport looks a port up in sysfs (lstat and readlink of /sys/class/tty/<name>), which
// has no entry for /dev/pts/N, and reads the modem lines with TIOCMGET, which a pty refuses with
// ENOTTY. The shim points the sysfs lookups at the ptmx entry (a virtual tty) and answers the
// modem-line ioctls with fixed lines (DTR, RTS, CTS, DSR) when the kernel says ENOTTY. Real serial
// ports have both, so the shim changes nothing for them. Never used outside tests.
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <unistd.h>

static const char kPtsPrefix[] = "/sys/class/tty/pts/";
static const char kPtmx[] = "/sys/class/tty/ptmx";

// Rewrites /sys/class/tty/pts/<N>[rest] to /sys/class/tty/ptmx[rest]; returns `path` otherwise.
static const char* Redirect(const char* path, char* scratch, size_t size) {
  if (path == NULL || strncmp(path, kPtsPrefix, sizeof kPtsPrefix - 1) != 0) {
    return path;
  }
  const char* rest = path + sizeof kPtsPrefix - 1;
  while (*rest >= '0' && *rest <= '9') {
    ++rest;
  }
  snprintf(scratch, size, "%s%s", kPtmx, rest);
  return scratch;
}

int __lxstat(int version, const char* path, struct stat* buf) {
  static int (*real)(int, const char*, struct stat*);
  if (real == NULL) {
    *(void**)&real = dlsym(RTLD_NEXT, "__lxstat");
  }
  char scratch[4096];
  return real(version, Redirect(path, scratch, sizeof scratch), buf);
}

int lstat(const char* path, struct stat* buf) {
  static int (*real)(const char*, struct stat*);
  if (real == NULL) {
    *(void**)&real = dlsym(RTLD_NEXT, "lstat");
  }
  char scratch[4096];
  return real(Redirect(path, scratch, sizeof scratch), buf);
}

ssize_t readlink(const char* path, char* buf, size_t size) {
  static ssize_t (*real)(const char*, char*, size_t);
  if (real == NULL) {
    *(void**)&real = dlsym(RTLD_NEXT, "readlink");
  }
  char scratch[4096];
  return real(Redirect(path, scratch, sizeof scratch), buf, size);
}

int ioctl(int fd, unsigned long request, ...) {
  static int (*real)(int, unsigned long, ...);
  if (real == NULL) {
    *(void**)&real = dlsym(RTLD_NEXT, "ioctl");
  }
  va_list args;
  va_start(args, request);
  void* arg = va_arg(args, void*);
  va_end(args);
  const int result = real(fd, request, arg);
  if (result == -1 && errno == ENOTTY &&
      (request == TIOCMGET || request == TIOCMSET || request == TIOCMBIS || request == TIOCMBIC)) {
    if (request == TIOCMGET && arg != NULL) {
      *(int*)arg = TIOCM_DTR | TIOCM_RTS | TIOCM_CTS | TIOCM_DSR;
    }
    errno = 0;
    return 0;
  }
  return result;
}

// Test-only LD_PRELOAD shim that lets Debian's libserialport 0.1.1 open a Linux pseudo-terminal,
// so tests drive the real libserialport code path against a pty.
//
// libserialport looks a port up in sysfs (lstat and readlink of /sys/class/tty/<name>), which
// has no entry for /dev/pts/N, and reads the modem lines with TIOCMGET, which a pty refuses with
// ENOTTY. The shim points the sysfs lookups at the ptmx entry (a virtual tty) and answers the
// modem-line ioctls with fixed lines (DTR, RTS, CTS, DSR) when the kernel says ENOTTY. Real serial
// ports have both, so the shim changes nothing for them. Under qemu-user (the jetson preset's
// tests), whose 7.2 does not translate the termios2 ioctls libserialport sets the baud rate with
// (ENOSYS), it carries them out with the plain termios ones, which a pty's speed ignores anyway.
// Never used outside tests.
#define _GNU_SOURCE
#include <asm/termbits.h>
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

// The speed the last termios2 call set: what the next one reads back.
static speed_t g_termios2_speed = 9600;

static int Termios2ByTermios(int (*real)(int, unsigned long, ...), int fd, unsigned long request,
                             struct termios2* t2) {
  struct termios t;
  if (request == TCGETS2) {
    if (real(fd, TCGETS, &t) != 0) {
      return -1;
    }
    t2->c_iflag = t.c_iflag;
    t2->c_oflag = t.c_oflag;
    t2->c_cflag = (t.c_cflag & ~(tcflag_t)CBAUD) | BOTHER;
    t2->c_lflag = t.c_lflag;
    t2->c_line = t.c_line;
    memcpy(t2->c_cc, t.c_cc, sizeof t2->c_cc);
    t2->c_ispeed = g_termios2_speed;
    t2->c_ospeed = g_termios2_speed;
    return 0;
  }
  t.c_iflag = t2->c_iflag;
  t.c_oflag = t2->c_oflag;
  t.c_cflag = (t2->c_cflag & ~(tcflag_t)CBAUD) | B38400;
  t.c_lflag = t2->c_lflag;
  t.c_line = t2->c_line;
  memcpy(t.c_cc, t2->c_cc, sizeof t.c_cc);
  const unsigned long plain = request == TCSETS2 ? TCSETS : request == TCSETSW2 ? TCSETSW : TCSETSF;
  if (real(fd, plain, &t) != 0) {
    return -1;
  }
  g_termios2_speed = t2->c_ospeed;
  return 0;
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
  if (result == -1 && errno == ENOSYS && arg != NULL &&
      (request == TCGETS2 || request == TCSETS2 || request == TCSETSW2 || request == TCSETSF2)) {
    return Termios2ByTermios(real, fd, request, (struct termios2*)arg);
  }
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

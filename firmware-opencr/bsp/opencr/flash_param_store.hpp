#pragma once

#include "cyclops/fw/hal/param_store.hpp"
#include "watchdogs.hpp"

namespace cyclops::fw::opencr {

// The parameter image in flash sector 3 (board.hpp). Reading is a copy from the mapped flash;
// writing erases the sector and programs 32-bit words, from code in RAM that keeps feeding the
// watchdog while the flash is busy: a single-bank F746 stalls every fetch from flash during an
// erase, which takes up to a second or two for 32 KiB.
class FlashParamStore final : public hal::ParamStore {
 public:
  explicit FlashParamStore(WatchdogFeed feed) : feed_(feed) {}
  bool Read(std::span<std::uint8_t> out) override;
  bool Write(std::span<const std::uint8_t> image) override;

 private:
  WatchdogFeed feed_;
};

}  // namespace cyclops::fw::opencr

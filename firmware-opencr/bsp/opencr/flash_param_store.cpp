#include "flash_param_store.hpp"

#include <algorithm>
#include <cstring>

#include "../cortex_m/cortex_m.hpp"
#include "board.hpp"
#include "stm32f746.hpp"

namespace cyclops::fw::opencr {
namespace {

using stm32::flash_regs;
namespace flash = stm32::flash;

// Runs from RAM (.ramfunc, copied with .data) and touches only registers: no flash fetch,
// not even a call, while the flash is busy.
__attribute__((section(".ramfunc"), noinline)) bool WaitIdle(WatchdogFeed feed) {
  volatile std::uint32_t& sr = *reinterpret_cast<volatile std::uint32_t*>(0x40023C0Cu);
  while ((sr & flash::kSrBsy) != 0) {
    *feed.reg = feed.value;
  }
  const bool ok = (sr & flash::kSrErrors) == 0;
  sr = flash::kSrErrors;  // write 1 to clear
  return ok;
}
static_assert(offsetof(stm32::Flash, sr) == 0x0C);

}  // namespace

bool FlashParamStore::Read(std::span<std::uint8_t> out) {
  std::memcpy(out.data(), reinterpret_cast<const void*>(board::kParamSectorAddress), out.size());
  return true;
}

bool FlashParamStore::Write(std::span<const std::uint8_t> image) {
  const cortex_m::CriticalSection no_interrupts;  // their handlers live in flash
  if ((flash_regs().cr & flash::kCrLock) != 0) {
    flash_regs().keyr = flash::kKey1;
    flash_regs().keyr = flash::kKey2;
  }
  bool ok = WaitIdle(feed_);
  flash_regs().cr = flash::kCrSer | flash::CrSnb(board::kParamSector) | flash::kCrPsize32;
  flash_regs().cr |= flash::kCrStrt;
  ok = WaitIdle(feed_) && ok;
  flash_regs().cr = flash::kCrPg | flash::kCrPsize32;
  auto* word = reinterpret_cast<volatile std::uint32_t*>(board::kParamSectorAddress);
  for (std::size_t i = 0; i < image.size() && ok; i += 4) {
    std::uint32_t value = 0xFFFFFFFFu;
    std::memcpy(&value, image.data() + i, std::min<std::size_t>(4, image.size() - i));
    word[i / 4] = value;
    cortex_m::DataSyncBarrier();
    ok = WaitIdle(feed_);
  }
  flash_regs().cr = flash::kCrLock;
  return ok && std::memcmp(reinterpret_cast<const void*>(board::kParamSectorAddress), image.data(),
                           image.size()) == 0;
}

}  // namespace cyclops::fw::opencr

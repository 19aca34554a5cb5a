#include "micros_clock.hpp"

#include "board.hpp"
#include "stm32f746.hpp"

namespace cyclops::fw::opencr {

void MicrosClock::Start() {
  stm32::rcc_regs().apb1enr |= stm32::rcc::kApb1Tim5;
  stm32::Tim& t = stm32::tim5();
  t.psc = board::kMicrosPrescaler;
  t.arr = 0xFFFFFFFFu;
  t.egr = 1;
  t.cr1 = 1;
}

std::uint32_t MicrosClock::Now32() {
  return stm32::tim5().cnt;
}

std::uint64_t MicrosClock::NowUs() const {
  const std::uint32_t now = Now32();
  if (now < last_) {
    high_ += 1ull << 32;
  }
  last_ = now;
  return high_ | now;
}

}  // namespace cyclops::fw::opencr

#include "pwm.hpp"

#include "board.hpp"
#include "stm32f746.hpp"
#include "system.hpp"

namespace cyclops::fw::opencr {
namespace {

constexpr std::uint32_t kPwmMode1 = 0x6u;  // OCxM 110: active while CNT < CCRx
constexpr std::uint32_t kPreload = 1u << 3;

stm32::Tim& TimerOf(TimerPulse::Channel channel) {
  return channel == TimerPulse::Channel::kServoTim2Ch3 ? stm32::tim2() : stm32::tim9();
}

}  // namespace

TimerPulse::TimerPulse(Channel channel, std::uint16_t initial_us) : channel_(channel) {
  EnableGpioPort('A');
  stm32::Tim& t = TimerOf(channel);
  if (channel == Channel::kServoTim2Ch3) {
    stm32::rcc_regs().apb1enr |= stm32::rcc::kApb1Tim2;
    ConfigureAlternate('A', 2, 1);  // PA2 TIM2_CH3, Arduino D6
    t.psc = board::kServoPrescaler;
    t.ccmr2 = (t.ccmr2 & ~0xFFu) | (kPwmMode1 << 4) | kPreload;  // channel 3
    t.ccr[2] = initial_us;
    t.ccer |= 1u << 8;  // CC3E
  } else {
    stm32::rcc_regs().apb2enr |= stm32::rcc::kApb2Tim9;
    ConfigureAlternate('A', 3, 3);  // PA3 TIM9_CH2, Arduino D9
    t.psc = board::kEscPrescaler;
    t.ccmr1 = (t.ccmr1 & ~0xFF00u) | (kPwmMode1 << 12) | (kPreload << 8);  // channel 2
    t.ccr[1] = initial_us;
    t.ccer |= 1u << 4;  // CC2E
  }
  t.arr = board::kPwmPeriodUs - 1;
  t.egr = 1;                      // load PSC, ARR and CCR now
  t.cr1 = (1u << 7) | (1u << 0);  // ARPE, CEN
}

void TimerPulse::SetPulseUs(std::uint16_t pulse_us) {
  // Preloaded: takes effect at the next period, never mid-pulse.
  if (channel_ == Channel::kServoTim2Ch3) {
    stm32::tim2().ccr[2] = pulse_us;
  } else {
    stm32::tim9().ccr[1] = pulse_us;
  }
}

}  // namespace cyclops::fw::opencr

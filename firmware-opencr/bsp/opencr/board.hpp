#pragma once

// The OpenCR 1.0 as the firmware uses it: clock tree, pins and peripheral choices, as data.
// Board facts: ROBOTIS OpenCR 1.0 (STM32F746ZGT6, 25 MHz HSE); pins of the original trucks
// (shared/reference/original-implementation.md §4.1; docs/firmware.md has the wiring).

#include <cstdint>

namespace cyclops::fw::opencr::board {

// Clock tree: HSE 25 MHz / M 25 * N 432 = 432 MHz VCO; / P 2 = 216 MHz SYSCLK; / Q 9 = 48 MHz
// for USB. AHB 216 MHz, APB1 /4 = 54 MHz (its timers x2 = 108 MHz), APB2 /2 = 108 MHz (timers
// 216 MHz). 216 MHz needs voltage scale 1 with over-drive, and 7 flash wait states.
inline constexpr std::uint32_t kHseHz = 25'000'000;
inline constexpr std::uint32_t kPllM = 25;
inline constexpr std::uint32_t kPllN = 432;
inline constexpr std::uint32_t kPllP = 2;
inline constexpr std::uint32_t kPllQ = 9;
inline constexpr std::uint32_t kSysClockHz = kHseHz / kPllM * kPllN / kPllP;
inline constexpr std::uint32_t kUsbClockHz = kHseHz / kPllM * kPllN / kPllQ;
inline constexpr std::uint32_t kApb1Hz = kSysClockHz / 4;
inline constexpr std::uint32_t kApb2Hz = kSysClockHz / 2;
inline constexpr std::uint32_t kApb1TimerHz = 2 * kApb1Hz;
inline constexpr std::uint32_t kApb2TimerHz = 2 * kApb2Hz;
inline constexpr std::uint32_t kFlashWaitStates = 7;
static_assert(kSysClockHz == 216'000'000 && kUsbClockHz == 48'000'000);
static_assert(kHseHz / kPllM >= 1'000'000 && kHseHz / kPllM <= 2'000'000, "PLL input 1-2 MHz");

// The link: USART6 on the Arduino header, PC6 TX (D1) / PC7 RX (D0), AF8, clocked from APB2.
inline constexpr std::uint32_t kLinkBaud = 921'600;
inline constexpr std::uint32_t kLinkBrr =
    (kApb2Hz + kLinkBaud / 2) / kLinkBaud;  // x16 oversampling
inline constexpr std::uint32_t kLinkActualBaud = kApb2Hz / kLinkBrr;
static_assert(kLinkBrr == 117);
// Within 1 % of the nominal rate (here 0.16 %), as the UART at the far end expects.
static_assert(kLinkActualBaud > kLinkBaud * 99 / 100 && kLinkActualBaud < kLinkBaud * 101 / 100);

// 50 Hz servo-style PWM with 1 us resolution: the timer counts microseconds to 20,000.
inline constexpr std::uint32_t kPwmPeriodUs = 20'000;
// Steering servo: PA2, TIM2 channel 3, AF1 (Arduino D6). TIM2 runs on the APB1 timer clock.
inline constexpr std::uint32_t kServoPrescaler = kApb1TimerHz / 1'000'000 - 1;
// ESC: PA3, TIM9 channel 2, AF3 (Arduino D9). TIM9 runs on the APB2 timer clock.
inline constexpr std::uint32_t kEscPrescaler = kApb2TimerHz / 1'000'000 - 1;
static_assert(kServoPrescaler == 107 && kEscPrescaler == 215);

// The microsecond clock: TIM5, 32 bits, on the APB1 timer clock.
inline constexpr std::uint32_t kMicrosPrescaler = kApb1TimerHz / 1'000'000 - 1;

// Wheel encoder: channel A on PB4 (EXTI4, both edges, x2 decoding), channel B on PG6 (read in
// the interrupt for the direction), as the original trucks were wired.
inline constexpr char kEncoderAPort = 'B';
inline constexpr int kEncoderAPin = 4;
inline constexpr char kEncoderBPort = 'G';
inline constexpr int kEncoderBPin = 6;

// LEDs: USER1..USER4 on PG12, PE5, PE4, PG10 (active low); STATUS on PG9 (active high).
inline constexpr char kStatusLedPort = 'G';
inline constexpr int kStatusLedPin = 9;

// Parameters live in flash sector 3 (0x08018000, 32 KiB), which neither the ROBOTIS
// bootloader (sectors 0-2) nor either image (the bare one stays within sectors 0-2, the
// application starts at sector 5) uses.
inline constexpr std::uint32_t kParamSector = 3;
inline constexpr std::uint32_t kParamSectorAddress = 0x08018000u;

}  // namespace cyclops::fw::opencr::board

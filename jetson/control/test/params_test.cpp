// Every control parameter table accepts its struct's defaults: a default out of its own range
// would refuse to start a truck configured with nothing.

#include <gtest/gtest.h>

#include "cyclops/control/lateral/lane_keeping.hpp"
#include "cyclops/control/lateral/path_memory.hpp"
#include "cyclops/control/lateral/trailer_follow.hpp"
#include "cyclops/control/longitudinal/emergency_braking.hpp"
#include "cyclops/control/longitudinal/gap_controller.hpp"
#include "cyclops/control/longitudinal/speed_profile.hpp"
#include "cyclops/control/supervisor/link_latency.hpp"
#include "cyclops/control/supervisor/link_quality.hpp"
#include "cyclops/control/supervisor/supervisor.hpp"

namespace cyclops::control {
namespace {

template <class P>
void ExpectDefaultsValid(const ParamTable<P>& table) {
  const Status s = ValidateParams(P{}, table);
  EXPECT_TRUE(s.ok()) << table.section << ": " << s.message();
  EXPECT_FALSE(table.rows.empty()) << table.section;
}

TEST(ControlParams, DefaultsAreWithinTheirTables) {
  ExpectDefaultsValid(LaneKeepingParamTable());
  ExpectDefaultsValid(TrailerFollowParamTable());
  ExpectDefaultsValid(PathMemoryParamTable());
  ExpectDefaultsValid(GapControllerParamTable());
  ExpectDefaultsValid(SpeedProfileParamTable());
  ExpectDefaultsValid(EmergencyBrakingParamTable());
  ExpectDefaultsValid(SupervisorParamTable());
  ExpectDefaultsValid(LinkQualityParamTable());
  ExpectDefaultsValid(LinkLatencyParamTable());
}

TEST(ControlParams, RelationsNameTheKey) {
  LinkQualityParams q;
  q.min_samples = q.window_samples + 1;
  EXPECT_EQ(ValidateParams(q, LinkQualityParamTable()).message(),
            "predecessor_link.min_samples: must not exceed window_samples");
  EmergencyBrakingParams b;
  b.comfort_decel_mps2 = b.brake_decel_mps2 + 0.1;
  EXPECT_EQ(ValidateParams(b, EmergencyBrakingParamTable()).message(),
            "emergency_braking.comfort_decel_mps2: must not exceed brake_decel_mps2");
}

}  // namespace
}  // namespace cyclops::control

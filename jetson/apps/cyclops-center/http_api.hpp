#pragma once

// cyclops-center's HTTP face, for the dashboard and the command line:
//   GET  /                 the dashboard
//   GET  /uplot.js, /uplot.css  the plotting library the dashboard loads (uPlot, built in)
//   GET  /api/status       CenterService::Snapshot as JSON
//   POST /api/targets      {"speed_mps": x, "gap_m": y}  (either may be left out)
//   POST /api/estop        the platoon's emergency stop
//   POST /api/clear        clears it
//   GET  /api/viewer       {"foxglove_url": "ws://HOST:PORT"}: where the live Foxglove server
//                          is (the dashboard's data), or null without one
// Errors answer 400 with {"error": reason}.

#include <httplib.h>

#include "center_service.hpp"
#include "cyclops/common/clock.hpp"

namespace cyclops::apps {

void AddRoutes(httplib::Server& server, CenterService& center, const Clock& clock,
               const std::string& foxglove_url = "");

}  // namespace cyclops::apps

#include "cyclops/sim/report.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

namespace cyclops::sim {
namespace {

// Fixed precision, and an empty field for "not applicable" (the leader's gap).
void Field(std::string& line, double value, int decimals) {
  if (!line.empty()) {
    line += ',';
  }
  if (std::isnan(value)) {
    return;
  }
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  // "-0.000000" and "0.000000" are the same number; print it one way.
  if (std::string_view(buffer).find_first_not_of("-0.") == std::string_view::npos) {
    std::snprintf(buffer, sizeof buffer, "%.*f", decimals, 0.0);
  }
  line += buffer;
}

Status WriteFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) {
    return Status(StatusCode::kUnavailable, path + ": cannot write the file");
  }
  return Status::Ok();
}

}  // namespace

Status WriteCsv(const RunRecord& record, const std::string& dir) {
  for (std::size_t i = 0; i < record.trucks.size(); ++i) {
    std::string text =
        "t_s,x_m,y_m,heading_rad,trailer_heading_rad,speed_mps,speed_ref_mps,gap_m,gap_ref_m,"
        "lateral_error_m,trailer_lateral_error_m,lane_offset_est_m,steer_cmd_rad,steer_rad,mode,"
        "faults,"
        "in_curve\n";
    for (const Sample& s : record.samples[i]) {
      std::string line;
      Field(line, s.t_s, 3);
      Field(line, s.x_m, 5);
      Field(line, s.y_m, 5);
      Field(line, s.heading_rad, 5);
      Field(line, s.trailer_heading_rad, 5);
      Field(line, s.speed_mps, 4);
      Field(line, s.speed_ref_mps, 4);
      Field(line, s.gap_m, 5);
      Field(line, s.gap_ref_m, 5);
      Field(line, s.lateral_error_m, 5);
      Field(line, s.trailer_lateral_error_m, 5);
      Field(line, s.lane_offset_estimate_m, 5);
      Field(line, s.steer_cmd_rad, 5);
      Field(line, s.steer_rad, 5);
      line += ',';
      line += ToString(s.mode);
      line += ',';
      line += FaultNames(s.faults);
      line += s.in_curve ? ",1\n" : ",0\n";
      text += line;
    }
    if (Status st = WriteFile(dir + "/" + record.trucks[i].name + ".csv", text); !st.ok()) {
      return st;
    }
  }
  return Status::Ok();
}

std::string SummaryJson(const RunRecord& record) {
  using nlohmann::json;
  json trucks = json::object();
  for (std::size_t i = 0; i < record.trucks.size(); ++i) {
    const TruckMetrics& m = record.trucks[i];
    json changes = json::array();
    for (const ModeChange& c : m.mode_changes) {
      changes.push_back({{"t_s", c.t_s},
                         {"from", ToString(c.from)},
                         {"to", ToString(c.to)},
                         {"cause", FaultNames(c.cause)}});
    }
    const bool follower = i > 0;
    trucks[m.name] = {
        {"id", m.id},
        {"lateral_error_rms_m", m.lateral_error_rms_m},
        {"lateral_error_max_m", m.lateral_error_max_m},
        {"gap_error_rms_m", follower ? json(m.gap_error_rms_m) : json(nullptr)},
        {"gap_error_max_m", follower ? json(m.gap_error_max_m) : json(nullptr)},
        {"min_gap_m", follower ? json(m.min_gap_m) : json(nullptr)},
        {"min_gap_fraction", follower ? json(m.min_gap_fraction) : json(nullptr)},
        {"final_speed_mps", m.final_speed_mps},
        {"final_lane_use", m.final_lane_use},
        {"lane_departures", m.lane_departures_s.size()},
        {"lane_departure_times_s", m.lane_departures_s},
        {"collisions", m.collisions_s.size()},
        {"collision_times_s", m.collisions_s},
        {"speed_max_mps", m.speed_max_mps},
        {"decel_max_mps2", m.decel_max_mps2},
        {"mode_changes", changes},
    };
    if (m.perception) {
      const PerceptionMetrics& p = *m.perception;
      trucks[m.name]["perception"] = {
          {"frames", p.frames},
          {"lane_valid", p.lane_valid},
          {"lane_error_rms_m", p.lane_error_rms_m},
          {"heading_error_rms_rad", p.heading_error_rms_rad},
          {"scans", p.scans},
          {"scans_rejected", p.scans_rejected},
          {"trailer_measured", p.trailer_measured},
          {"gap_error_rms_m", follower ? json(p.gap_error_rms_m) : json(nullptr)},
          {"camera_unhealthy_s", p.camera_unhealthy_s},
      };
    }
  }
  json onsets = json::array();
  for (const FaultOnset& o : record.onsets) {
    onsets.push_back({{"kind", o.kind},
                      {"truck", o.truck},
                      {"t_s", o.t_s},
                      {"s_m", o.s_m},
                      {"x_m", o.x_m},
                      {"y_m", o.y_m}});
  }
  json summary = {
      {"scenario", record.scenario},
      {"seed", record.seed},
      {"sim_time_s", record.sim_time_s},
      {"startup_s", std::isnan(record.startup_s) ? json(nullptr) : json(record.startup_s)},
      {"wall_time_s", record.wall_time_s},
      {"real_time_factor", record.real_time_factor()},
      {"string_stability_ratios", record.string_stability_ratios},
      {"peak_gap_error_ratios", record.peak_gap_error_ratios},
      {"v2v", {{"sent", record.v2v_sent}, {"lost", record.v2v_lost}}},
      {"onsets", onsets},
      {"trucks", trucks},
  };
  if (record.viewer) {
    // What the run gave its viewer (an MCAP file's expected contents: tests/viewers).
    json channels = json::array();
    for (const ViewerChannelCount& c : record.viewer->channels) {
      channels.push_back({{"topic", c.topic},
                          {"schema_name", c.schema_name},
                          {"schema_encoding", c.schema_encoding},
                          {"message_encoding", c.message_encoding},
                          {"messages", c.messages}});
    }
    summary["viewer"] = {{"channels", channels},
                         {"start_ns", record.viewer->start_ns},
                         {"end_ns", record.viewer->end_ns}};
  }
  return summary.dump(2) + "\n";
}

Status WriteSummary(const RunRecord& record, const std::string& path) {
  return WriteFile(path, SummaryJson(record));
}

}  // namespace cyclops::sim

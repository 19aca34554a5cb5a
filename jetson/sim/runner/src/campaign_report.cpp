#include "cyclops/sim/campaign_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <sstream>

#include "cyclops/sim/track.hpp"

namespace cyclops::sim {
namespace {

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) {
    out.push_back(cell);
  }
  if (!line.empty() && line.back() == ',') {
    out.emplace_back();
  }
  return out;
}

// One row of the merged table, by column name.
class Row {
 public:
  Row(const std::map<std::string, std::size_t>& columns, std::vector<std::string> cells)
      : columns_(columns), cells_(std::move(cells)) {}
  const std::string& Text(const std::string& column) const {
    static const std::string kEmpty;
    const auto it = columns_.find(column);
    return it == columns_.end() || it->second >= cells_.size() ? kEmpty : cells_[it->second];
  }
  std::optional<double> Number(const std::string& column) const {
    const std::string& t = Text(column);
    if (t.empty()) {
      return std::nullopt;
    }
    char* end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    return end != t.c_str() ? std::optional(v) : std::nullopt;
  }
  bool passed() const { return Text("verdict") == "pass"; }

 private:
  const std::map<std::string, std::size_t>& columns_;
  std::vector<std::string> cells_;
};

std::string Fixed(double v, int decimals) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  return buffer;
}

// The kind a case belongs to: its name up to the first '/' (jetson_crash/FV1 -> jetson_crash).
std::string KindOf(const std::string& case_name) {
  return case_name.substr(0, case_name.find('/'));
}

struct Tally {
  std::size_t runs = 0;
  std::size_t failed = 0;
  std::size_t departures = 0;
  std::size_t collisions = 0;
  double min_gap_fraction = std::numeric_limits<double>::infinity();
  double lane_use = 0.0;
  std::map<double, std::size_t> failed_by_speed;

  void Add(const Row& r) {
    ++runs;
    if (!r.passed()) {
      ++failed;
    }
    departures += static_cast<std::size_t>(r.Number("lane_departures").value_or(0.0));
    collisions += static_cast<std::size_t>(r.Number("collisions").value_or(0.0));
    if (const auto f = r.Number("min_gap_fraction"); f && *f > 0.0) {
      min_gap_fraction = std::min(min_gap_fraction, *f);
    }
    lane_use = std::max(lane_use, r.Number("final_lane_use_max").value_or(0.0));
    if (!r.passed()) {
      ++failed_by_speed[r.Number("target_speed_mps").value_or(0.0)];
    }
  }
};

std::string TallyRow(const std::string& name, const Tally& t) {
  std::string by_speed;
  for (const auto& [speed, n] : t.failed_by_speed) {
    by_speed += (by_speed.empty() ? "" : ", ") + std::to_string(n) + " at " + Fixed(speed, 1);
  }
  return "| " + name + " | " + std::to_string(t.runs) + " | " + std::to_string(t.failed) + " | " +
         std::to_string(t.departures) + " | " + std::to_string(t.collisions) + " | " +
         (std::isfinite(t.min_gap_fraction) ? Fixed(100.0 * t.min_gap_fraction, 0) + "%" : "-") +
         " | " + Fixed(100.0 * t.lane_use, 0) + "% | " + (by_speed.empty() ? "-" : by_speed) +
         " |\n";
}

// The track drawn to fit the picture, with every onset: passes small and grey, failures red.
Status DrawMap(const Sweep& sweep, const std::vector<Row>& rows, const std::string& path) {
  const Scenario& scenario = sweep.cases.front().scenario;
  Result<Track> track = Track::Load(scenario.track_file);
  if (!track.ok()) {
    return track.status();
  }
  double lo_x = std::numeric_limits<double>::infinity();
  double lo_y = lo_x;
  double hi_x = -lo_x;
  double hi_y = -lo_x;
  for (const Road& road : track->roads()) {
    const auto samples = static_cast<std::size_t>(std::floor(road.length_m() / 0.1)) + 1;
    for (std::size_t i = 0; i < samples; ++i) {
      for (const Marking& m : road.markings()) {
        const Vec2 p = road.PointAt(static_cast<double>(i) * 0.1, m.offset_m);
        lo_x = std::min(lo_x, p.x_m);
        hi_x = std::max(hi_x, p.x_m);
        lo_y = std::min(lo_y, p.y_m);
        hi_y = std::max(hi_y, p.y_m);
      }
    }
  }
  constexpr int kWidth = 1400;
  constexpr int kMargin = 60;
  const double scale = (kWidth - 2 * kMargin) / std::max(hi_x - lo_x, 1e-3);
  const int height = static_cast<int>((hi_y - lo_y) * scale) + 2 * kMargin + 40;
  cv::Mat img(height, kWidth, CV_8UC3, cv::Scalar(255, 255, 255));
  const auto pixel = [&](double x, double y) {
    return cv::Point(static_cast<int>(std::lround(kMargin + (x - lo_x) * scale)),
                     static_cast<int>(std::lround(height - kMargin - (y - lo_y) * scale)));
  };
  for (const Road& road : track->roads()) {
    for (const Marking& m : road.markings()) {
      constexpr double kStep_m = 0.05;
      const auto points = static_cast<std::size_t>(std::floor(road.length_m() / kStep_m)) + 1;
      std::vector<cv::Point> line;
      line.reserve(points);
      for (std::size_t i = 0; i < points; ++i) {
        const Vec2 p = road.PointAt(static_cast<double>(i) * kStep_m, m.offset_m);
        line.push_back(pixel(p.x_m, p.y_m));
      }
      cv::polylines(img, line, road.closed(), cv::Scalar(120, 120, 120), 1, cv::LINE_AA);
    }
  }
  std::size_t failed = 0;
  for (const bool failures : {false, true}) {
    for (const Row& r : rows) {
      const auto x = r.Number("onset_x_m");
      const auto y = r.Number("onset_y_m");
      if (!x || !y || r.passed() == failures) {
        continue;
      }
      if (failures) {
        ++failed;
        cv::circle(img, pixel(*x, *y), 6, cv::Scalar(30, 30, 220), 2, cv::LINE_AA);
      } else {
        cv::circle(img, pixel(*x, *y), 2, cv::Scalar(90, 170, 90), cv::FILLED, cv::LINE_AA);
      }
    }
  }
  const std::string title = "fault onsets: " + std::to_string(rows.size()) + " runs, " +
                            std::to_string(failed) + " failed (red rings); passes in green";
  cv::putText(img, title, cv::Point(kMargin, 32), cv::FONT_HERSHEY_SIMPLEX, 0.7,
              cv::Scalar(30, 30, 30), 1, cv::LINE_AA);
  if (!cv::imwrite(path, img)) {
    return Status(StatusCode::kUnavailable, path + ": cannot write the map");
  }
  return Status::Ok();
}

}  // namespace

Result<CampaignSummary> WriteCampaignReport(const Sweep& sweep, const std::string& header,
                                            const std::vector<std::string>& rows,
                                            const std::string& dir) {
  std::map<std::string, std::size_t> columns;
  const std::vector<std::string> names = Split(header);
  for (std::size_t c = 0; c < names.size(); ++c) {
    columns[names[c]] = c;
  }
  std::vector<Row> parsed;
  parsed.reserve(rows.size());
  for (const std::string& line : rows) {
    parsed.emplace_back(columns, Split(line));
  }
  std::map<std::string, Tally> by_kind;
  std::map<std::string, Tally> by_case;
  std::vector<std::string> kinds;  // in the sweep's order
  Tally all;
  for (const Row& r : parsed) {
    const std::string kind = KindOf(r.Text("case"));
    if (by_kind.count(kind) == 0) {
      kinds.push_back(kind);
    }
    by_kind[kind].Add(r);
    by_case[r.Text("case")].Add(r);
    all.Add(r);
  }

  std::string md = "# Fault campaign: " + sweep.file + "\n\n";
  md += std::to_string(all.runs) + " runs, " + std::to_string(all.failed) + " failed. ";
  if (sweep.checks) {
    md += "A run passes with at most " + std::to_string(sweep.checks->lane_departures) +
          " lane departures and " + std::to_string(sweep.checks->collisions) +
          " collisions, every follower's gap at least " +
          Fixed(100.0 * sweep.checks->min_gap_fraction, 0) + "% of its reference" +
          (sweep.checks->outcome ? ", and every truck of a stop standing in its lane at the end "
                                   "(of a fault that must not stop the platoon, still driving)"
                                 : "") +
          ".\n\n";
  }
  const std::string head =
      "| case | runs | failed | lane departures | collisions | smallest gap | widest in lane | "
      "failed at m/s |\n|---|---:|---:|---:|---:|---:|---:|---|\n";
  md += "## By kind\n\n" + head;
  for (const std::string& kind : kinds) {
    md += TallyRow(kind, by_kind[kind]);
  }
  md += TallyRow("**all**", all);
  md +=
      "\nSmallest gap: the least, over every follower and run, of the true gap over the gap it "
      "meant to keep. Widest in lane: the farthest any truck's axle centre ended from its lane's "
      "centre, as a share of the room before a wheel crosses the edge.\n";
  for (const std::string& kind : kinds) {
    md += "\n## ";
    md += kind;
    md += "\n\n";
    md += head;
    for (const SweepCase& c : sweep.cases) {
      if (KindOf(c.name) == kind && by_case.count(c.name) != 0) {
        md += TallyRow(c.name, by_case[c.name]);
      }
    }
  }
  md += "\n## Failed runs\n\n";
  if (all.failed == 0) {
    md += "None.\n";
  } else {
    md +=
        "| run | case | speed m/s | gap m | onset s m | onset t s | why |\n"
        "|---:|---|---:|---:|---:|---:|---|\n";
    for (const Row& r : parsed) {
      if (!r.passed()) {
        md += "| " + r.Text("run") + " | " + r.Text("case") + " | " + r.Text("target_speed_mps") +
              " | " + r.Text("target_gap_m") + " | " + r.Text("onset_s_m") + " | " +
              r.Text("onset_t_s") + " | " + r.Text("verdict") + " |\n";
      }
    }
  }
  md += "\nThe map of every onset: failures.png.\n";
  const std::string md_path = dir + "/report.md";
  std::ofstream out(md_path, std::ios::binary);
  out << md;
  out.close();
  if (!out) {
    return Status(StatusCode::kUnavailable, md_path + ": cannot write the report");
  }
  if (Status s = DrawMap(sweep, parsed, dir + "/failures.png"); !s.ok()) {
    return s;
  }
  return CampaignSummary{all.runs, all.failed};
}

}  // namespace cyclops::sim

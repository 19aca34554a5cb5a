#include "http_api.hpp"

#include <string_view>

#include "dashboard_html.hpp"
#include "uplot_css.hpp"
#include "uplot_js.hpp"

namespace cyclops::apps {
namespace {

void Serve(httplib::Response& res, std::string_view body, const char* content_type) {
  res.set_content(body.data(), body.size(), content_type);
}

void Reply(httplib::Response& res, int status, const nlohmann::json& body) {
  res.status = status;
  res.set_content(body.dump(), "application/json");
}

}  // namespace

void AddRoutes(httplib::Server& server, CenterService& center, const Clock& clock,
               const std::string& foxglove_url) {
  server.Get("/api/viewer", [foxglove_url](const httplib::Request&, httplib::Response& res) {
    Reply(res, 200,
          {{"foxglove_url",
            foxglove_url.empty() ? nlohmann::json(nullptr) : nlohmann::json(foxglove_url)}});
  });
  server.Get("/", [](const httplib::Request&, httplib::Response& res) {
    Serve(res, kDashboardHtml, "text/html; charset=utf-8");
  });
  server.Get("/uplot.js", [](const httplib::Request&, httplib::Response& res) {
    Serve(res, kUplotJs, "text/javascript; charset=utf-8");
  });
  server.Get("/uplot.css", [](const httplib::Request&, httplib::Response& res) {
    Serve(res, kUplotCss, "text/css; charset=utf-8");
  });
  server.Get("/api/status", [&](const httplib::Request&, httplib::Response& res) {
    Reply(res, 200, center.Snapshot(clock.Now()));
  });
  server.Post("/api/targets", [&](const httplib::Request& req, httplib::Response& res) {
    const nlohmann::json body = nlohmann::json::parse(req.body, nullptr, false);
    if (body.is_discarded() || !body.is_object()) {
      Reply(res, 400, {{"error", "the body is not a JSON object"}});
      return;
    }
    auto [speed, gap] = center.targets();
    for (const auto& [key, value] : body.items()) {
      if (key != "speed_mps" && key != "gap_m") {
        Reply(res, 400, {{"error", key + ": unknown; speed_mps or gap_m"}});
        return;
      }
      if (!value.is_number()) {
        Reply(res, 400, {{"error", key + ": not a number"}});
        return;
      }
      (key == "speed_mps" ? speed : gap) = value.get<double>();
    }
    if (const Status s = center.SetTargets(speed, gap); !s.ok()) {
      Reply(res, 400, {{"error", s.message()}});
      return;
    }
    Reply(res, 200, {{"speed_mps", speed}, {"gap_m", gap}});
  });
  server.Post("/api/estop", [&](const httplib::Request&, httplib::Response& res) {
    center.EmergencyStop();
    Reply(res, 200, {{"emergency_stop", true}});
  });
  server.Post("/api/clear", [&](const httplib::Request&, httplib::Response& res) {
    center.Clear();
    Reply(res, 200, {{"emergency_stop", false}});
  });
}

}  // namespace cyclops::apps

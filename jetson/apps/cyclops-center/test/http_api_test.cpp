#include "http_api.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "../../../comms/platoon/test/dds_test_support.hpp"

namespace cyclops::apps {
namespace {

std::string FileText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

class SteadyClock final : public Clock {
 public:
  TimePoint Now() const override { return TimePoint{std::chrono::seconds(1)}; }
};

// The page and uPlot are built in at build time: the program must serve the files' very bytes
// (a `)"` or a quote in them must not cut or bend them) with the types a browser will run.
TEST(HttpApi, ServesTheDashboardAndUplotAsBuiltIn) {
  auto node = comms::platoon::testing::MakeNode();
  ASSERT_TRUE(node);
  CenterService centre(CenterConfig{}, *node);
  SteadyClock clock;
  httplib::Server server;
  AddRoutes(server, centre, clock);
  const int port = server.bind_to_any_port("127.0.0.1");
  ASSERT_GT(port, 0);
  std::thread serving([&] { server.listen_after_bind(); });
  ASSERT_TRUE(comms::platoon::testing::WaitFor([&] { return server.is_running(); }));

  httplib::Client client("127.0.0.1", port);
  struct Served {
    const char* path;
    std::string file;
    const char* type;
  };
  for (const Served& s : {
           Served{"/", CYCLOPS_DASHBOARD_HTML_FILE, "text/html; charset=utf-8"},
           Served{"/uplot.js", CYCLOPS_UPLOT_JS_FILE, "text/javascript; charset=utf-8"},
           Served{"/uplot.css", CYCLOPS_UPLOT_CSS_FILE, "text/css; charset=utf-8"},
       }) {
    const httplib::Result r = client.Get(s.path);
    ASSERT_TRUE(r) << s.path;
    EXPECT_EQ(r->status, 200) << s.path;
    EXPECT_EQ(r->get_header_value("Content-Type"), s.type) << s.path;
    const std::string expected = FileText(s.file);
    ASSERT_FALSE(expected.empty()) << s.file;
    EXPECT_TRUE(r->body == expected) << s.path << ": " << r->body.size() << " bytes served, "
                                     << expected.size() << " in " << s.file;
  }
  server.stop();
  serving.join();
}

}  // namespace
}  // namespace cyclops::apps

// `tangible monitor` opens the port at the link speed of the kit it is given (Kit::link_baud): 250000 for the
// DIY kit, 230400 for the paper's kits and without --kit/--plan. Checked on a real pty, whose slave keeps the
// speed the client set (hw::Pty::client_baud).
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "hw/pty.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace {

struct MonitorRun {
  int status = -1;
  std::string output;
};

MonitorRun run_monitor_on(const std::string& port, const std::string& flags, const std::string& tag) {
  const fs::path log = tangible::test::scratch_dir("monitor_baud") / (tag + ".log");
  const std::string command = std::string(TANGIBLE_BINARY_DIR) + "/app/tangible monitor '" + port + "' " + flags +
                              " --seconds 0.2 > '" + log.string() + "' 2>&1";
  MonitorRun r;
  const int raw = std::system(command.c_str());
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::ifstream f(log);
  std::stringstream ss;
  ss << f.rdbuf();
  r.output = ss.str();
  return r;
}

}  // namespace

TEST_CASE("monitor: the port opens at the kit's link speed, and a bad kit or both --kit and --plan are errors",
          "[app][monitor][baud]") {
  auto pty = tangible::hw::Pty::open();
  REQUIRE(pty.ok());
  const std::string port = pty->slave_path();
  const fs::path kits = tangible::test::source_dir() / "assets" / "kits";
  const fs::path plans = tangible::test::source_dir() / "assets" / "plans";

  MonitorRun r = run_monitor_on(port, "--kit /nonexistent/kit.json", "missing");
  CHECK(r.status == 1);
  CHECK(r.output.find("/nonexistent/kit.json") != std::string::npos);
  r = run_monitor_on(port, "--kit '" + (kits / "diy.json").string() + "' --plan x.json", "both");
  CHECK(r.status == 2);
  CHECK(r.output.find("not both") != std::string::npos);

  if (pty->client_baud() < 0) TANGIBLE_SKIP("this system cannot read a pty's speed (no termios2)");
  struct Case {
    std::string flags;
    int baud;
  };
  const Case cases[] = {{"--kit '" + (kits / "diy.json").string() + "'", 250000},
                        {"--kit '" + (kits / "default.json").string() + "'", 230400},
                        {"--plan '" + (plans / "dragon-diy.plan.json").string() + "'", 250000},
                        {"", 230400}};
  int i = 0;
  for (const Case& c : cases) {
    INFO(c.flags);
    r = run_monitor_on(port, c.flags, "case" + std::to_string(i++));
    INFO(r.output);
    CHECK(r.status == 0);
    CHECK(pty->client_baud() == c.baud);
    CHECK(r.output.find(port + " at " + std::to_string(c.baud) + " baud") != std::string::npos);
  }
}

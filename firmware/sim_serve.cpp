// SPDX-License-Identifier: MIT
#include "firmware/sim_serve.h"

#include <arpa/inet.h>
#include <signal.h>
#include <time.h>

#include <cinttypes>
#include <cmath>
#include <cstring>

#include "drivers/p3at_sim/sim_server.h"
#include "firmware/served_robot.h"

namespace lrnav::fw {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int64_t kTickUs = 10'000;  // the simulated base is stepped at 100 Hz

volatile sig_atomic_t g_serve_stop = 0;
extern "C" void on_serve_signal(int sig) { g_serve_stop = sig; }

bool install_signals() {
  struct sigaction sa {};
  sa.sa_handler = on_serve_signal;
  sigemptyset(&sa.sa_mask);
  if (sigaction(SIGTERM, &sa, nullptr) != 0 || sigaction(SIGINT, &sa, nullptr) != 0) return false;
  struct sigaction ign {};
  ign.sa_handler = SIG_IGN;
  sigemptyset(&ign.sa_mask);
  return sigaction(SIGPIPE, &ign, nullptr) == 0;
}

int64_t mono_us() {  // the clock SimServer steps the controller on
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

void sleep_until(int64_t t_us) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t_us / 1000000);
  ts.tv_nsec = static_cast<long>((t_us % 1000000) * 1000);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR && !g_serve_stop) {
  }
}

// What one tick saw of the link, for the log's state and reason columns.
struct LinkView {
  bool connected = false;
  p3at_sim::SimLinkState link = p3at_sim::SimLinkState::idle;
  bool motors = false;
  p3at_sim::SimCounters counters{};
  double odo_x_m = 0.0, odo_y_m = 0.0, odo_theta_rad = 0.0;
};

const char* link_state_text(const LinkView& v) {
  if (!v.connected) return "waiting";
  if (v.link != p3at_sim::SimLinkState::open) return "handshake";
  return v.motors ? "enabled" : "connected";
}

// Why the link changed in this tick ("; " between several), else "".
std::string link_reason(const LinkView& was, const LinkView& now) {
  std::string r;
  const auto add = [&](bool happened, const char* what) {
    if (!happened) return;
    if (!r.empty()) r += "; ";
    r += what;
  };
  add(now.connected && !was.connected, "client connected");
  add(now.counters.opens != was.counters.opens, "open");
  add(now.counters.watchdog_trips != was.counters.watchdog_trips, "watchdog");
  add(now.counters.estops != was.counters.estops, "estop");
  add(now.counters.setos != was.counters.setos, "seto");
  add(now.motors != was.motors, now.motors ? "motors enabled" : "motors disabled");
  add(now.counters.closes != was.counters.closes, "close");
  add(!now.connected && was.connected, "client disconnected");
  return r;
}

void write_row(std::FILE* f, double t_s, const ServedRobot& r, const char* state, const char* reason) {
  const sim::Pose& p = r.base().truth();
  // Columns of lrnav sim --log; perception and the safety layer are not running (the client
  // drives), so their columns are empty / 0; the 11 issue-10 columns and odo_heading_deg (no
  // explorer here) are left empty.
  std::fprintf(f, "%.4f,%.4f,%.4f,%.3f,%.4f,%.3f,%s,,,%d,0,0,%.4f,%.4f,%.4f,%.3f,0,%s,,,,,,,,,,,,\n", t_s, p.x_m, p.z_m,
               p.yaw_deg, r.base().true_v_mps(), r.base().true_w_dps(), state, r.base().in_contact() ? 1 : 0,
               r.scorer().last_clearance_m(), r.scorer().coverage(), r.cmd_v_mps(), r.cmd_w_dps_right(), reason);
}

std::string json_text(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) < 0x20) continue;
    o += c;
  }
  return o + "\"";
}

}  // namespace

bool parse_serve_address(const char* spec, ServeAddress& out, std::string& err) {
  const std::string s = spec ? spec : "";
  const std::string want = "--serve-p3at '" + s + "': want tcp:HOST:PORT (HOST an IPv4 address, PORT 0-65535, 0 = any free port)";
  if (s.rfind("tcp:", 0) != 0) {
    err = want;
    return false;
  }
  const size_t colon = s.rfind(':');
  if (colon <= 4) {
    err = want;
    return false;
  }
  std::string host = s.substr(4, colon - 4);
  const std::string port = s.substr(colon + 1);
  if (host == "localhost") host = "127.0.0.1";
  in_addr a{};
  if (inet_pton(AF_INET, host.c_str(), &a) != 1) {
    err = "--serve-p3at '" + s + "': host '" + host + "' is not an IPv4 address";
    return false;
  }
  long p = -1;
  if (!parse_long(port.c_str(), p) || p < 0 || p > 65535) {
    err = "--serve-p3at '" + s + "': port '" + port + "' is not in [0, 65535]";
    return false;
  }
  out.host = host;
  out.port = static_cast<int>(p);
  return true;
}

int run_serve_p3at(const sim::World& world, const ServeOptions& opt) {
  sim::BaseParams bp;
  bp.seed = opt.seed;
  ServedRobot robot(world, bp);
  p3at_sim::SimServer server(served_controller_config(bp));
  const int64_t t0 = mono_us();
  server.with([&](p3at_sim::SimController& c) { robot.start(c, t0); });
  if (!install_signals()) {
    std::fprintf(stderr, "lrnav sim: cannot install the SIGINT/SIGTERM handlers\n");
    return 2;
  }
  g_serve_stop = 0;
  if (Status s = server.serve_tcp(opt.address.host.c_str(), opt.address.port); !s) {
    std::fprintf(stderr, "lrnav sim: cannot serve the Pioneer protocol on tcp:%s:%d: %s%s%s\n", opt.address.host.c_str(),
                 opt.address.port, errc_name(s.code), s.sys_errno ? ": " : "", s.sys_errno ? std::strerror(s.sys_errno) : "");
    return 2;
  }
  char address[64];
  std::snprintf(address, sizeof address, "tcp:%s:%d", opt.address.host.c_str(), server.port());
  // Always printed (also with --quiet): scripts that asked for port 0 read the address here.
  std::fprintf(stderr, "lrnav sim: serving a simulated Pioneer 3-AT on %s (world %s, %.2f minutes)\n", address,
               world.name.c_str(), opt.minutes);

  const int64_t total_us = static_cast<int64_t>(opt.minutes * 60e6);
  int64_t next = t0;
  int64_t next_progress_us = 60'000'000;
  LinkView was;
  const auto view = [&] {
    LinkView v;
    v.connected = server.client_connected();
    server.with([&](p3at_sim::SimController& c) {
      v.link = c.link_state();
      v.motors = c.motors_enabled();
      v.counters = c.counters();
    });
    return v;
  };
  was = view();
  int64_t now = t0;
  for (;;) {
    next += kTickUs;
    if (next < mono_us() - 100'000) next = mono_us();  // a long stall: do not race to catch up
    sleep_until(next);
    if (g_serve_stop) break;
    now = mono_us();
    server.with([&](p3at_sim::SimController& c) { robot.tick(c, now); });
    const LinkView v = view();
    const std::string reason = link_reason(was, v);
    if (opt.verbose && !reason.empty()) std::fprintf(stderr, "lrnav sim: %s\n", reason.c_str());
    if (opt.log) write_row(opt.log, static_cast<double>(now - t0) * 1e-6, robot, link_state_text(v), reason.c_str());
    was = v;
    if (!opt.quiet && now - t0 >= next_progress_us) {
      std::fprintf(stderr, "  %6.1f/%.1f min  %7.1f m  collisions %u  clients %u  %s\n",
                   static_cast<double>(now - t0) / 60e6, opt.minutes, robot.scorer().distance_m(),
                   robot.base().collisions(), server.clients_accepted(), link_state_text(v));
      next_progress_us += 60'000'000;
    }
    if (now - t0 >= total_us) break;
  }
  // End: the robot stops (motors off, as on a new connection), then the socket closes.
  const bool by_signal = g_serve_stop != 0;
  server.with([&](p3at_sim::SimController& c) {
    c.reset_link();
    robot.tick(c, mono_us());
  });
  if (opt.log) {
    write_row(opt.log, static_cast<double>(mono_us() - t0) * 1e-6, robot, "closed", by_signal ? "end: signal" : "end: minutes");
  }
  const p3at_sim::SimCounters counters = server.with([](p3at_sim::SimController& c) { return c.counters(); });
  const uint32_t clients = server.clients_accepted();
  server.stop();

  const double run_s = static_cast<double>(now - t0) * 1e-6;
  const sim::Pose& p = robot.base().truth();
  const hal::Odometry o = robot.base().odometry();
  const sim::Scorer& sc = robot.scorer();
  if (opt.json) {
    std::printf("{\"world\":%s,\"seed\":%" PRIu64 ",\"serve_p3at\":\"%s\",\"clients\":%u,\"ended\":\"%s\","
                "\"sim_minutes\":%.4f,\"wall_s\":%.3f,\"distance_m\":%.3f,\"collisions\":%u,\"min_clearance_m\":%.4f,"
                "\"coverage\":%.4f,\"corridors_visited\":%d,\"corridors\":%d,"
                "\"truth\":{\"x_m\":%.4f,\"z_m\":%.4f,\"yaw_deg\":%.3f},"
                "\"odometry\":{\"x_m\":%.4f,\"y_m\":%.4f,\"theta_deg\":%.3f},"
                "\"link\":{\"packets_in\":%u,\"bad_packets_in\":%u,\"sips\":%u,\"opens\":%u,\"closes\":%u,"
                "\"watchdog_trips\":%u,\"estops\":%u}}\n",
                json_text(world.name).c_str(), opt.seed, address, clients, by_signal ? "signal" : "minutes",
                run_s / 60.0, run_s, sc.distance_m(), robot.base().collisions(), sc.min_clearance_m(), sc.coverage(),
                sc.corridors_visited(), static_cast<int>(world.corridors.size()), p.x_m, p.z_m, p.yaw_deg, o.x_m,
                o.y_m, o.theta_rad * 180.0 / kPi, counters.packets_in, counters.bad_packets_in, counters.sips,
                counters.opens, counters.closes, counters.watchdog_trips, counters.estops);
  } else {
    std::printf("lrnav sim: served %s for %.2f minutes (world %s, seed %" PRIu64 "), ended by %s\n", address,
                run_s / 60.0, world.name.c_str(), opt.seed, by_signal ? "a signal" : "--minutes");
    std::printf("  clients       %u (%u opened, %u closed, %u watchdog stops)\n", clients, counters.opens,
                counters.closes, counters.watchdog_trips);
    std::printf("  distance      %.2f m\n  collisions    %u\n  min clearance %.3f m\n  coverage      %.1f %%\n",
                sc.distance_m(), robot.base().collisions(), sc.min_clearance_m(), 100.0 * sc.coverage());
    std::printf("  true pose     x %.3f m  z %.3f m  yaw %.1f deg (right positive)\n", p.x_m, p.z_m, p.yaw_deg);
    std::printf("  odometry      x %.3f m  y %.3f m  theta %.1f deg (CCW positive)\n", o.x_m, o.y_m,
                o.theta_rad * 180.0 / kPi);
  }
  if (opt.log && std::fflush(opt.log) != 0) {
    std::fprintf(stderr, "lrnav sim: writing the log failed\n");
    return 2;
  }
  return 0;
}

int cmd_sim_serve(const Args& a, const sim::World& world, double minutes, uint64_t seed, std::FILE* log) {
  ServeOptions so;
  std::string err;
  if (!parse_serve_address(a.value("--serve-p3at"), so.address, err)) {
    std::fprintf(stderr, "lrnav sim: %s\n", err.c_str());
    return 2;
  }
  for (const char* lone : {"--frames", "--check"}) {
    if (a.has(lone)) {
      std::fprintf(stderr, "lrnav sim: %s needs lrnav's own explorer, which does not run with --serve-p3at\n", lone);
      return 2;
    }
  }
  so.minutes = minutes;
  so.seed = seed;
  so.log = log;
  so.json = a.has("--json");
  so.quiet = a.has("--quiet");
  so.verbose = a.has("--verbose");
  return run_serve_p3at(world, so);
}

}  // namespace lrnav::fw

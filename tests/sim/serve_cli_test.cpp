// SPDX-License-Identifier: MIT
// `lrnav sim --serve-p3at` end to end (issue 6 item 6): the real executable serves the
// simulated robot on loopback TCP, port 0, and is driven by `lrnav base` (and by a raw client
// that vanishes mid-move). The odometry the clients report is checked against the true pose
// the simulator logs; a second client connects after the first has gone; SIGINT and
// --minutes end the run with the JSON summary; bad addresses are rejected by name.
// Real time over TCP: scripts/test.sh leaves SimServe.* out of the qemu-user run.
#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "drivers/p3at/protocol.h"
#include "tests/support/command.h"
#include "tests/support/json_probe.h"

extern char** environ;

namespace lrnav {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

using Outcome = test::CommandResult;

Outcome run_lrnav(const std::string& args) { return test::run_lrnav(args + " 2>&1"); }

using test::json_number;
using test::json_string;

struct Row {
  double t = 0, x = 0, z = 0, yaw = 0, v = 0, w = 0;
  std::string state, reason;
};

std::vector<Row> read_log(const std::string& path) {
  std::vector<Row> rows;
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);  // header: every row has as many cells as it names columns
  const size_t columns = static_cast<size_t>(std::count(line.begin(), line.end(), ',')) + 1;
  EXPECT_GE(columns, 18u) << line;
  while (std::getline(f, line)) {
    std::vector<std::string> c;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) c.push_back(cell);
    if (line.back() == ',') c.emplace_back();
    EXPECT_EQ(c.size(), columns) << line;
    if (c.size() != columns) continue;
    Row r;
    r.t = std::atof(c[0].c_str());
    r.x = std::atof(c[1].c_str());
    r.z = std::atof(c[2].c_str());
    r.yaw = std::atof(c[3].c_str());
    r.v = std::atof(c[4].c_str());
    r.w = std::atof(c[5].c_str());
    r.state = c[6];
    r.reason = c[17];
    rows.push_back(r);
  }
  return rows;
}

// Rows whose reason column names `reason` (several events of a tick are joined by "; ").
std::vector<Row> events(const std::vector<Row>& rows, const std::string& reason) {
  std::vector<Row> e;
  for (const Row& r : rows)
    if (r.reason.find(reason) != std::string::npos) e.push_back(r);
  return e;
}

double wrap_deg(double a) { return std::remainder(a, 360.0); }

// One `lrnav sim --serve-p3at` process, its stdout and stderr in files.
class ServedSim {
 public:
  explicit ServedSim(const std::string& name, const std::string& extra) {
    const std::string dir = std::string(LRNAV_BINARY_DIR) + "/tests/sim/serve_" + name;
    std::system(("mkdir -p " + dir).c_str());
    out_ = dir + "/out.json";
    err_ = dir + "/err.txt";
    log_ = dir + "/log.csv";
    for (const std::string* f : {&out_, &err_, &log_}) std::remove(f->c_str());  // no stale address
    const std::string cmd = "exec " + std::string(LRNAV_LRNAV_CMD) + " sim --serve-p3at tcp:127.0.0.1:0 --log " + log_ +
                            " --json --quiet " + extra + " >" + out_ + " 2>" + err_;
    const char* argv[] = {"/bin/sh", "-c", cmd.c_str(), nullptr};
    if (posix_spawn(&pid_, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ) != 0) pid_ = -1;
  }
  ~ServedSim() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  // The address from the stderr line, "" after 20 s without it.
  std::string address() {
    for (int i = 0; i < 200 && pid_ > 0; ++i) {
      const std::string e = slurp(err_);
      const size_t at = e.find("tcp:127.0.0.1:");
      if (at != std::string::npos && e.find(' ', at) != std::string::npos) return e.substr(at, e.find(' ', at) - at);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return "";
  }
  // Sends sig (0: none) half a second after the last client (so the simulator has seen it go)
  // and waits for the exit; returns the exit status, -1 if it did not end in 30 s.
  int finish(int sig) {
    if (pid_ <= 0) return -1;
    if (sig) {
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
      kill(pid_, sig);
    }
    for (int i = 0; i < 300; ++i) {
      int st = 0;
      if (waitpid(pid_, &st, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return -1;
  }
  std::string json() const { return slurp(out_); }
  std::string err() const { return slurp(err_); }
  std::vector<Row> log() const { return read_log(log_); }

 private:
  pid_t pid_ = -1;
  std::string out_, err_, log_;
};

int port_of(const std::string& address) { return std::atoi(address.c_str() + address.rfind(':') + 1); }

// A client that does the handshake, enables the motors, drives forward and then vanishes
// (closes the socket without ENABLE 0 or CLOSE).
bool drive_and_vanish(int port, int ms) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return false;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
  bool ok = ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  const auto send = [&](const p3at::Packet& p) {
    ok = ok && ::send(fd, p.data(), p.size, MSG_NOSIGNAL) == static_cast<ssize_t>(p.size);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  };
  for (p3at::Cmd c : {p3at::Cmd::sync0, p3at::Cmd::sync1, p3at::Cmd::sync2}) send(p3at::encode_command(c));
  send(p3at::encode_command(p3at::kOpen));
  send(p3at::encode_command_int(p3at::Cmd::enable, 1));
  for (int t = 0; t < ms; t += 200) {
    send(p3at::encode_command_int(p3at::Cmd::vel, 300));
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
  }
  ::close(fd);
  return ok;
}

// lrnav base against the served robot. Under a heavily loaded host the client itself can miss
// SIPs for 150 ms and then stops by design ("lost"); that step is tried again, since what is
// tested here is the server, not the client's patience.
Outcome base_move(const std::string& address, const std::string& move, int& clients) {
  Outcome r;
  for (int attempt = 0; attempt < 3; ++attempt) {
    r = run_lrnav("base --port " + address + " " + move + " --json");
    ++clients;
    if (r.status == 0 || r.out.find("(lost)") == std::string::npos) break;
  }
  return r;
}

TEST(SimServe, BaseForwardAndTurnOdometryMatchesTheTruePose) {
  ServedSim sim("drive", "--minutes 2 --seed 1");
  const std::string address = sim.address();
  ASSERT_FALSE(address.empty()) << sim.err();
  EXPECT_GT(port_of(address), 0);
  int clients = 0;
  const Outcome fwd = base_move(address, "--forward 0.5", clients);
  ASSERT_EQ(fwd.status, 0) << fwd.out;
  const size_t fwd_client = static_cast<size_t>(clients - 1);  // the one that completed the move
  const Outcome turn = base_move(address, "--turn 90", clients);
  ASSERT_EQ(turn.status, 0) << turn.out;
  ASSERT_EQ(sim.finish(SIGINT), 0) << sim.err();

  // The summary: the served address, one connection per client, ended by the signal.
  const std::string j = sim.json();
  EXPECT_EQ(json_string(j, "serve_p3at"), address) << j;
  EXPECT_EQ(json_number(j, "", "clients"), static_cast<double>(clients)) << j;
  EXPECT_EQ(json_string(j, "ended"), "signal") << j;
  EXPECT_EQ(json_number(j, "", "collisions"), 0) << j;
  EXPECT_EQ(json_number(j, "link", "watchdog_trips"), 0) << j;

  // The true pose when each client disconnected (the robot stands still by then).
  const std::vector<Row> rows = sim.log();
  ASSERT_GT(rows.size(), 100u);
  const std::vector<Row> gone = events(rows, "client disconnected");
  ASSERT_EQ(gone.size(), static_cast<size_t>(clients));
  const std::vector<Row> came = events(rows, "client connected");
  ASSERT_EQ(came.size(), static_cast<size_t>(clients));
  EXPECT_EQ(events(rows, "motors enabled").size(), static_cast<size_t>(clients));
  EXPECT_EQ(events(rows, "close").size(), static_cast<size_t>(clients)) << "each lrnav base sent CLOSE";
  const Row& a = came[fwd_client];  // the forward client connected
  const Row& b = gone[fwd_client];  // and left
  const Row& t = came.back();       // the turn client connected
  const Row& c = gone.back();       // and left
  EXPECT_EQ(b.v, 0.0);
  EXPECT_EQ(c.w, 0.0);
  EXPECT_EQ(c.state, "waiting");
  EXPECT_EQ(rows.back().reason, "end: signal");

  // Forward: the odometry says 0.5 m; the truth agrees within the simulated drift.
  const double odo_moved = json_number(fwd.out, "", "moved_m");
  const double true_moved = std::hypot(b.x - a.x, b.z - a.z);
  EXPECT_NEAR(odo_moved, 0.5, 0.01) << fwd.out;
  EXPECT_NEAR(true_moved, odo_moved, 0.02) << "true " << true_moved << " m, odometry " << odo_moved << " m";
  EXPECT_NEAR(b.yaw, a.yaw, 0.01) << "no true rotation on a straight move";
  const double odo_dth = json_number(fwd.out, "end", "theta_deg") - json_number(fwd.out, "start", "theta_deg");
  EXPECT_NEAR(odo_dth, 0.0, 4.0) << "odometry heading drift over 0.5 m";

  // Turn: 90 degrees to the right by odometry; the truth (yaw positive right) agrees.
  const double odo_right = json_number(turn.out, "", "turned_right_deg");
  const double true_right = wrap_deg(c.yaw - t.yaw);
  EXPECT_NEAR(odo_right, 90.0, 1.5) << turn.out;
  EXPECT_NEAR(true_right, odo_right, 7.0) << "true " << true_right << " deg, odometry " << odo_right << " deg";
  EXPECT_NEAR(std::hypot(c.x - b.x, c.z - b.z), 0.0, 0.005) << "turns on the spot";
  // The SIP odometry is continuous across connections (the controller keeps its counters).
  if (static_cast<size_t>(clients) == fwd_client + 2) {  // no retried turn in between
    EXPECT_NEAR(json_number(turn.out, "start", "x_m"), json_number(fwd.out, "end", "x_m"), 0.002);
  }
  // The JSON's final true pose is the log's last row.
  EXPECT_NEAR(json_number(j, "truth", "yaw_deg"), rows.back().yaw, 0.01);
}

TEST(SimServe, ClientVanishingMidMoveStopsTheRobotAndANewClientDrives) {
  ServedSim sim("vanish", "--minutes 2 --seed 2");
  const std::string address = sim.address();
  ASSERT_FALSE(address.empty()) << sim.err();
  ASSERT_TRUE(drive_and_vanish(port_of(address), 2000));
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  int clients = 1;
  const Outcome second = base_move(address, "--forward 0.3", clients);
  EXPECT_EQ(second.status, 0) << second.out;
  ASSERT_EQ(sim.finish(SIGTERM), 0) << sim.err();
  EXPECT_EQ(json_number(sim.json(), "", "clients"), static_cast<double>(clients)) << sim.json();

  const std::vector<Row> rows = sim.log();
  const std::vector<Row> gone = events(rows, "client disconnected");
  ASSERT_GE(gone.size(), 2u);
  EXPECT_GT(gone[0].v, 0.1) << "the first client left while the robot was moving";
  // Without a client the motors are off: the robot stops within 1 s (0.6 m/s^2 from 0.3 m/s).
  double stopped_at = -1;
  for (const Row& r : rows)
    if (r.t > gone[0].t && r.v == 0.0) {
      stopped_at = r.t;
      break;
    }
  ASSERT_GT(stopped_at, 0.0);
  EXPECT_LT(stopped_at - gone[0].t, 1.0);
  // Then the second client moved it again.
  const std::vector<Row> came = events(rows, "client connected");
  ASSERT_GE(came.size(), 2u);
  const Row& s = came[1];
  EXPECT_NEAR(std::hypot(gone[1].x - s.x, gone[1].z - s.z), 0.3, 0.02);
}

// docs/hardware-base.md: a serial-only client (p2os) reaches the simulator through a socat
// pseudo-terminal bridge; lrnav base over serial: stands in for it.
TEST(SimServe, SerialOnlyClientThroughASocatBridge) {
  if (std::system("command -v socat >/dev/null 2>&1") != 0) GTEST_SKIP() << "no socat (scripts/test-packages.txt)";
  ServedSim sim("socat", "--minutes 2");
  const std::string address = sim.address();
  ASSERT_FALSE(address.empty()) << sim.err();
  const std::string link = std::string(LRNAV_BINARY_DIR) + "/tests/sim/serve_socat/pty";
  std::remove(link.c_str());
  const std::string pty = "pty,link=" + link + ",raw,echo=0";
  const char* argv[] = {"socat", pty.c_str(), address.c_str(), nullptr};
  pid_t socat = -1;
  ASSERT_EQ(posix_spawnp(&socat, "socat", nullptr, nullptr, const_cast<char**>(argv), environ), 0);
  for (int i = 0; i < 50 && access(link.c_str(), F_OK) != 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  Outcome r;
  for (int attempt = 0; attempt < 2; ++attempt) {  // see base_move: a client "lost" under load tries again
    r = run_lrnav("base --port serial:" + link + " --forward 0.3 --json");
    if (r.status == 0 || r.out.find("(lost)") == std::string::npos) break;
  }
  kill(socat, SIGTERM);
  waitpid(socat, nullptr, 0);
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("\"name\": \"lrnav-sim\""), std::string::npos) << r.out;
  EXPECT_NEAR(json_number(r.out, "", "moved_m"), 0.3, 0.01) << r.out;
  ASSERT_EQ(sim.finish(SIGINT), 0) << sim.err();
  EXPECT_GE(json_number(sim.json(), "", "clients"), 1.0) << sim.json();
  EXPECT_NEAR(json_number(sim.json(), "truth", "z_m"), 0.3, 0.02) << sim.json();
}

TEST(SimServe, MinutesEndTheRunByThemselves) {
  ServedSim sim("minutes", "--minutes 0.05");
  ASSERT_FALSE(sim.address().empty()) << sim.err();
  ASSERT_EQ(sim.finish(0), 0) << sim.err();
  const std::string j = sim.json();
  EXPECT_EQ(json_string(j, "ended"), "minutes") << j;
  EXPECT_EQ(json_number(j, "", "clients"), 0) << j;
  EXPECT_NEAR(json_number(j, "", "sim_minutes"), 0.05, 0.005) << j;
  for (const char* k : {"world", "seed", "wall_s", "distance_m", "collisions", "min_clearance_m", "coverage", "truth",
                        "odometry", "link"})
    EXPECT_NE(j.find(std::string("\"") + k + "\":"), std::string::npos) << k << " missing in " << j;
  const std::vector<Row> rows = sim.log();
  EXPECT_NEAR(static_cast<double>(rows.size()), 300.0, 30.0) << "100 rows a second for 3 s";
  ASSERT_GE(rows.size(), 2u);
  EXPECT_EQ(rows[rows.size() - 2].state, "waiting");
  EXPECT_EQ(rows.back().state, "closed");
  EXPECT_EQ(rows.back().reason, "end: minutes");
}

TEST(SimServeArgs, BadAddressesAreRejectedByName) {
  for (const char* bad : {"tcp:127.0.0.1", "tcp:robot.local:8101", "tcp:127.0.0.1:65536", "serial:/dev/ttyS0",
                          "tcp:127.0.0.1:x"}) {
    const Outcome r = run_lrnav(std::string("sim --serve-p3at ") + bad + " --minutes 0.01");
    EXPECT_EQ(r.status, 2) << bad << ": " << r.out;
    EXPECT_NE(r.out.find(std::string("'") + bad + "'"), std::string::npos) << r.out;
  }
  const Outcome f = run_lrnav("sim --serve-p3at tcp:127.0.0.1:0 --frames /tmp/never --minutes 0.01");
  EXPECT_EQ(f.status, 2);
  EXPECT_NE(f.out.find("--frames"), std::string::npos) << f.out;
  const Outcome c = run_lrnav("sim --serve-p3at tcp:127.0.0.1:0 --check --minutes 0.01");
  EXPECT_EQ(c.status, 2);
  EXPECT_NE(c.out.find("--check"), std::string::npos) << c.out;
}

TEST(SimServeArgs, AnAddressInUseIsRejectedByName) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  ASSERT_EQ(::listen(fd, 1), 0);
  socklen_t len = sizeof a;
  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  const std::string address = "tcp:127.0.0.1:" + std::to_string(ntohs(a.sin_port));
  const Outcome r = run_lrnav("sim --serve-p3at " + address + " --minutes 0.01");
  ::close(fd);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find(address), std::string::npos) << r.out;
}

}  // namespace
}  // namespace lrnav

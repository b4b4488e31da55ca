// SPDX-License-Identifier: MIT
// lrnav log FILE: prints a flight-recorder file as CSV, oldest record first.
#include <cinttypes>
#include <cstdio>
#include <cstring>

#include "drivers/os/flight_recorder.h"
#include "firmware/args.h"
#include "firmware/commands.h"

namespace lrnav::fw {

int cmd_log(int argc, char** argv) {
  Args a("log", "FILE [--kind tick|task|event|all]");
  a.option("--kind", "KIND", "which records to print", "all");
  if (!a.parse(argc, argv)) return a.help_requested() ? 0 : 2;
  if (a.positional().size() != 1) {
    std::fprintf(stderr, "lrnav log: expected one flight-recorder FILE\n");
    return 2;
  }
  const char* kind = a.value("--kind");
  const bool all = std::strcmp(kind, "all") == 0;
  if (!all && std::strcmp(kind, "tick") && std::strcmp(kind, "task") && std::strcmp(kind, "event")) {
    std::fprintf(stderr, "lrnav log: --kind must be tick, task, event or all, not '%s'\n", kind);
    return 2;
  }
  const char* path = a.positional()[0].c_str();
  os::FlightReadResult res;
  const Status s = os::read_flight_file(path, res);
  if (!s.ok()) {
    std::fprintf(stderr, "lrnav log: %s: %s%s%s\n", path,
                 s.code == Errc::corrupt ? "not a flight-recorder file" : errc_name(s.code),
                 s.sys_errno ? ": " : "", s.sys_errno ? std::strerror(s.sys_errno) : "");
    return 2;
  }
  std::printf("seq,t_s,kind,state,flags,heading_deg,heading_raw_deg,distance_m,entropy,cmd_v_mps,cmd_w_dps,"
              "odom_x_m,odom_y_m,odom_theta_deg,faults,task,count,overruns,skips,mean_us,max_us,event_code,event_arg,text\n");
  for (const FlightRecord& r : res.records) {
    const double t = static_cast<double>(r.t_us) * 1e-6;
    switch (r.kind) {
      case FlightKind::tick:
        if (!all && std::strcmp(kind, "tick")) break;
        std::printf("%" PRIu32 ",%.6f,tick,%u,%u,%.3f,%.3f,%.3f,%.4f,%.3f,%.2f,%.3f,%.3f,%.2f,%" PRIu32 ",,,,,,,,,\n",
                    r.sequence, t, r.state, r.flags, r.tick.heading_deg, r.tick.heading_raw_deg, r.tick.distance_m,
                    r.tick.entropy, r.tick.cmd_v_mps, r.tick.cmd_w_dps, r.tick.odom_x_m, r.tick.odom_y_m,
                    r.tick.odom_theta_deg, r.tick.faults);
        break;
      case FlightKind::task_stats:
        if (!all && std::strcmp(kind, "task")) break;
        std::printf("%" PRIu32 ",%.6f,task,%u,%u,,,,,,,,,,,%s,%" PRIu32 ",%" PRIu32 ",%" PRIu32 ",%.2f,%.2f,,,\n",
                    r.sequence, t, r.state, r.flags, r.task.name, r.task.count, r.task.overruns, r.task.skips,
                    r.task.mean_us, r.task.max_us);
        break;
      case FlightKind::event: {
        if (!all && std::strcmp(kind, "event")) break;
        char text[sizeof r.event.text];
        std::memcpy(text, r.event.text, sizeof text);
        for (char& c : text) if (c == ',' || c == '"' || c == '\n') c = ' ';
        std::printf("%" PRIu32 ",%.6f,event,%u,%u,,,,,,,,,,,,,,,,,%u,%u,%s\n", r.sequence, t, r.state, r.flags,
                    r.event.code, r.event.arg, text);
        break;
      }
    }
  }
  std::fprintf(stderr, "lrnav log: %s: %zu records (%u slots), %u damaged, %u missing in sequence\n", path,
               res.records.size(), res.slots, res.torn, res.gaps);
  return 0;
}

}  // namespace lrnav::fw

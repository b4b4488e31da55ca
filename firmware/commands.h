// SPDX-License-Identifier: MIT
// The lrnav subcommands. Each lives in firmware/cmd_<name>.cpp and returns the exit status:
// 0 success, 1 the job ran but failed its check, 2 bad input or usage.
#pragma once

namespace lrnav::fw {

int cmd_sim(int argc, char** argv);
int cmd_run(int argc, char** argv);
int cmd_replay(int argc, char** argv);
int cmd_eval(int argc, char** argv);
int cmd_calibrate(int argc, char** argv);
int cmd_junction(int argc, char** argv);
int cmd_record(int argc, char** argv);
int cmd_camera(int argc, char** argv);
int cmd_base(int argc, char** argv);
int cmd_check_config(int argc, char** argv);
int cmd_bench(int argc, char** argv);
int cmd_report(int argc, char** argv);
int cmd_log(int argc, char** argv);

// For commands not in this build yet: one line naming the issue, exit status 2.
int not_available(const char* command, int issue);

}  // namespace lrnav::fw

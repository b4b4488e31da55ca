# lrnav sim command-line contract (issue #4 item 6), run as: cmake -DLRNAV=... -DWORLDS=... -DOUT=... -P
file(MAKE_DIRECTORY ${OUT})

# check(MESSAGE CONDITION...): fails the test with MESSAGE unless the condition holds.
function(check msg)
  if(NOT (${ARGN}))
    message(FATAL_ERROR "lrnav sim: ${msg}")
  endif()
endfunction()

# 1. A short run with --json and --log.
execute_process(COMMAND ${LRNAV} sim --minutes 0.2 --seed 3 --json --log ${OUT}/log.csv --quiet
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
check("exit status ${rc}: ${err}" rc EQUAL 0)
foreach(key sim_minutes distance_m collisions min_clearance_m corridors_visited turns dead_ends cpu coverage
            obstacle_collisions protective_stops safety_interventions path_blocked min_obstacle_clearance_m)
  string(JSON v ERROR_VARIABLE jerr GET "${out}" ${key})
  check("JSON key '${key}' missing: ${jerr} in ${out}" jerr STREQUAL "NOTFOUND")
endforeach()
string(JSON minutes GET "${out}" sim_minutes)
check("sim_minutes ${minutes}, asked for 0.2" minutes GREATER_EQUAL 0.2 AND minutes LESS 0.21)
string(JSON world GET "${out}" world)
check("default world is '${world}'" world STREQUAL "built-in")
string(JSON ntasks LENGTH "${out}" cpu tasks)
check("cpu.tasks has ${ntasks} entries" ntasks GREATER 2)
set(found_watchdog FALSE)
math(EXPR last "${ntasks} - 1")
foreach(i RANGE ${last})
  string(JSON name GET "${out}" cpu tasks ${i} name)
  string(JSON count GET "${out}" cpu tasks ${i} count)
  string(JSON maxus GET "${out}" cpu tasks ${i} max_us)
  if(name STREQUAL "watchdog")
    set(found_watchdog TRUE)
    check("watchdog ran ${count} times in 12 s" count GREATER 300)
  endif()
endforeach()
check("no watchdog task in cpu.tasks" found_watchdog)

file(STRINGS ${OUT}/log.csv lines)
list(LENGTH lines n)
list(GET lines 0 header)
string(FIND "${header}" "t_s,x_m,z_m,yaw_deg,v_mps,w_dps,state,heading_deg,distance_m,collision" at)
check("log header is '${header}'" at EQUAL 0)
# 12 s at 30 Hz: 360 ticks (plus the header), a tick or two either way.
check("log has ${n} lines for 12 s at 30 Hz" n GREATER 355 AND n LESS 370)
list(GET lines 1 first)
string(REPLACE "," ";" cols "${first}")
list(GET cols 1 x0)
list(GET cols 2 z0)
check("the built-in world starts at (0, 0), log says (${x0}, ${z0})" x0 EQUAL 0 AND z0 EQUAL 0)

# 2. A world file and the text summary.
execute_process(COMMAND ${LRNAV} sim --world ${WORLDS}/small_t.toml --minutes 0.05 --quiet
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
check("small_t: exit ${rc}: ${err}" rc EQUAL 0)
string(FIND "${out}" "world small_t" at)
check("summary does not name the world: ${out}" at GREATER_EQUAL 0)
string(FIND "${out}" "min clearance" at)
check("summary has no clearance: ${out}" at GREATER_EQUAL 0)

# 3. --frames records a replayable folder: one PGM per frame and truth.csv.
file(REMOVE_RECURSE ${OUT}/frames)
execute_process(COMMAND ${LRNAV} sim --minutes 0.05 --frames ${OUT}/frames --quiet
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
check("--frames: exit ${rc}: ${err}" rc EQUAL 0)
file(GLOB pgms ${OUT}/frames/frame_*.pgm)
list(LENGTH pgms npgm)
check("--frames wrote ${npgm} frames for 3 s at 30 Hz" npgm GREATER 85 AND npgm LESS 95)
file(SIZE ${OUT}/frames/frame_000000.pgm size)
check("frame_000000.pgm is ${size} bytes, not a 32x24 P5" size EQUAL 781)
file(STRINGS ${OUT}/frames/truth.csv truth)
list(LENGTH truth ntruth)
math(EXPR want "${npgm} + 1")
check("truth.csv has ${ntruth} lines for ${npgm} frames" ntruth EQUAL want)
list(GET truth 0 theader)
check("truth.csv header '${theader}'" theader STREQUAL "frame,t_s,x_m,z_m,yaw_deg")

# 3b. An obstacle world (issue #10): the layer's columns in the log, the obstacle keys filled.
execute_process(COMMAND ${LRNAV} sim --world ${WORLDS}/boxes_corridor.toml --minutes 0.3 --json --log ${OUT}/obs.csv --quiet
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
check("obstacle world: exit ${rc}: ${err}" rc EQUAL 0)
string(JSON oc GET "${out}" obstacle_collisions)
check("obstacle_collisions ${oc}" oc GREATER_EQUAL 0)
string(JSON moc GET "${out}" min_obstacle_clearance_m)
check("min_obstacle_clearance_m ${moc}" moc GREATER 0)
file(STRINGS ${OUT}/obs.csv olines)
list(GET olines 0 oheader)
string(FIND "${oheader}" ",faults,reason,obstacle_clearance_m,min_obstacle_clearance_m,obstacle_collision,safety_action,safety_reason,safety_free_m,protective_stops,safety_interventions,path_blocked,vision_kl_bits,vision_obstacle,odo_heading_deg" at)
check("obstacle log header '${oheader}'" at GREATER 0)
list(GET olines 100 orow)
# ... then the explorer's odometric heading (odo_heading_deg, signed degrees).
string(REGEX MATCH ",(pass|slow|stop|hold),[a-z ]*,[0-9.]+,[0-9]+,[0-9]+,[01],[0-9.]+,[01],-?[0-9.]+$" otail "${orow}")
string(LENGTH "${otail}" otail_len)
check("obstacle log row '${orow}' ends in the layer's columns" otail_len GREATER 0)

# 4. A malformed world is rejected with file, line and reason.
file(WRITE ${OUT}/bad.toml "[robot]\nx = 0.0\nzz = 0.0\n[[corridor]]\nx0 = -1\nz0 = -1\nx1 = 1\nz1 = 10\n")
execute_process(COMMAND ${LRNAV} sim --world ${OUT}/bad.toml --minutes 0.05
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
check("bad world: exit ${rc}" rc EQUAL 2)
string(FIND "${err}" "bad.toml:3: unknown key 'zz' in [robot]" at)
check("bad world message: ${err}" at GREATER_EQUAL 0)

# 4b. --config: a malformed configuration is rejected with its file and line; a valid one
# (the robot's own, firmware/lrnav.toml) runs, and the summary has the wall guard's stops.
file(WRITE ${OUT}/bad_config.toml "[explorer]\nbranch_memory = true\nsonar_guard_m = 7.5\n")
execute_process(COMMAND ${LRNAV} sim --config ${OUT}/bad_config.toml --minutes 0.05 --json
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
check("bad config: exit ${rc}: ${err}" rc EQUAL 2)
string(FIND "${err}" "bad_config.toml:3:" at)
check("bad config message names neither the file nor line 3: ${err}" at GREATER_EQUAL 0)
string(FIND "${err}" "sonar_guard_m" at)
check("bad config message does not name the key: ${err}" at GREATER_EQUAL 0)
file(WRITE ${OUT}/bad_syntax.toml "[explorer]\nbranch_memory = true\n\nsonar_guard_m 0.5\n")
execute_process(COMMAND ${LRNAV} sim --config ${OUT}/bad_syntax.toml --minutes 0.05
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
check("bad config syntax: exit ${rc}: ${err}" rc EQUAL 2)
string(FIND "${err}" "bad_syntax.toml:4:" at)
check("bad config syntax message: ${err}" at GREATER_EQUAL 0)
execute_process(COMMAND ${LRNAV} sim --config ${OUT}/no_such_config.toml --minutes 0.05
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
check("missing config: exit ${rc}: ${err}" rc EQUAL 2)
string(FIND "${err}" "no_such_config.toml" at)
check("missing config message: ${err}" at GREATER_EQUAL 0)
execute_process(COMMAND ${LRNAV} sim --config ${CONFIG} --minutes 0.05 --json --quiet
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
check("--config ${CONFIG}: exit ${rc}: ${err}" rc EQUAL 0)
string(JSON guards ERROR_VARIABLE jerr GET "${out}" wall_guards)
check("--config: JSON key 'wall_guards' missing: ${jerr} in ${out}" jerr STREQUAL "NOTFOUND")
check("--config: wall_guards '${guards}'" guards GREATER_EQUAL 0)
string(JSON minutes GET "${out}" sim_minutes)
check("--config: sim_minutes ${minutes}, asked for 0.05" minutes GREATER_EQUAL 0.05 AND minutes LESS 0.06)

# 5. Bad options are named.
execute_process(COMMAND ${LRNAV} sim --minutes abc RESULT_VARIABLE rc ERROR_VARIABLE err)
check("--minutes abc: exit ${rc}" rc EQUAL 2)
string(FIND "${err}" "--minutes" at)
check("--minutes abc message: ${err}" at GREATER_EQUAL 0)
execute_process(COMMAND ${LRNAV} sim --log /nonexistent/dir/log.csv --minutes 0.05 RESULT_VARIABLE rc ERROR_VARIABLE err)
check("unwritable log: exit ${rc}" rc EQUAL 2)
string(FIND "${err}" "/nonexistent/dir/log.csv" at)
check("unwritable log message: ${err}" at GREATER_EQUAL 0)
message(STATUS "lrnav sim command line: all checks passed")

# Fuzz targets of the files lrnav reads (issue 8): frame images (PGM/PPM, JPEG), the TOML
# configuration, world files, the calibration file, the floor calibration and the replay
# folder (its listing, frames, meta.json, truth.csv). The firmware's readers are compiled
# here from their sources alone, so the fuzz build does not build the whole firmware.
set(fw ${PROJECT_SOURCE_DIR}/firmware)
add_library(lrnav_fuzz_fw STATIC ${fw}/config.cpp ${fw}/args.cpp ${fw}/dataset.cpp ${fw}/json_mini.cpp
  ${fw}/geometry_stage.cpp ${fw}/replay_session.cpp ${fw}/image_entropy.cpp)
target_link_libraries(lrnav_fuzz_fw PUBLIC lrnav_core lrnav_hal lrnav_drv_file lrnav_drv_p3at PkgConfig::TOMLPP
  PkgConfig::TURBOJPEG)

lrnav_add_fuzzer(pnm LIBS lrnav_drv_file)
lrnav_add_fuzzer(jpeg LIBS lrnav_drv_file)
lrnav_add_fuzzer(config LIBS lrnav_fuzz_fw)
lrnav_add_fuzzer(world LIBS lrnav_drv_sim)
lrnav_add_fuzzer(calibration LIBS lrnav_core)
lrnav_add_fuzzer(dataset LIBS lrnav_fuzz_fw)
lrnav_add_fuzzer(floor_calibration LIBS lrnav_fuzz_fw)
# Inputs up to 2 KiB (four files of a few hundred bytes): a JPEG header may claim 16384 x 16384
# and each such file costs a 2048 x 2048 decode; the decoders alone are fuzzed at 8 KiB above.
lrnav_add_fuzzer(replay_dir MAX_LEN 2048 LIBS lrnav_fuzz_fw)

# Fuzz targets of the base drivers' outside bytes (issue 6): the Pioneer serial stream, in
# both directions, and CAN frames into the CiA 402 base and the simulated drive.
lrnav_add_fuzzer(p3at_stream LIBS lrnav_drv_p3at lrnav_drv_p3at_sim)
lrnav_add_fuzzer(can_frames LIBS lrnav_drv_can)

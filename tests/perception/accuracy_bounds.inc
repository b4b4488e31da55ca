// key (group/quantity/metric), upper bound?, limit, what. See docs/accuracy.md: all of
// issue 2's targets are met on the render set with the shipped calibration; the per-measure
// rows hold the recorded level of the measures the fusion relies on.
{"drive/heading/mae", true, 1.5, "[target] filtered heading MAE on the drives <= 1.5 deg"},
{"drive/heading/p95", true, 4.0, "[target] filtered heading p95 on the drives <= 4 deg"},
{"drive/heading/sign_ok_pct", false, 98.0, "[target] filtered sign correct on >= 98% of |yaw| >= 5 frames"},
{"drive/distance/median_rel", true, 0.20, "[target] filtered distance median relative error (1.5-10 m)"},
{"orientation/heading_raw/mae", true, 3.0, "[target] per-frame fused heading MAE on the sweeps <= 3 deg"},
{"orientation/heading_raw/sign_ok_pct", false, 98.0, "[target] fused sign correct on >= 98% of |yaw| >= 5 frames"},
{"orientation/col_phase/mae", true, 1.2, "recorded level: phase measure MAE on the sweeps (0.87 deg)"},
{"drive/col_phase/mae", true, 2.0, "recorded level: phase measure MAE on the drives (1.60 deg)"},
{"orientation/col_lights/p95", true, 8.0, "recorded level: lights measure p95 on the sweeps (5.1 deg)"},

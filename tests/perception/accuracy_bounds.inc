// key (group/quantity/metric), upper bound?, limit, what. See docs/accuracy.md.
{"orientation/heading_raw/mae", true, 3.0, "[target] per-frame fused heading MAE on the sweeps <= 3 deg"},
{"orientation/heading_raw/sign_ok_pct", false, 98.0, "[target] sign correct on >= 98% of |yaw| >= 5 frames"},
{"orientation/col_phase/mae", true, 1.2, "recorded level: phase measure MAE on the sweeps"},
{"drive/heading/mae", true, 2.0, "recorded level (target 1.5): filtered heading MAE on the drives"},
{"drive/heading/p95", true, 5.0, "recorded level (target 4): filtered heading p95 on the drives"},
{"drive/heading/sign_ok_pct", false, 96.5, "recorded level (target 98): filtered sign on the drives"},
{"drive/distance/median_rel", true, 0.6, "recorded level (target 0.2): filtered distance median error"},

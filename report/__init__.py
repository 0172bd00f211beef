"""Analysis and report stage: K_V, FRF, Poincare maps, waterfall, sensitivity, gauges, summary."""

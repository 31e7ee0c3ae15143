"""Command-line tools: run_scenario, analyze_bag, optimize_curve, damper_demo."""

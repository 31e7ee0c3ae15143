"""The numeric core: laws, curves, metrics, the sample guard, the JIT shim (no ROS, no plant)."""

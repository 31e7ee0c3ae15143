"""The numeric core: laws, curves, metrics, paths, the atomic write, the JIT shim (no ROS)."""

"""damper_control: semi-active damper control with optimized nonlinear damping curves."""

"""sim_plant: the plant models, roads and the simulation kernel (numeric core, no ROS)."""

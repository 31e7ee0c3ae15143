"""sim_plant: the plant layer (models, roads, the simulation kernel); no ROS, imports the core."""

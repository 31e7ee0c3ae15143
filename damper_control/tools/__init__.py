"""Tools over the plant: scenarios (one run, any transport) and the analysis of recorded runs."""

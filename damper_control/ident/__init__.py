"""Identification of a damper from dyno tests: the map F(v, I) and the valve (issue 22).

A peer of :mod:`damper_control.optim`: imports the core, the bag layer and sim_plant
(numpy / scipy). ``identify_damper`` (damper_control/cli/identify_damper.py) is its CLI.
"""

"""Test session setup: isolate DDS and point ament at the venv prefix."""

import os
import sys

# A unique DDS domain per test run (CI sets one; a developer's run picks from its pid).
os.environ.setdefault('ROS_DOMAIN_ID', str(5 + os.getpid() % 90))
os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
os.environ.setdefault('AMENT_PREFIX_PATH', sys.prefix)

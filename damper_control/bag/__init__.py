"""rosbag2 bags (MCAP) without rosbag2 or rclpy: topic contract, CDR codecs, writer, reader.

Imports the numeric core only. The public names of the writer and the reader are re-exported
here, so that ``from damper_control.bag import BagWriter, read_series`` is the one import.
"""

from damper_control.bag.rosbag import *  # noqa: F401,F403
from damper_control.bag.rosbag import __all__  # noqa: F401

"""ROS 2 adapters: the three nodes, their shared plumbing and the process supervisor.

The only folder that may import rclpy or ROS message packages.
"""

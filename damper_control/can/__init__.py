"""The vehicle bus, ROS-free: the CAN wire contract of the package.

- :mod:`~damper_control.can.timing`: frame bits with worst-case stuffing (classic CAN and
  CAN FD), bus load and worst-case response times (Davis et al. 2007).
"""

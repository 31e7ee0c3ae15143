"""The controller's watchdog: a node-clock timer that meets the sensor timeout on time (ROS).

A timer on the node clock that the guard reschedules by the moment the sensor timeout would
expire (``SampleGuard.tick`` returns it). The timer fires ``EARLY_NS`` (1 ms) before that
moment (about once per timeout while samples flow); within the last millisecond the node's
spin loop polls the executor without blocking and runs the watchdog at the timeout itself
(:meth:`WatchdogMixin.poll_deadline`), so failsafe leaves within the poll's latency (tens of
us), not the timer's (0.2-0.8 ms here), and samples are served up to the last moment. The
sample path pays nothing for it beyond reading the system clock (the spin loop reads one
attribute per event). Under simulation time the timer alone runs (it follows /clock).

:class:`WatchdogMixin` is mixed into :class:`~damper_control.ros.controller_node.ControllerNode`:
it uses the node's ``_guard``, ``_watchdog`` (the timer), ``_clock``, ``_write_logs`` and
``publish_diagnostics``, and keeps ``_sim``, ``_period_ns``, ``_deadline`` and
``_timeout_late_ns`` (the last timeout's failsafe after the timeout, ns; diagnostics).
"""

import time

import rclpy

MIN_TICK_NS = 100_000  # the watchdog timer never runs more often than every 0.1 ms
# The watchdog timer wakes this long before the sensor timeout; the node's spin loop then
# polls the executor up to the timeout itself (:meth:`WatchdogMixin.poll_deadline`).
# Measured here (2 cores, load ~5): an EventsExecutor timer fires 0.2 ms late at the median
# and up to 0.75 ms at p99 even at SCHED_FIFO (spin_once's own timeout 0.15 / 0.3 ms); the
# poll lands within 0.05 ms (p99). 1 ms covers the timer's p99 with room; it costs at most
# 1 ms of polling per sensor timeout, and nothing while samples flow.
EARLY_NS = 1_000_000


class WatchdogMixin:
    """The watchdog's timer callback, its rescheduling and the spin loop's deadline poll."""

    def _tick(self):
        """Run the watchdog: the guard's command first, then logs and diagnostics."""
        g = self._guard
        if g is None or self._watchdog is None:
            return
        now = self._clock.now().nanoseconds
        self._sim = self._clock.ros_time_is_active
        was_out = g.timed_out
        due = g.tick(now)
        if g.timed_out and not was_out:  # how late the timeout's failsafe left (diagnostics)
            self._timeout_late_ns = now - g.rx_last - int(round(g.config.sensor_timeout * 1e9))
        self._schedule(now, due)
        if g.events:
            self._write_logs()
            self.publish_diagnostics()

    def poll_deadline(self, executor):
        """Spin ``executor`` without blocking up to the pending sensor timeout, then tick.

        The spin loop calls this while :attr:`_deadline` is set (the watchdog timer woke
        ``EARLY_NS`` before the timeout): samples are still served as they come, and the
        failsafe leaves at the timeout itself, not a timer latency after it. A valid sample
        ends the wait at once (the tick then re-arms the timer for the new timeout).
        """
        deadline, g = self._deadline, self._guard
        rx = g.rx_last if g is not None else None
        while (time.time_ns() < deadline and self._guard is g and g is not None
               and g.rx_last == rx):
            executor.spin_once(timeout_sec=0.0)
        self._deadline = 0
        self._tick()

    def _schedule(self, now, due):
        """Set the watchdog timer to fire at ``due`` (node clock, ns).

        The first failsafe of a sensor timeout is the one that must be on time: the timer
        is set ``EARLY_NS`` before it, and within that the deadline is handed to the spin
        loop (:meth:`poll_deadline`) while the timer stays armed for the timeout itself
        (another executor than the node's own loop still gets the watchdog on time, less
        its latency). Under simulation time the timer alone runs (it follows /clock).
        """
        g = self._guard
        if not self._sim and g.rx_last is not None and not g.timed_out:
            if due - now > EARLY_NS:
                due -= EARLY_NS
            else:
                self._deadline = due
        period = max(int(due - now), MIN_TICK_NS)
        if period != self._period_ns:
            self._watchdog.timer_period_ns = period
            self._period_ns = period
        self._watchdog.reset()


def spin(node, executor, stop):
    """Spin the controller until ``stop``: the deadline poll within EARLY_NS of a timeout.

    At the end the node's stop (failsafe_on_stop) and finish.
    """
    while rclpy.ok() and not stop.is_set():
        if node._deadline:  # a sensor timeout is less than EARLY_NS away
            node.poll_deadline(executor)
        else:
            executor.spin_once(timeout_sec=0.1)
    node.stop()
    node.finish()

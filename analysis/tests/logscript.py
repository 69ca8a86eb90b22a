"""Builders of small hand-made logs, written with lcm.EventLog and the real nbmsg types
(imported by the tests that use them, so a stale build breaks only those)."""

from __future__ import annotations

from navbench.analysis import messages, synthetic

nb = messages.nbmsg
E = nb.task_event_t
S = nb.nav_telemetry_t
G = nb.game_event_t


class Script:
    """Collects (utime, channel, message) and writes them in time order."""

    def __init__(self):
        self.items = []

    def add(self, utime, channel, msg):
        self.items.append((utime, len(self.items), channel, msg))
        return self

    def event(self, utime, task_id, event, robot=(0.0, 0.0), target=(1.0, 0.0), **kw):
        return self.add(
            utime,
            "TASK_EVENT",
            synthetic.task_event_msg(utime, task_id, event, robot, target, **kw),
        )

    def truth(self, utime, robots):
        return self.add(utime, "SIM_TRUTH", synthetic.truth_msg(utime, robots))

    def telemetry(self, utime, task_id, state, samples, strategy="tbb", **kw):
        """One robot's cycle, as a planner sends it: a batch of that one robot."""
        robot = synthetic.telemetry_msg(utime, task_id, state, strategy, samples, **kw)
        return self.add(utime, "NAV_TELEMETRY", synthetic.batch_msg([robot]))

    def batch(self, utime, robots, **kw):
        """A batch of several robots (synthetic.telemetry_msg messages)."""
        return self.add(utime, "NAV_TELEMETRY", synthetic.batch_msg(robots, **kw))

    def game(self, utime, kind, violator, **kw):
        return self.add(utime, "GAME_EVENT", synthetic.game_event_msg(utime, kind, violator, **kw))

    def write(self, path):
        with synthetic.LogWriter(path) as log:
            for utime, _, channel, msg in sorted(self.items, key=lambda i: (i[0], i[1])):
                log.write(utime, channel, msg)
        return path

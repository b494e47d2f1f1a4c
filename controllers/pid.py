"""A PID term with output and integrator limits (anti-windup by clamping)."""

from __future__ import annotations


class PID:
    """u = kp e + ki int(e) + kd de/dt; ``derivative`` may be given (e.g. a measured rate)."""

    def __init__(self, kp: float, ki: float = 0.0, kd: float = 0.0, limit: float = float("inf"),
                 i_limit: float = float("inf")):
        self.kp, self.ki, self.kd = kp, ki, kd
        self.limit, self.i_limit = limit, i_limit
        self.reset()

    def reset(self) -> None:
        self.integral = 0.0
        self.prev = None

    def __call__(self, error: float, dt: float, derivative: float | None = None) -> float:
        if derivative is None:
            derivative = 0.0 if self.prev is None else (error - self.prev) / dt
        self.prev = error
        self.integral = min(max(self.integral + error * dt, -self.i_limit), self.i_limit)
        u = self.kp * error + self.ki * self.integral + self.kd * derivative
        return min(max(u, -self.limit), self.limit)

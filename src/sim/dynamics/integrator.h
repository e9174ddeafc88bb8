// Classical fourth-order Runge-Kutta step for a fixed step h, inputs held
// constant over the step (zero-order hold). f(t, x) returns dx/dt.
#pragma once

namespace rvd {

// With k1 = f(t, x) already known (the caller evaluated it, or part of it,
// for something else): the same step.
template <typename State, typename Derivative>
State rk4_step(const State& x, const State& k1, double t, double h, Derivative&& f) {
  const State k2 = f(t + 0.5 * h, State(x + (0.5 * h) * k1));
  const State k3 = f(t + 0.5 * h, State(x + (0.5 * h) * k2));
  const State k4 = f(t + h, State(x + h * k3));
  return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

template <typename State, typename Derivative>
State rk4_step(const State& x, double t, double h, Derivative&& f) {
  return rk4_step(x, State(f(t, x)), t, h, f);
}

}  // namespace rvd

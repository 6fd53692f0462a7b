#!/usr/bin/python3
"""Checks of analysis/spinup.py on series with a known answer."""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import spinup  # noqa: E402

t = np.arange(0, 30, 0.05)
# r_S/R relaxing as 0.6 + 0.1 exp(-t/2): within 0.01 of the end from t = 2 ln 10 on
y = 0.6 + 0.1 * np.exp(-t / 2)
t_est = spinup.established(t, y, 0.01)
assert abs(t_est - 2 * np.log(10)) <= 0.05, t_est
# a running mean of a constant is the constant, and lags a step by its width
assert np.allclose(spinup.running_mean(t, np.full_like(t, 0.3), 1.0), 0.3)
step = (t >= 10).astype(float)
m = spinup.running_mean(t, step, 1.0)
assert m[t < 9.9].max() == 0 and abs(m[np.searchsorted(t, 10.5)] - 0.5) < 0.06 and m[t > 11.1].min() == 1
# a slow drift is established only where the rest of the record stays within tolerance
ramp = 0.6 - 0.1 * t / 30
assert abs(spinup.established(t, ramp, 0.01) - 27.0) <= 0.06, spinup.established(t, ramp, 0.01)
# a jump in the last sample: established only there
jump = np.full_like(t, 0.6)
jump[-1] = 0.5
assert spinup.established(t, jump, 0.01) == t[-1]
# the per-rotation criterion: rotations of 4 s (15 rpm); r_S/R = 0.6 + 0.1 exp(-t/8)
# shrinks its step between rotation means by e^-0.5 a rotation: quasi-stationary at
# the end of the first rotation whose next two steps are both below 0.005
tt = np.arange(0, 60, 0.05)
rs = 0.6 + 0.1 * np.exp(-tt / 8)
t_qs, ends, means = spinup.quasi_stationary(tt, rs, 4.0, 0.005)
assert len(ends) == 14 and ends[0] == 4.0, ends  # the rotation ending at 60 s is not finished in the record
steps = np.abs(np.diff(means))
k = int(np.nonzero(steps < 0.005)[0][0])
assert t_qs == ends[k], (t_qs, ends[k])
assert steps[k - 1] >= 0.005 and (steps[k:k + 2] < 0.005).all()
# a plateau that is left again is not quasi-stationary until the record settles for good
bump = np.where((tt > 20) & (tt < 24), 0.65, 0.6)
t_b, _, _ = spinup.quasi_stationary(tt, bump, 4.0, 0.005)
assert t_b == 4.0, t_b  # flat over rotations 1 to 3 already: the criterion looks 2 rotations ahead, no further
t_none, _, _ = spinup.quasi_stationary(tt[:200], 0.6 + 0.02 * tt[:200], 4.0, 0.005)
assert t_none is None  # a steady drift of 0.08 per rotation never qualifies
print("spinup: OK")

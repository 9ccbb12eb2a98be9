"""The eigenvalues of tests/frozen_results.py's cases are those stored in
tests/data/frozen_results.csv: a change that moves the paper blade's, the real blades' or the
aeroelastic solves' eigenvalues beyond their solvers' own accuracy fails here, however the
accuracy tests around it fare."""
import numpy as np
import pytest

import frozen_results

STORED = frozen_results.stored()


@pytest.mark.parametrize("name", list(frozen_results.CASES))
def test_eigenvalues_are_the_stored_ones(name):
    solve, tolerance = frozen_results.CASES[name]
    values = np.asarray(solve(), dtype=complex)
    stored = STORED[name]
    assert values.shape == stored.shape
    change = np.abs(values - stored) / np.abs(stored)
    assert change.max() <= tolerance, (name, change.max(), values, stored)

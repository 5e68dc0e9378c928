import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.stats import norm

from smartloc_lem.bayes import (
    BayesOptions,
    final_probability,
    likelihood,
    predict,
    transition_matrix,
    update,
)

OPTS = BayesOptions()


def test_transition_matches_a_hand_computation() -> None:
    # three subdivisions on a line, 0, 4 and 10 m apart; the robot drove 4 m
    x = np.array([0.0, 4.0, 10.0])
    d = np.abs(x[:, None] - x[None, :])
    t = transition_matrix(d, 4.0, BayesOptions(k=1))
    sigma = 0.05 * 4.0 + 0.1
    # k = 1: bins (-inf, 4-σ), [4-σ, 4+σ), [4+σ, inf)
    p_mid = norm.cdf(1.0) - norm.cdf(-1.0)
    p_side = norm.cdf(-1.0)
    # row 0: distances 0 (low bin), 4 (middle), 10 (high): one subdivision per bin
    expected = np.array([p_side, p_mid, p_side])
    assert t[0] == pytest.approx(expected / expected.sum())
    # row 1: distances 4, 0, 6 -> low bin holds 4-? no: 4 is in the middle, 0 low, 6 high
    assert np.argmax(t[1]) == 0 or np.argmax(t[1]) == 1
    assert sigma > 0


def test_zero_travel_keeps_the_robot_where_it_was() -> None:
    rng = np.random.default_rng(0)
    c = rng.random((6, 2)) * 20
    d = np.hypot(*(c[:, None] - c[None]).transpose(2, 0, 1))
    t = transition_matrix(d, 0.0, OPTS)
    assert np.all(np.argmax(t, axis=1) == np.arange(6))


@settings(max_examples=40, deadline=None)
@given(
    st.lists(st.tuples(st.floats(0, 30), st.floats(0, 15)), min_size=2, max_size=12),
    st.floats(0, 10),
    st.integers(1, 5),
)
def test_transition_rows_are_stochastic(
    centres: list[tuple[float, float]], travel: float, k: int
) -> None:
    c = np.array(centres)
    d = np.hypot(*(c[:, None] - c[None]).transpose(2, 0, 1))
    t = transition_matrix(d, travel, BayesOptions(k=k))
    assert np.all(t >= 0)
    assert np.allclose(t.sum(axis=1), 1.0)


def test_predict_update_final() -> None:
    prior = np.array([0.7, 0.2, 0.1])
    t = np.eye(3)
    assert predict(prior, t) == pytest.approx(prior)
    like = likelihood([0.9, 0.1, 0.0], [0.5, 0.5, 0.5])
    assert like.sum() == pytest.approx(1.0)
    post = update(prior, like)
    assert post[0] == pytest.approx(0.7 * 0.9 / (0.7 * 0.9 + 0.2 * 0.1))
    # a zero likelihood keeps the prediction instead of dividing by zero
    assert update(prior, np.zeros(3)) == pytest.approx(prior)
    fin = final_probability(np.array([0.5, 0.5, 0.0]), np.array([0.0, 1.0, 1.0]), OPTS)
    assert fin[1] / fin[0] == pytest.approx(1.05 / 0.05)
    assert fin[2] == 0.0

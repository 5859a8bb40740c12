"""Where released grains start and which grains are the bed's surface (saltation/scenes.py),
on hand-made grain sets whose answer is known."""
import numpy as np
import pytest

from saltation.scenes import release_positions, surface_grains

D = 2.0e-4


def test_surface_grains_are_the_highest_tops_of_the_resting_grains_per_column():
    # five columns of one D across a 5 D wide box; the grain surface at 3 D
    grains = [  # (x, y, radius) in D; the expected surface grain of each column marked *
        (0.5, 1.5, 0.5), (0.5, 2.5, 0.5),            # 0: the upper one*, top at 3 D
        (1.5, 2.4, 0.65), (1.6, 2.55, 0.35),         # 1: the big one*, its top (3.05 D)
                                                     #    above the small one's (2.90 D),
                                                     #    though its centre is lower
        (2.5, 2.5, 0.5), (2.5, 4.2, 0.5),            # 2: the lower one*: the other flies
                                                     #    (centre more than D above 3 D)
                                                     # 3: no grain: no surface grain
        (4.2, 2.0, 0.5), (-0.5, 2.2, 0.5),           # 4: x = -0.5 D is 4.5 D across the
    ]                                                #    periodic edge: the second*
    x, y, r = (np.array(c) * D for c in zip(*grains))
    idx = surface_grains(x, y, r, 5 * D, D, 3 * D, D)
    assert idx.tolist() == [1, 2, 4, 7]
    # one column as wide as the box: the highest top of all resting grains
    assert surface_grains(x, y, r, 5 * D, 5 * D, 3 * D, D).tolist() == [2]
    # nothing resting (all above surface + D): no surface grain
    assert surface_grains(x, y + 10 * D, r, 5 * D, D, 3 * D, D).size == 0


@pytest.mark.parametrize("seed", range(20))
def test_release_positions_lie_in_the_band_and_apart_across_the_periodic_edge(seed):
    # ten grains in a box only six spacings wide: pairs across the periodic edge are
    # common, and must be as far apart as the others (distances exact: no tolerance)
    rng = np.random.default_rng(seed)
    width, surface, spacing = 9 * D, 4 * D, 1.5 * D
    x, y = release_positions(10, rng, width, surface, 5 * D, 20 * D, spacing)
    assert x.shape == y.shape == (10,)
    assert np.all((x >= 0) & (x < width))
    assert np.all((y >= surface + 5 * D) & (y <= surface + 20 * D))
    dx = np.abs(x[:, None] - x[None, :])
    dx = np.minimum(dx, width - dx)
    dist = np.hypot(dx, y[:, None] - y[None, :])
    assert np.all(dist[np.triu_indices(10, 1)] >= spacing)
    # the same seed, the same positions
    again = release_positions(10, np.random.default_rng(seed), width, surface, 5 * D,
                              20 * D, spacing)
    np.testing.assert_array_equal(np.r_[x, y], np.r_[again[0], again[1]])


def test_release_positions_that_cannot_fit_are_an_error():
    # a band of zero height two spacings wide (periodic) holds two grains, not three
    rng = np.random.default_rng(0)
    assert release_positions(2, rng, 2 * D, 0.0, 5 * D, 5 * D, 0.99 * D)[0].size == 2
    with pytest.raises(ValueError, match="cannot place 3 released grains"):
        release_positions(3, rng, 2 * D, 0.0, 5 * D, 5 * D, 1.01 * D)

"""Every method's coverage claim, on the thesis lakebed (θ = 2.3°) and the sample lake."""

import numpy as np
import pytest

from lakecover_planner.core.coverage import report
from lakecover_planner.core.samples import load_sample
from lakecover_planner.core.stations import adaptive, sigma, uniform
from lakecover_planner.core.survey import make_survey


@pytest.fixture(scope='module')
def thesis():
    return make_survey(load_sample('thesis'), half_angle_deg=2.3)


@pytest.fixture(scope='module')
def lake():
    return make_survey(load_sample('lake'), half_angle_deg=30.0, min_depth=3.0)


def assert_on_water(survey, stations):
    xmin, ymin, xmax, ymax = survey.bathy.bounds()
    assert ((stations >= [xmin, ymin]) & (stations <= [xmax, ymax])).all()
    rows, cols = survey.bathy.cell_of(stations[:, 0], stations[:, 1])
    assert survey.navigable[rows, cols].all()


@pytest.fixture(scope='module')
def thesis_plan(thesis):
    return adaptive.plan_adaptive(thesis)


@pytest.fixture(scope='module')
def lake_plan(lake):
    return adaptive.plan_adaptive(lake)


def test_adaptive_sample_lake_meets_its_targets(lake, lake_plan):
    st = lake_plan
    rep = report(lake, st)
    assert rep.coverage == 1.0
    assert rep.stations_per_n_star <= 1.15
    assert rep.overlap <= 0.30
    assert_on_water(lake, st)


def test_adaptive_thesis_meets_its_targets(thesis, thesis_plan):
    st = thesis_plan
    rep = report(thesis, st)
    assert rep.coverage == 1.0
    assert_on_water(thesis, st)
    assert rep.overlap <= 0.30
    assert rep.stations_per_n_star <= 1.15


@pytest.mark.parametrize('method', [sigma.plan_sigma1d, sigma.plan_sigma2d, sigma.plan_sigma2d_sqrt])
def test_sigma_methods_search_reaches_full_coverage(thesis, method):
    st = method(thesis)
    assert report(thesis, st).coverage == 1.0
    assert_on_water(thesis, st)


def test_sigma2d_as_published_reproduces_the_thesis_figure(thesis):
    # Thesis Fig. 2.10: 88.5 % coverage at θ = 2.3°; a 19×19 grid gives the same coverage.
    rep = report(thesis, sigma.plan_sigma2d(thesis, points=361))
    assert rep.stations == 361
    assert rep.coverage == pytest.approx(0.885, abs=0.01)


def test_sigma2d_map_has_jacobian_r(thesis):
    # det J_σ = r (thesis §2.2): a small square's image area ∝ r at its centre.
    r_tab = (thesis.bathy.depth[::-1] ** 2) / np.mean(thesis.bathy.depth**2)
    h = 1e-2
    for x, y in [(0.3, 0.4), (0.7, 0.2), (0.5, 0.8)]:
        p = np.array([[x, y], [x + h, y], [x, y + h]])
        u = sigma.sigma2d_map(thesis, p)
        jac = np.array([(u[1] - u[0]) / h, (u[2] - u[0]) / h]).T
        i, j = int(y * r_tab.shape[0]), int(x * r_tab.shape[1])
        assert np.linalg.det(jac) == pytest.approx(r_tab[i, j], rel=0.05)


def test_uniform_is_conservative(lake, lake_plan):
    st = uniform.plan_uniform(lake)
    rep = report(lake, st)
    assert rep.coverage == 1.0
    assert rep.stations > 2 * len(lake_plan)

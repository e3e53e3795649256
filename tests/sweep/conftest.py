"""One local Dask cluster (2 single-threaded worker processes) for the sweep tests."""

import pytest


@pytest.fixture(scope="session")
def client():
    from activecab.sweep.run import cluster_client, warm_up

    with cluster_client(workers=2) as c:
        warm_up(c)
        yield c

"""Test-suite settings shared by every module."""

import pytest
from threadpoolctl import threadpool_limits


@pytest.fixture(autouse=True, scope="session")
def single_blas_thread():
    """One BLAS thread: the matrices are small, and OpenBLAS threads only contend on a shared 2-core machine."""
    with threadpool_limits(1):
        yield

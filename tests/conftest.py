"""Test-suite settings shared by every module.

``pytest --perturb 1e-13``: run the suite with the round-off test switch on (every assembled M, D, K
perturbed by a relative 1e-13, see :mod:`h9.linear`); it sets ``H9_PERTURB_RTOL``, so subprocesses (the
CLI tests) inherit it. A result that fails under it depends on round-off.

BLAS threads: one, unless the run names a count (``OPENBLAS_NUM_THREADS`` / ``OMP_NUM_THREADS`` /
``MKL_NUM_THREADS`` set), which is then left in force (to check that no result depends on it).
"""

import os

import pytest
from threadpoolctl import threadpool_limits

from h9.linear import PERTURB_ENV

THREAD_ENV = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption("--perturb", type=float, default=None, metavar="RTOL",
                     help=f"perturb every assembled M, D, K by a relative RTOL (sets {PERTURB_ENV})")


def pytest_configure(config: pytest.Config) -> None:
    rtol = config.getoption("--perturb")
    if rtol is not None:
        os.environ[PERTURB_ENV] = repr(rtol)


def pytest_report_header(config: pytest.Config) -> list[str]:
    threads = {k: os.environ[k] for k in THREAD_ENV if k in os.environ} or "1 (tests/conftest.py)"
    return [f"h9: {PERTURB_ENV}={os.environ.get(PERTURB_ENV, '')!r}, BLAS threads {threads}, "
            f"OPENBLAS_CORETYPE={os.environ.get('OPENBLAS_CORETYPE', '')!r}"]


@pytest.fixture(autouse=True, scope="session")
def single_blas_thread():
    """One BLAS thread: the matrices are small, and OpenBLAS threads only contend on a shared 2-core machine."""
    if any(k in os.environ for k in THREAD_ENV):
        yield
        return
    with threadpool_limits(1):
        yield

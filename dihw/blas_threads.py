"""BLAS on one thread, around the dense and sparse work that gains nothing from more.

A threaded OpenBLAS call leaves its worker threads spinning for a while after it returns
(measured here: more than 0.13 s after a road's products, and still a second after a
Riccati solve), and on the 2-core machine they take a core from whatever runs next:

* the compiled vehicle engines start their kernels (and their threads) right after a road
  is sampled or an LQR gain solved: a quarter-car batch run just after took twice the CPU
  time (0.75 → 1.43 ms per simulation after a road's products; 0.41 → 0.80 ms after the
  LQR gains of 40 designs, one process each);
* SuperLU's supernodal kernels gain nothing from BLAS threads at the FEM's sizes, and on a
  loaded machine spinning threads slowed a factorisation by up to 50× (the coarse TEAM 7
  system: from ~7 s to ~5 min).

On one thread the road's products were faster even alone (64 ms against 73 ms for the DP5
stage heights of a 5 s ISO road at 20 m/s, best of 5). Entering the limit costs about 1 ms
(threadpoolctl inspects the loaded libraries), so it goes around whole solves and large
products, not around each small evaluation.
"""

from __future__ import annotations

from contextlib import AbstractContextManager

__all__ = ["one_blas_thread"]


def one_blas_thread() -> AbstractContextManager:
    """A context in which BLAS (OpenBLAS, MKL, BLIS) runs on one thread; the previous
    limits come back on exit (threadpoolctl's ``threadpool_limits``)."""
    from threadpoolctl import threadpool_limits

    return threadpool_limits(limits=1, user_api="blas")

# cython: language_level=3, boundscheck=False, wraparound=False
# distutils: language=c++
# distutils: define_macros=NPY_NO_DEPRECATED_API=NPY_1_7_API_VERSION
"""Compiled ghost creation for :class:`pysph_adaptive.domain.FastGhostDomainManager`.

PySPH's ``CPUDomainManager`` makes the ghosts of a periodic or mirror
domain by building one ``ParticleArray`` per boundary and array.  The
numpy version that replaced it (one index copy per step and property)
still cost about 1.2 ms per domain update at the wet film's quick size,
mostly in the many small numpy calls (eight index selections of four
lists, then one gather per property; 42 properties per fluid array): a
fifth of an adaptive run's step there, whatever the ghost count.

:func:`ghost_entries` finds the ghosts in one compiled pass per boundary,
in PySPH's order (that of its Python source; see ``domain.py``), with
PySPH's floating-point operations on the coordinates;
:func:`append_ghosts` appends them to the particle array, copying every
property of each ghost's real particle row by row.  The module is
compiled with ``-ffp-contract=off`` so that ``a + 2 (y_max - a)`` is not
fused into one multiply-add: the ghosts are PySPH's bit for bit
(``tests/test_domain.py``).
"""
import numpy as np

cimport numpy as cnp
from libc.string cimport memcpy
from libcpp.vector cimport vector
from libc.stdint cimport uint32_t, uint64_t

cnp.import_array()


cdef inline void _push(vector[double]& ex, vector[double]& ey,
                       vector[long]& eo, vector[char]& ef,
                       double x, double y, long o, char f) noexcept nogil:
    ex.push_back(x)
    ey.push_back(y)
    eo.push_back(o)
    ef.push_back(f)


def ghost_entries(double[::1] x, double[::1] y, double cs,
                  bint periodic_x, double xmin, double xmax, double xt,
                  bint periodic_y, double ymin, double ymax, double yt,
                  bint mirror_y):
    """The ghosts of the real particles at (``x``, ``y``) (already
    box-wrapped) for a strip of width ``cs`` inside each periodic or mirror
    boundary, in PySPH's order: periodic in x (low side, then high side),
    periodic in y (the corners made from the x ghosts, low then high, then
    the real particles near the top, then near the bottom), then mirrored
    in y (every entry so far near the top, then near the bottom).

    Returns ``(gx, gy, src, flip)``: the ghosts' coordinates, the index of
    the real particle each copies, and 1 where its y velocity is reversed
    (a mirror image)."""
    cdef Py_ssize_t n = x.shape[0], i, m
    cdef vector[double] ex, ey
    cdef vector[long] eo
    cdef vector[char] ef
    cdef double a
    with nogil:
        ex.reserve(2 * n)
        ey.reserve(2 * n)
        eo.reserve(2 * n)
        ef.reserve(2 * n)
        for i in range(n):
            _push(ex, ey, eo, ef, x[i], y[i], i, 0)
        if periodic_x:
            for i in range(n):
                if x[i] - xmin <= cs:
                    _push(ex, ey, eo, ef, x[i] + xt, y[i], i, 0)
            for i in range(n):
                if xmax - x[i] <= cs:
                    _push(ex, ey, eo, ef, x[i] - xt, y[i], i, 0)
        if periodic_y:
            m = <Py_ssize_t>ex.size()
            for i in range(n, m):          # corners, from the x ghosts
                if ey[i] - ymin <= cs:
                    _push(ex, ey, eo, ef, ex[i], ey[i] + yt, eo[i], 0)
            for i in range(n, m):
                if ymax - ey[i] <= cs:
                    _push(ex, ey, eo, ef, ex[i], ey[i] - yt, eo[i], 0)
            for i in range(n):
                if ymax - y[i] <= cs:
                    _push(ex, ey, eo, ef, x[i], y[i] - yt, i, 0)
            for i in range(n):
                if y[i] - ymin <= cs:
                    _push(ex, ey, eo, ef, x[i], y[i] + yt, i, 0)
        if mirror_y:
            m = <Py_ssize_t>ex.size()
            for i in range(m):
                a = ey[i]
                if ymax - a <= cs:
                    _push(ex, ey, eo, ef, ex[i], a + 2 * (ymax - a),
                          eo[i], 1)
            for i in range(m):
                a = ey[i]
                if a - ymin <= cs:
                    _push(ex, ey, eo, ef, ex[i], a + -2 * (a - ymin),
                          eo[i], 1)
    m = <Py_ssize_t>ex.size() - n
    gx = np.empty(m)
    gy = np.empty(m)
    src = np.empty(m, dtype=np.int64)
    flip = np.empty(m, dtype=np.uint8)
    cdef double[::1] vgx = gx, vgy = gy
    cdef cnp.int64_t[::1] vsrc = src
    cdef unsigned char[::1] vflip = flip
    for i in range(m):
        vgx[i] = ex[n + i]
        vgy[i] = ey[n + i]
        vsrc[i] = eo[n + i]
        vflip[i] = ef[n + i]
    return gx, gy, src, flip


cdef void _copy_rows(cnp.ndarray arr, cnp.int64_t[::1] src, Py_ssize_t n,
                     Py_ssize_t width):
    """Row ``n + k`` of ``arr`` (rows of ``width`` bytes) := row
    ``src[k]``."""
    cdef char* p = <char*>cnp.PyArray_DATA(arr)
    cdef Py_ssize_t k, m = src.shape[0]
    if width == 8:
        for k in range(m):
            (<uint64_t*>p)[n + k] = (<uint64_t*>p)[src[k]]
    elif width == 4:
        for k in range(m):
            (<uint32_t*>p)[n + k] = (<uint32_t*>p)[src[k]]
    else:
        for k in range(m):
            memcpy(p + (n + k) * width, p + src[k] * width, width)


def append_ghosts(pa, gx, gy, cnp.int64_t[::1] src, flip, int ghost_tag):
    """Append to ``pa`` (``n`` real particles, no ghosts) one ghost per
    entry of ``src``: every property copied from real particle
    ``src[k]``, then x, y := ``gx``, ``gy``, v reversed where ``flip``,
    tag := ``ghost_tag``; ``n`` stays the number of real particles."""
    cdef Py_ssize_t n = pa.get_number_of_particles()
    cdef Py_ssize_t m = src.shape[0]
    cdef cnp.ndarray arr
    if m == 0:
        return
    pa.resize(n + m)
    stride = pa.stride
    for name, carr in pa.properties.items():
        arr = carr.get_npy_array()
        _copy_rows(arr, src, n, stride.get(name, 1) * arr.itemsize)
    pa.get_carray('x').get_npy_array()[n:] = gx
    pa.get_carray('y').get_npy_array()[n:] = gy
    v = pa.get_carray('v').get_npy_array()
    f = np.flatnonzero(flip) + n
    if len(f):
        v[f] = v[f] * -1.0
    pa.get_carray('tag').get_npy_array()[n:] = ghost_tag
    pa.set_num_real_particles(n)

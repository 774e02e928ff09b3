# cython: language_level=3, embedsignature=True
# distutils: language=c++
# distutils: define_macros=NPY_NO_DEPRECATED_API=NPY_1_7_API_VERSION
"""A linked-list neighbour search whose cells follow the finest particle.

PySPH's ``LinkedListNNPS`` bins every particle into cells of side
``radius_scale * h_max`` and scans the 3 x 3 (x 3) cells around a particle.
With particles of several spacings, that cell is the coarsest particle's
support, and a fine particle scans many times as many candidates as it
has neighbours (16 x in 2D at a 4:1 spacing ratio).

``FineCellNNPS`` bins into smaller cells.  Their size (``cell_rule``):

* ``'cost'`` (the default): the size, between the coarsest support /
  ``max_divisions`` and the coarsest support, of least modelled query
  cost over every particle's h (``cheapest_cell``, ``_histogram_cost``): a
  query of support 2h visits (2k + 1)^dim cells, k = ceil(2h / cell),
  each costing ``CELL_VISIT`` distance tests plus one per candidate.
  PySPH's cell is kept unless another is ``CHOICE_MARGIN`` cheaper, so
  with h nearly uniform the cells are PySPH's.  Chosen afresh at every
  domain update from the current h alone (a restarted run chooses as
  the run it continues).
* ``'divide'``: the coarsest support divided into ``n = floor(h_max /
  h_min)`` (at most ``max_divisions``) per side.  One particle with a
  small h (a split child whose h is below its level's) then shrinks
  every cell, and the particles whose support is just over a whole
  number of cells reach one cell further each way: on the paper-size
  wet film's state at step 122,000 the queries visited 25 cells (liquid)
  and 81 (gas) on average, and an evaluation took 7-11 % longer than
  with the cost rule's cells (``docs/benchmarks.md``, "The cell size").

Any cell size gives the same neighbours.  Per source array and cell it
keeps the largest h of the cell's particles (``h_cell``) and the
largest h within reach of the cell
(``H``, a running maximum over the cells within ``radius_scale * h_max``).
For a particle i it visits the cells within ``radius_scale * max(h_i,
H)`` and skips, before touching its particles, every cell whose nearest
point is at least ``radius_scale * max(h_i, h_cell)`` away.  It returns
the same neighbours as ``LinkedListNNPS``: every j with ``|x_ij| <
radius_scale * max(h_i, h_j)`` (the symmetric support of the scheme).

A coarse particle's reach spans many fine cells, and for a source array
that fills little of the domain (the wall, or the liquid seen from the
far gas) most of them are empty.  In 2D, per source array, a summed-area
table of the cell counts answers "is any source particle in this block
of cells?" with four lookups: the search returns at once when its whole
block is empty and skips each empty row of cells.

In 2D the scan writes every candidate into the neighbour array and keeps
it only if it is a neighbour (no branch on the distance test, whose
outcome a processor cannot predict); room for all candidates of the block
is reserved first.  On the quick wet film's adaptive C_r = 1.2 state
(serial, ``benchmarks/query_cost.py``) this roughly halved the time of a
query, and in uniform Level 2 it took 345 -> 226 ns.

Binning coarse particles also into coarser cells (2, 4 fine cells per
side, the level picked per query by a cost model) made the coarse
particles' queries about a third faster in such a sweep, but 300 steps
of the same run, alternating, were no faster (5.07 against 5.08 ms per
step on two threads; 38.4 against 38.9 ms on the paper-size state), so it
is not used.

Compiled at first use with compyle, like PySPH's equations, and cached in
``~/.pysph/source``; see :mod:`pysph_adaptive.nnps`.
"""
from libc.math cimport ceil
from cyarray.carray cimport DoubleArray, IntArray, UIntArray
from pysph.base.nnps_base cimport (NNPSParticleArrayWrapper,
                                   find_cell_id_raw, get_valid_cell_index,
                                   norm2, UINT_MAX)
from pysph.base.linked_list_nnps cimport LinkedListNNPS

cimport cython


cdef inline double _gap(double x, double lo, double size) noexcept nogil:
    """Distance from x to the interval [lo, lo + size] (0 inside)."""
    if x < lo:
        return lo - x
    if x > lo + size:
        return x - lo - size
    return 0.0


cdef inline int _block(int* t, int w, int x0, int x1, int y0,
                       int y1) noexcept nogil:
    """Particles in the fine cells (x0..x1, y0..y1), from the summed-area
    table ``t`` of row width ``w`` (see ``_count_table``)."""
    return (t[(y1 + 1) * w + x1 + 1] - t[y0 * w + x1 + 1]
            - t[(y1 + 1) * w + x0] + t[y0 * w + x0])


@cython.boundscheck(False)
@cython.wraparound(False)
@cython.cdivision(True)
cdef inline long _scan_2d(double x, double y, double z, double hi,
                          double rs2, double* s_x, double* s_y, double* s_z,
                          double* s_h, unsigned int* head,
                          unsigned int* next, double* hm, double cs,
                          double x_lo, double y_lo, int x0, int x1, int y0,
                          int y1, int ncx, int* t, int w,
                          unsigned int* out, long n) noexcept nogil:
    """Append to ``out`` (from index n; room reserved for every particle
    of the block) every source j in the cells (x0..x1, y0..y1) with
    ``|x_ij|^2 < rs2 max(h_i, h_j)^2``; returns the new length.  Every
    candidate is written and the end advanced only for a neighbour: no
    branch on the distance test."""
    cdef int iy, ix
    cdef long row
    cdef unsigned int j
    cdef double gx, gy, hc, dx, dy, dz, xij2, hi2 = rs2 * hi * hi
    for iy in range(y0, y1 + 1):
        # Skip a row of the block with no source particle.
        if _block(t, w, x0, x1, iy, iy) == 0:
            continue
        gy = _gap(y, y_lo + iy * cs, cs)
        row = <long>iy * ncx
        for ix in range(x0, x1 + 1):
            j = head[row + ix]
            if j == UINT_MAX:
                continue
            # Skip the cell if none of its particles can reach i.
            hc = hm[row + ix] if hm[row + ix] > hi else hi
            gx = _gap(x, x_lo + ix * cs, cs)
            if gx * gx + gy * gy >= rs2 * hc * hc:
                continue
            while j != UINT_MAX:
                dx = s_x[j] - x
                dy = s_y[j] - y
                dz = s_z[j] - z
                xij2 = dx * dx + dy * dy + dz * dz
                out[n] = j
                n += (xij2 < hi2) | (xij2 < rs2 * s_h[j] * s_h[j])
                j = next[j]
    return n


@cython.boundscheck(False)
@cython.wraparound(False)
cdef inline void _line_max(double* src, double* dst, long base, long stride,
                           int nd, int R, double* pad, double* pre,
                           double* suf) noexcept nogil:
    """``dst[i] = max(src[i - R .. i + R])`` (clipped to 0 .. nd - 1) along
    one line of ``nd`` values from ``base`` with ``stride``, in O(nd)
    whatever R (van Herk / Gil-Werman).  The line is copied into ``pad``
    with R zeros at either end (values are >= 0: h, or 0 for an empty
    cell), so that every window is k = 2R + 1 long; ``pad`` is split into
    blocks of k, ``pre`` is the running maximum from each block's start,
    ``suf`` the one to each block's end.  A window [a, a + 2R] either is
    one whole block or spans two, and in both cases its maximum is
    ``max(suf[a], pre[a + 2R])``.  No integer division: with a k known
    only at run time, the divisions of a per-index test cost more than
    the rest of the neighbour-search update."""
    cdef int i, b, e, k = 2 * R + 1, L = nd + 2 * R
    cdef double v
    for i in range(R):
        pad[i] = 0.0
        pad[R + nd + i] = 0.0
    for i in range(nd):
        pad[R + i] = src[base + i * stride]
    b = 0
    while b < L:
        e = b + k if b + k < L else L
        pre[b] = pad[b]
        for i in range(b + 1, e):
            pre[i] = pad[i] if pad[i] > pre[i - 1] else pre[i - 1]
        suf[e - 1] = pad[e - 1]
        for i in range(e - 2, b - 1, -1):
            suf[i] = pad[i] if pad[i] > suf[i + 1] else suf[i + 1]
        b = e
    for i in range(nd):
        v = suf[i]
        dst[base + i * stride] = v if v > pre[i + 2 * R] else pre[i + 2 * R]


#: How the cell size is chosen (module docstring).
CELL_RULES = ('cost', 'divide')
#: Bins of the h histogram of ``FineCellNNPS.cheapest_cell``.
cdef enum:
    HIST_BINS = 32
#: The query cost model (``_histogram_cost``): a cell visit costs
#: ``CELL_VISIT`` candidates' distance tests (read off the sweep of cell
#: sizes in docs/benchmarks.md, "The cell size"), and a particle has
#: ``H_OVER_DX ** dim`` source particles per (its own h)^dim of area, as
#: at the scenes' h = 1.5 dx.
cdef double CELL_VISIT = 8.0
cdef double H_OVER_DX = 1.5
#: A cell smaller than the coarsest support is taken only if modelled at
#: least this much cheaper.
cdef double CHOICE_MARGIN = 0.02
#: Candidate cells are this much larger than a bin edge's support, so that
#: an h just above a bin's upper edge (rounding) keeps its reach.
cdef double CHOICE_SLACK = 0.01


cdef inline double _power(double x, int dim) noexcept nogil:
    return x if dim == 1 else (x * x if dim == 2 else x * x * x)


@cython.cdivision(True)
cdef inline double _histogram_cost(double cell, int n, double* reach,
                                   double* count, double* dens,
                                   int dim) noexcept nogil:
    """Modelled cost of the queries of n histogram bins with cells of side
    ``cell``.  A query of a particle of smoothing length h (support rs h)
    visits (2k + 1)^dim cells, k = ceil(rs h / cell), each costing
    ``CELL_VISIT`` plus its candidates, (cell H_OVER_DX / h)^dim.  Per
    bin: ``reach`` = rs * edge, ``count`` its particles, ``dens`` = count
    (H_OVER_DX / edge)^dim."""
    cdef double total = 0.0, inv = 1.0 / cell, celld = _power(cell, dim)
    cdef double blk
    cdef int b
    for b in range(n):
        blk = _power(2.0 * ceil(reach[b] * inv) + 1.0, dim)
        total += blk * (CELL_VISIT * count[b] + celld * dens[b])
    return total


cdef class FineCellNNPS(LinkedListNNPS):
    """Linked-list search with cells sized by the finest particle and a
    per-cell maximum h (module docstring)."""

    cdef public list cell_hmaxs      # per array: max h in each cell
    cdef public list window_hmaxs    # per array: max h within reach of a cell
    cdef public list cell_counts     # per array: particles in each cell
    cdef public list count_tables    # per array, 2D: summed-area table
    cdef public DoubleArray array_hmax   # per array: max h
    cdef public int max_divisions    # most cells per side of PySPH's cell
    cdef public int divisions        # cells per side of PySPH's cell, now
    cdef public double divided_cell  # the cell size set by the last update
    cdef public str cell_rule        # 'cost' or 'divide' (module docstring)
    cdef public double fixed_cell    # > 0: cells of this size (benchmarks)
    cdef DoubleArray cur_hmax, cur_window
    cdef IntArray cur_table
    cdef double cur_src_hmax

    def __init__(self, int dim, list particles, double radius_scale=2.0,
                 int ghost_layers=1, domain=None, bint fixed_h=False,
                 bint cache=False, bint sort_gids=False,
                 int max_divisions=8, str cell_rule='cost',
                 double fixed_cell=0.0):
        if not max_divisions >= 1:
            raise ValueError('max_divisions must be >= 1, got %r'
                             % max_divisions)
        if cell_rule not in CELL_RULES:
            raise ValueError('cell_rule must be one of %s, got %r'
                             % (', '.join(CELL_RULES), cell_rule))
        self.max_divisions = max_divisions
        self.cell_rule = cell_rule
        self.fixed_cell = fixed_cell
        self.divisions = 1
        self.divided_cell = -1.0
        self.cell_hmaxs = [DoubleArray() for i in range(len(particles))]
        self.window_hmaxs = [DoubleArray() for i in range(len(particles))]
        self.cell_counts = [IntArray() for i in range(len(particles))]
        self.count_tables = [IntArray() for i in range(len(particles))]
        self.array_hmax = DoubleArray(len(particles))
        LinkedListNNPS.__init__(self, dim, particles, radius_scale,
                                ghost_layers, domain, fixed_h, cache,
                                sort_gids)

    cpdef update(self):
        # The domain manager sized its cells by h_max (and has built its
        # ghost strips with them); bin into smaller cells, sized by
        # cell_rule.  Called again without a domain update (cells already
        # chosen), it keeps them.
        manager = self.domain.manager
        cdef double coarse = manager.cell_size
        cdef double cell
        cdef int n = 1
        if coarse != self.divided_cell:
            if self.fixed_cell > 0:
                cell = self.fixed_cell
            elif self.cell_rule == 'cost':
                cell = self.cheapest_cell(coarse)
            else:
                if manager.hmin > 0:
                    n = <int>(coarse / manager.hmin)
                n = max(1, min(n, self.max_divisions))
                cell = coarse / n
            self.divisions = max(1, <int>(coarse / cell + 0.5))
            self.divided_cell = cell
            manager.set_cell_size(cell)
        LinkedListNNPS.update(self)

    @cython.boundscheck(False)
    @cython.wraparound(False)
    @cython.cdivision(True)
    cpdef double cheapest_cell(self, double coarse):
        """The cell size in [coarse / max_divisions, coarse] of least
        modelled query cost (``_histogram_cost``) over the
        particles of every array, ghosts included, from a histogram of
        their h in ``HIST_BINS`` equal bins, each bin's particles taken at
        the bin's upper edge.  The cost only jumps where some particle's
        reach in cells does and rises with the cell between jumps, so the
        candidates are ``radius_scale * edge / k`` (times 1 +
        ``CHOICE_SLACK``) for each occupied bin's upper edge and k = 1 ..
        max_divisions, and the coarsest support itself, which is kept
        unless another is ``CHOICE_MARGIN`` cheaper."""
        cdef double rs = self.radius_scale
        cdef double lo = 1e300, hi = 0.0, inv_width, edge, cell, cost
        cdef double best = coarse, best_cost
        cdef double smallest = coarse / self.max_divisions
        cdef long counts[HIST_BINS]
        cdef double edges[HIST_BINS]
        cdef double reach[HIST_BINS]     # radius_scale * edge
        cdef double weight[HIST_BINS]    # count
        cdef double dens[HIST_BINS]      # count (H_OVER_DX / edge)^dim
        cdef int n_occ = 0, b, k, o, dim = self.dim
        cdef long i, np_
        cdef double* h
        cdef NNPSParticleArrayWrapper pa
        for pa in self.pa_wrappers:
            h = pa.h.data
            np_ = pa.h.length
            for i in range(np_):
                if h[i] < lo:
                    lo = h[i]
                if h[i] > hi:
                    hi = h[i]
        if not hi > lo * (1.0 + 1e-9):
            return coarse
        inv_width = HIST_BINS / (hi - lo)
        for b in range(HIST_BINS):
            counts[b] = 0
        for pa in self.pa_wrappers:
            h = pa.h.data
            np_ = pa.h.length
            for i in range(np_):
                b = <int>((h[i] - lo) * inv_width)
                counts[b if b < HIST_BINS else HIST_BINS - 1] += 1
        for b in range(HIST_BINS):
            if counts[b] > 0:
                edge = hi if b == HIST_BINS - 1 else lo + (b + 1) / inv_width
                edges[n_occ] = edge
                reach[n_occ] = rs * edge
                weight[n_occ] = counts[b]
                dens[n_occ] = counts[b] * _power(H_OVER_DX / edge, dim)
                n_occ += 1
        # PySPH's cell (the coarsest support) unless a smaller one is
        # modelled at least CHOICE_MARGIN cheaper.
        best_cost = (1.0 - CHOICE_MARGIN) * _histogram_cost(
            coarse, n_occ, reach, weight, dens, dim)
        for o in range(n_occ):
            for k in range(1, self.max_divisions + 1):
                cell = rs * edges[o] * (1.0 + CHOICE_SLACK) / k
                if cell < smallest:
                    break
                if cell >= coarse:
                    continue
                cost = _histogram_cost(cell, n_occ, reach, weight, dens, dim)
                if cost < best_cost:
                    best_cost = cost
                    best = cell
        return best

    cpdef _refresh(self):
        LinkedListNNPS._refresh(self)
        cdef int i
        cdef long c
        cdef DoubleArray hm
        cdef IntArray cnt
        for i in range(self.narrays):
            hm = self.cell_hmaxs[i]
            hm.resize(self.n_cells)
            cnt = self.cell_counts[i]
            cnt.resize(self.n_cells)
            for c in range(self.n_cells):
                hm.data[c] = 0.0
                cnt.data[c] = 0
            (<DoubleArray>self.window_hmaxs[i]).resize(self.n_cells)
            self.array_hmax.data[i] = 0.0

    @cython.boundscheck(False)
    @cython.wraparound(False)
    cpdef _bin(self, int pa_index, UIntArray indices):
        # PySPH's linked list (head of each cell, next of each particle, in
        # the order of ``indices``, as LinkedListNNPS._bin makes it), the
        # cells' counts and largest h, in one pass.
        cdef NNPSParticleArrayWrapper pa = self.pa_wrappers[pa_index]
        cdef unsigned int* head = (<UIntArray>self.heads[pa_index]).data
        cdef unsigned int* next = (<UIntArray>self.nexts[pa_index]).data
        cdef double* x = pa.x.data
        cdef double* y = pa.y.data
        cdef double* z = pa.z.data
        cdef double* h = pa.h.data
        cdef double* xmin = self.xmin.data
        cdef double* hm = (<DoubleArray>self.cell_hmaxs[pa_index]).data
        cdef int* cnt = (<IntArray>self.cell_counts[pa_index]).data
        cdef double cs = self.cell_size
        cdef double hmax = self.array_hmax.data[pa_index]
        cdef int cx, cy, cz
        cdef long c
        cdef size_t k, i
        for k in range(indices.length):
            i = indices.data[k]
            find_cell_id_raw(x[i] - xmin[0], y[i] - xmin[1], z[i] - xmin[2],
                             cs, &cx, &cy, &cz)
            c = get_valid_cell_index(cx, cy, cz, self.ncells_per_dim.data,
                                     self.dim, self.n_cells)
            if c > -1:
                next[i] = head[c]
                head[c] = i
                cnt[c] += 1
                if h[i] > hm[c]:
                    hm[c] = h[i]
            if h[i] > hmax:
                hmax = h[i]
        self.array_hmax.data[pa_index] = hmax
        self._window_max(pa_index)
        self._count_table(pa_index)

    @cython.boundscheck(False)
    @cython.wraparound(False)
    cdef _count_table(self, int pa_index):
        """In 2D (and 1D), ``T[(iy + 1) * (ncx + 1) + ix + 1]``: the number
        of this array's particles in the cells (0..ix, 0..iy), so that any
        block of cells is counted with four lookups (in
        ``find_nearest_neighbors``).  Left empty in 3D, where the search
        does not use it."""
        cdef IntArray table = self.count_tables[pa_index]
        if self.dim > 2:
            table.resize(0)
            return
        cdef int* cnt = (<IntArray>self.cell_counts[pa_index]).data
        cdef int ncx = self.ncells_per_dim.data[0]
        cdef int ncy = self.ncells_per_dim.data[1] if self.dim > 1 else 1
        cdef int w = ncx + 1
        cdef int ix, iy, row
        table.resize(w * (ncy + 1))
        cdef int* t = table.data
        for ix in range(w):
            t[ix] = 0
        for iy in range(ncy):
            row = 0
            t[(iy + 1) * w] = 0
            for ix in range(ncx):
                row += cnt[iy * ncx + ix]
                t[(iy + 1) * w + ix + 1] = t[iy * w + ix + 1] + row

    @cython.boundscheck(False)
    @cython.wraparound(False)
    @cython.cdivision(True)
    cdef _window_max(self, int pa_index):
        """``window[c]``: the largest h of this array's particles in the
        cells within ``R = ceil(radius_scale * h_max / cell)`` of cell c (a
        separable running maximum, one pass per direction, each line of
        cells in O(its length) whatever R: see ``_line_max``).  Any
        particle j of this array that is a neighbour of a particle i in
        cell c lies in that window, so ``radius_scale * max(h_i,
        window[c])`` bounds the search around i."""
        cdef double* hm = (<DoubleArray>self.cell_hmaxs[pa_index]).data
        cdef DoubleArray win_arr = self.window_hmaxs[pa_index]
        cdef double* win = win_arr.data
        cdef int* ncd = self.ncells_per_dim.data
        cdef int R = <int>ceil(self.radius_scale *
                               self.array_hmax.data[pa_index] / self.cell_size)
        cdef long n = self.n_cells
        cdef int longest = 1
        cdef int d, nd
        for d in range(self.dim):
            if ncd[d] > longest:
                longest = ncd[d]
        cdef DoubleArray tmp_arr = DoubleArray(n)
        cdef DoubleArray pad_arr = DoubleArray(longest + 2 * R)
        cdef DoubleArray pre_arr = DoubleArray(longest + 2 * R)
        cdef DoubleArray suf_arr = DoubleArray(longest + 2 * R)
        cdef double* tmp = tmp_arr.data
        cdef long c, stride, outer, inner
        for c in range(n):
            win[c] = hm[c]
        for d in range(self.dim):
            nd = ncd[d]
            if nd <= 1:
                continue
            stride = 1 if d == 0 else (ncd[0] if d == 1 else ncd[0] * ncd[1])
            for c in range(n):
                tmp[c] = win[c]
            for outer in range(n // (stride * nd)):
                for inner in range(stride):
                    _line_max(tmp, win, outer * stride * nd + inner, stride,
                              nd, R, pad_arr.data, pre_arr.data,
                              suf_arr.data)

    cpdef set_context(self, int src_index, int dst_index):
        LinkedListNNPS.set_context(self, src_index, dst_index)
        self.cur_hmax = self.cell_hmaxs[src_index]
        self.cur_window = self.window_hmaxs[src_index]
        self.cur_table = self.count_tables[src_index]
        self.cur_src_hmax = self.array_hmax.data[src_index]

    @cython.boundscheck(False)
    @cython.wraparound(False)
    @cython.cdivision(True)
    cdef void find_nearest_neighbors(self, size_t d_idx,
                                     UIntArray nbrs) noexcept nogil:
        cdef double* s_x = self.src.x.data
        cdef double* s_y = self.src.y.data
        cdef double* s_z = self.src.z.data
        cdef double* s_h = self.src.h.data
        cdef unsigned int* s_gid = self.src.gid.data
        cdef unsigned int* head = self.head.data
        cdef unsigned int* next = self.next.data
        cdef double* hm = self.cur_hmax.data
        cdef double* xmin = self.xmin.data
        cdef int* ncd = self.ncells_per_dim.data
        cdef int dim = self.dim
        cdef int n_cells = self.n_cells
        cdef double rs = self.radius_scale
        cdef double cs = self.cell_size

        cdef double x = self.dst.x.data[d_idx]
        cdef double y = self.dst.y.data[d_idx]
        cdef double z = self.dst.z.data[d_idx]
        cdef double hi = self.dst.h.data[d_idx]
        cdef double hi2 = rs * rs * hi * hi
        cdef double hj2, xij2, gx, gy, gz, hc, reach_h
        cdef int cx, cy, cz, ix, iy, iz, reach, ry, rz, x0, x1, y0, y1, w
        cdef int z0, z1
        cdef long row
        cdef int* t = NULL
        cdef bint use_table
        cdef long cell, orig_length = nbrs.length
        cdef long total = 0, new_length
        cdef unsigned int j

        find_cell_id_raw(x - xmin[0], y - xmin[1], z - xmin[2], cs,
                         &cx, &cy, &cz)
        # The largest h among the source particles that can reach i.
        cell = get_valid_cell_index(cx, cy, cz, ncd, dim, n_cells)
        reach_h = self.cur_window.data[cell] if cell > -1 else \
            self.cur_src_hmax
        if hi > reach_h:
            reach_h = hi
        reach = <int>ceil(rs * reach_h / cs)
        ry = reach if dim > 1 else 0
        rz = reach if dim > 2 else 0
        # The block of cells searched, clipped to the grid; in 2D, with the
        # summed-area table, return if it holds no source particle.
        x0 = cx - reach if cx - reach > 0 else 0
        x1 = cx + reach if cx + reach < ncd[0] - 1 else ncd[0] - 1
        y0 = cy - ry if cy - ry > 0 else 0
        y1 = cy + ry if cy + ry < ncd[1] - 1 else ncd[1] - 1
        if x0 > x1 or y0 > y1:
            return
        use_table = dim < 3
        if use_table:
            t = self.cur_table.data
            w = ncd[0] + 1
            total = _block(t, w, x0, x1, y0, y1)
            if total == 0:
                return
        if dim == 2:
            # Room for every particle of the block, so that the scan
            # writes without checks.
            if orig_length + total > nbrs.alloc:
                nbrs.c_reserve(max(orig_length + total, 2 * nbrs.alloc))
            new_length = _scan_2d(
                x, y, z, hi, rs * rs, s_x, s_y, s_z, s_h, head, next, hm, cs,
                xmin[0], xmin[1], x0, x1, y0, y1, ncd[0], t, w, nbrs.data,
                orig_length)
            nbrs.c_resize(new_length)   # sets the numpy view's length too
            if self.sort_gids:
                self._sort_neighbors(&nbrs.data[orig_length],
                                     nbrs.length - orig_length, s_gid)
            return
        z0 = cz - rz if cz - rz > 0 else 0
        z1 = cz + rz if cz + rz < ncd[2] - 1 else ncd[2] - 1
        # Rows of cells along x, so that consecutive cells are adjacent in
        # memory (the flattened index is ix + ncx (iy + ncy iz)).
        for iz in range(z0, z1 + 1):
            gz = _gap(z, xmin[2] + iz * cs, cs) if dim > 2 else 0.0
            for iy in range(y0, y1 + 1):
                # Skip an empty row of the block.
                if use_table and _block(t, w, x0, x1, iy, iy) == 0:
                    continue
                gy = _gap(y, xmin[1] + iy * cs, cs) if dim > 1 else 0.0
                row = ncd[0] * (iy + ncd[1] * iz)
                for ix in range(x0, x1 + 1):
                    cell = row + ix
                    # Skip the cell if none of its particles can reach i.
                    hc = hm[cell] if hm[cell] > hi else hi
                    gx = _gap(x, xmin[0] + ix * cs, cs)
                    if norm2(gx, gy, gz) >= rs * rs * hc * hc:
                        continue
                    j = head[cell]
                    while j != UINT_MAX:
                        hj2 = rs * rs * s_h[j] * s_h[j]
                        xij2 = norm2(s_x[j] - x, s_y[j] - y, s_z[j] - z)
                        if xij2 < hi2 or xij2 < hj2:
                            nbrs.c_append(j)
                        j = next[j]
        if self.sort_gids:
            self._sort_neighbors(&nbrs.data[orig_length],
                                 nbrs.length - orig_length, s_gid)

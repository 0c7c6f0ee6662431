"""The network-independent runtime of every generated kernel module (numba, no allocation).

Table lookups (:func:`table_value`), input summation and the right-hand side of one batch member
(:func:`evaluate`), views of the packed buffers (:func:`unpack_net`, :func:`unpack_work`; the
contract is :mod:`neurodsl.compile.abi`), and the entry points the compiler and the closed loop
call: :func:`advance`, :func:`run`, :func:`couple_step`, :func:`rhs_member`,
:func:`outputs_member`.  The integrators are in ``steps.py``.  Call the kernels from Python or
from numba code compiled with ``_nrt=False`` like them (as ``neurodsl.couple.lockstep`` does): the
views made here carry no reference count, and an NRT-enabled caller corrupted memory in a test.

This file is a template, read as text by :func:`neurodsl.compile.kernels.generic_source`:
everything below the ``kernel source`` line is emitted into every generated module, with
``steps.py`` in place of the ``steps.py is emitted here`` line and the ``SLOT.<name>`` meta slots
written as integer literals.  What sits above that line only makes the file importable and
lint-able.  The network's own functions (``outputs``, ``derivs``, ``transforms``: LLVM code generated per
network by :mod:`neurodsl.compile.codegen`) are called through their addresses, ``fn`` (the last
element of ``net``, a view of ``meta``), by the intrinsics of :mod:`neurodsl.compile.kernels.calls`;
nothing here depends on the network, so the emitted module is compiled once for all of them.
``step_member`` is defined in the emitted module by ``steps.py``.
"""

# ruff: noqa: F821, RUF059
# F821: step_member is steps.py's, which imports this file (an import here would be a cycle).
# RUF059: rhs_member unpacks the whole work tuple, as the emitted (cached) text always has.

from numba import njit

from ..abi import SLOT
from .calls import call_derivs, call_outputs, call_transforms, plain_bool


# ---- kernel source: everything below is emitted into every generated kernel module ----


@njit(cache=True, error_model='numpy', _nrt=False)
def table_value(tab_t, tab_v, tab_n, tab_hold, b, j, t):
    n = tab_n[j]
    if n == 1 or t <= tab_t[j, 0]:
        return tab_v[b, j, 0]
    if t >= tab_t[j, n - 1]:
        return tab_v[b, j, n - 1]
    lo = 0
    hi = n - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if tab_t[j, mid] <= t:
            lo = mid
        else:
            hi = mid
    if tab_hold[j]:
        return tab_v[b, j, lo]
    t0 = tab_t[j, lo]
    t1 = tab_t[j, hi]
    return tab_v[b, j, lo] + (tab_v[b, j, hi] - tab_v[b, j, lo]) * (t - t0) / (t1 - t0)


@njit(cache=True, error_model='numpy', _nrt=False)
def evaluate(t, yb, b, net, ext, out, G, dydt, lin, u, fbv, dv, want_lin, fresh_fb, out_ready):
    """dy/dt of member b at (t, yb) into dydt (and lin if want_lin); fresh_fb: read the feedback
    inputs and run the transforms (else reuse fbv); out_ready: out already holds yb's outputs."""
    (P, W, syn_src, syn_tgt, syn_ch, tab_t, tab_v, tab_n, tab_hold, drv_tab, dg_drv, dg_tgt,
     dg_ch, DG, u_tab, u_ext, FP, fbt_path, fbt_tgt, fbt_ch, FW, fn) = net
    Pb = P[b]
    if not out_ready:  # out_ready: the caller has just computed the outputs of this very state
        call_outputs(fn, t, yb, Pb, out)
    G[:, :] = 0.0
    for s in range(syn_src.shape[0]):
        G[syn_ch[s], syn_tgt[s]] += W[b, s] * out[syn_src[s]]
    for j in range(drv_tab.shape[0]):
        dv[j] = table_value(tab_t, tab_v, tab_n, tab_hold, b, drv_tab[j], t)
    for e in range(dg_drv.shape[0]):
        G[dg_ch[e], dg_tgt[e]] += DG[b, e] * dv[dg_drv[e]]
    if u.shape[0] > 0:
        if fresh_fb:
            for j in range(u.shape[0]):
                if u_ext[j] >= 0:
                    u[j] = ext[b, u_ext[j]]
                else:
                    u[j] = table_value(tab_t, tab_v, tab_n, tab_hold, b, u_tab[j], t)
            call_transforms(fn, t, u, FP[b], fbv)
        for e in range(fbt_path.shape[0]):
            G[fbt_ch[e], fbt_tgt[e]] += FW[b, e] * fbv[fbt_path[e]]
    call_derivs(fn, t, yb, Pb, G, dydt, lin, want_lin)


# ---- steps.py is emitted here: _phi and step_member, the integrators ----


@njit(cache=True, error_model='numpy', _nrt=False)
def unpack_net(FB, IB, meta, tab_t, tab_v):
    """The network's arrays as views of the packed buffers (see neurodsl.compile.network: _pack).

    FB holds the float sections one after the other, each a C-contiguous (batch, n) block, so the
    views below are C-contiguous 2-D arrays (faster indexing than strided column slices)."""
    B = meta[SLOT.BATCH_AT]
    P = FB[meta[SLOT.P_LO]:meta[SLOT.P_HI]].reshape((B, (meta[SLOT.P_HI] - meta[SLOT.P_LO]) // B))
    W = FB[meta[SLOT.W_LO]:meta[SLOT.W_HI]].reshape((B, (meta[SLOT.W_HI] - meta[SLOT.W_LO]) // B))
    DG = FB[meta[SLOT.DG_LO]:meta[SLOT.DG_HI]].reshape((B, (meta[SLOT.DG_HI] - meta[SLOT.DG_LO]) // B))
    FP = FB[meta[SLOT.FP_LO]:meta[SLOT.FP_HI]].reshape((B, (meta[SLOT.FP_HI] - meta[SLOT.FP_LO]) // B))
    FW = FB[meta[SLOT.FW_LO]:meta[SLOT.FW_HI]].reshape((B, (meta[SLOT.FW_HI] - meta[SLOT.FW_LO]) // B))
    syn_src = IB[meta[SLOT.SYN_SRC_LO]:meta[SLOT.SYN_SRC_HI]]
    syn_tgt = IB[meta[SLOT.SYN_TGT_LO]:meta[SLOT.SYN_TGT_HI]]
    syn_ch = IB[meta[SLOT.SYN_CH_LO]:meta[SLOT.SYN_CH_HI]]
    tab_n = IB[meta[SLOT.TAB_N_LO]:meta[SLOT.TAB_N_HI]]
    tab_hold = IB[meta[SLOT.TAB_HOLD_LO]:meta[SLOT.TAB_HOLD_HI]]
    drv_tab = IB[meta[SLOT.DRV_TAB_LO]:meta[SLOT.DRV_TAB_HI]]
    dg_drv = IB[meta[SLOT.DG_DRV_LO]:meta[SLOT.DG_DRV_HI]]
    dg_tgt = IB[meta[SLOT.DG_TGT_LO]:meta[SLOT.DG_TGT_HI]]
    dg_ch = IB[meta[SLOT.DG_CH_LO]:meta[SLOT.DG_CH_HI]]
    u_tab = IB[meta[SLOT.U_TAB_LO]:meta[SLOT.U_TAB_HI]]
    u_ext = IB[meta[SLOT.U_EXT_LO]:meta[SLOT.U_EXT_HI]]
    fbt_path = IB[meta[SLOT.FBT_PATH_LO]:meta[SLOT.FBT_PATH_HI]]
    fbt_tgt = IB[meta[SLOT.FBT_TGT_LO]:meta[SLOT.FBT_TGT_HI]]
    fbt_ch = IB[meta[SLOT.FBT_CH_LO]:meta[SLOT.FBT_CH_HI]]
    fn = meta[SLOT.FN_LO:SLOT.FN_HI]
    return (P, W, syn_src, syn_tgt, syn_ch, tab_t, tab_v, tab_n, tab_hold, drv_tab, dg_drv, dg_tgt,
            dg_ch, DG, u_tab, u_ext, FP, fbt_path, fbt_tgt, fbt_ch, FW, fn)


@njit(cache=True, error_model='numpy', _nrt=False)
def unpack_work(WK, meta):
    """Scratch arrays as views of one buffer: sizes N, K, S, nu, nf, nd in meta[SLOT.SIZES_AT:SLOT.BATCH_AT] (meta[SLOT.BATCH_AT]: batch)."""
    WORK_VIEWS  # the views of abi.WORK_SECTIONS, written here by the generator (abi.work_views)


@njit(cache=True, error_model='numpy', _nrt=False)
def _advance(Y, t, h, nsub, method, net, ext, work, status):
    bad = False
    for b in range(Y.shape[0]):
        status[b] = step_member(Y[b], t, h, nsub, method, b, net, ext, work, plain_bool(False))
        if status[b] >= 0:
            bad = True
    return bad


@njit(cache=True, error_model='numpy', _nrt=False)
def advance(Y, t, h, nsub, method, FB, IB, meta, tab_t, tab_v, ext, WK, status):
    """One macro step (nsub substeps of h) for every batch member; status[b] = bad index or -1."""
    return _advance(Y, t, h, nsub, method, unpack_net(FB, IB, meta, tab_t, tab_v), ext, unpack_work(WK, meta),
                    status)


@njit(cache=True, error_model='numpy', _nrt=False)
def run(Y, t0, h, nsub, method, nsteps, rec_every, rec_state, rec_out, buf_state, buf_out,
        FB, IB, meta, tab_t, tab_v, ext, WK, status, fail_step):
    """Integrate nsteps macro steps; record every rec_every steps (the initial state included)."""
    net = unpack_net(FB, IB, meta, tab_t, tab_v)
    work = unpack_work(WK, meta)
    out = work[0]
    for b in range(Y.shape[0]):
        yb = Y[b]
        t = t0
        r = 0
        fail_step[b] = -1
        status[b] = -1
        for n in range(nsteps + 1):
            out_fresh = False
            if n % rec_every == 0 and r < buf_state.shape[1]:
                if rec_out.shape[0] > 0:
                    call_outputs(net[21], t, yb, net[0][b], out)
                    out_fresh = True
                    for j in range(rec_out.shape[0]):
                        buf_out[b, r, j] = out[rec_out[j]]
                for j in range(rec_state.shape[0]):
                    buf_state[b, r, j] = yb[rec_state[j]]
                r += 1
            if n == nsteps:
                break
            s = step_member(yb, t, h, nsub, method, b, net, ext, work, out_fresh)
            t = t0 + (n + 1) * h * nsub
            if s >= 0:
                status[b] = s
                fail_step[b] = n + 1
                break


@njit(cache=True, error_model='numpy', _nrt=False)
def couple_step(Y, t, h, nsub, method, FB, IB, meta, tab_t, tab_v, ext, WK, status, sens, cidx, scale, u):
    """Closed-loop network step: sensors -> ext, advance, motoneuron outputs -> u (one call).

    cidx: the sensor indices (len(scale) of them) followed by one neuron index per muscle (-1: none).
    """
    net = unpack_net(FB, IB, meta, tab_t, tab_v)
    work = unpack_work(WK, meta)
    ns = scale.shape[0]
    for j in range(ns):
        ext[0, j] = sens[cidx[j]] * scale[j]
    bad = _advance(Y, t, h, nsub, method, net, ext, work, status)
    out = work[0]
    call_outputs(net[21], t + h * nsub, Y[0], net[0][0], out)
    for i in range(u.shape[0]):
        k = cidx[ns + i]
        if k >= 0:
            u[i] = out[k]
    return bad


@njit(cache=True, error_model='numpy', _nrt=False)
def rhs_member(t, yb, b, FB, IB, meta, tab_t, tab_v, ext, WK, dydt):
    net = unpack_net(FB, IB, meta, tab_t, tab_v)
    out, G, _d, lin, u, fbv, dv, k1, k2, k3, k4, ys = unpack_work(WK, meta)
    yes, no = plain_bool(True), plain_bool(False)  # one compiled evaluate (kernels/calls.py)
    evaluate(t, yb, b, net, ext, out, G, dydt, lin, u, fbv, dv, yes, yes, no)


@njit(cache=True, error_model='numpy', _nrt=False)
def outputs_member(t, yb, b, FB, IB, meta, out):
    n = (meta[SLOT.P_HI] - meta[SLOT.P_LO]) // meta[SLOT.BATCH_AT]
    call_outputs(meta[SLOT.FN_LO:SLOT.FN_HI], t, yb, FB[meta[SLOT.P_LO] + b * n:meta[SLOT.P_LO] + (b + 1) * n], out)

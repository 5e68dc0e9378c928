"""Numba kernels of the explicit state-space exploration (private to reachability.py).

States are rows of ``W`` uint64 words; place ``p`` occupies bits ``shift[p]`` to
``shift[p] + bits[p] - 1`` of word ``word[p]`` (a field never straddles two words). Because
every field stays in range, firing transition ``t`` adds the same packed constant
``delta[t]`` to the row (two's-complement wrap-around does the subtraction), so a successor
costs ``W`` additions. Duplicates are removed with an open-addressing hash table (linear
probing, power-of-two size, load kept under one half) whose slots hold the state number
*and* its packed row, ``[id + 1, word 0, ..., word W-1]``: a lookup touches one cache line
instead of two (the slot, then the row in the state array).

The BFS is resumable: :func:`bfs_chunk` expands states ``head, head + 1, ...`` in discovery
order (a FIFO queue for free) and returns to Python when the frontier is empty, a chunk is
done (progress and time budget are checked there), a buffer is full (Python grows it and calls
again) or the state budget is reached.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = [
    "STATUS_BUFFER_FULL",
    "STATUS_CHUNK_DONE",
    "STATUS_DONE",
    "STATUS_MAX_STATES",
    "STATUS_OVERFLOW",
    "bfs_chunk",
    "field_widths",
    "firing_tables",
    "invariant_bounds",
    "layout_fields",
    "rebuild_table",
    "token_stats",
    "unpack_rows",
]

STATUS_DONE = 0
STATUS_CHUNK_DONE = 1
STATUS_BUFFER_FULL = 2
STATUS_MAX_STATES = 3
STATUS_OVERFLOW = 4

_MUL1 = np.uint64(0xBF58476D1CE4E5B9)
_MUL2 = np.uint64(0x94D049BB133111EB)
_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_S30 = np.uint64(30)
_S27 = np.uint64(27)
_S31 = np.uint64(31)
_DEBRUIJN_INT = 0x03F79D71B4CB0A89
_DEBRUIJN = np.uint64(_DEBRUIJN_INT)
_S58 = np.uint64(58)


def _debruijn_index() -> np.ndarray:
    """Bit position of ``1 << i`` from ``((1 << i) * DEBRUIJN mod 2**64) >> 58``."""
    out = np.zeros(64, dtype=np.int64)
    for i in range(64):
        out[(((1 << i) * _DEBRUIJN_INT) % (1 << 64)) >> 58] = i
    out.setflags(write=False)
    return out


#: Read-only lookup table (numba freezes it into the compiled code).
_DEBRUIJN_INDEX = _debruijn_index()


@njit(cache=True, inline="always")
def _mix(x: np.uint64) -> np.uint64:  # pragma: no cover - compiled
    x = (x ^ (x >> _S30)) * _MUL1
    x = (x ^ (x >> _S27)) * _MUL2
    return x ^ (x >> _S31)


@njit(cache=True, inline="always")
def _hash_row(row: np.ndarray) -> np.uint64:  # pragma: no cover - compiled
    h = _GOLDEN
    for w in range(row.shape[0]):
        h = _mix(h ^ row[w]) + _GOLDEN
    return h


@njit(cache=True)
def rebuild_table(keys: np.ndarray, n_states: int, table: np.ndarray) -> None:  # pragma: no cover
    """Insert states ``0 .. n_states - 1`` of ``keys`` into an empty ``table``.

    ``table`` is ``(size, W + 1)`` uint64; column 0 is ``id + 1`` (0 = free slot), the other
    columns the packed row.
    """
    mask = np.uint64(table.shape[0] - 1)
    W = keys.shape[1]
    for s in range(n_states):
        idx = _hash_row(keys[s]) & mask
        while table[idx, 0] != 0:
            idx = (idx + np.uint64(1)) & mask
        table[idx, 0] = np.uint64(s + 1)
        for w in range(W):
            table[idx, w + 1] = keys[s, w]


@njit(cache=True)
def invariant_bounds(
    weights: np.ndarray, initial: np.ndarray, bounds: np.ndarray
) -> None:  # pragma: no cover - compiled
    """Lower ``bounds[p]`` to ``floor((y . M0) / y_p)`` for each invariant ``y`` covering ``p``.

    ``weights`` is ``(k, P)`` (one semi-positive P-invariant a row), ``initial`` the ``(P,)``
    initial marking; ``bounds`` is updated in place.
    """
    for r in range(weights.shape[0]):
        constant = np.int64(0)
        for p in range(weights.shape[1]):
            constant += weights[r, p] * initial[p]
        for p in range(weights.shape[1]):
            y = weights[r, p]
            if y > 0 and constant // y < bounds[p]:
                bounds[p] = constant // y


@njit(cache=True)
def field_widths(
    bounds: np.ndarray, initial: np.ndarray, unbounded: int, growth_bits: int
) -> np.ndarray:  # pragma: no cover - compiled
    """Bits per place: enough for its bound, or a growth width where it has none.

    A place whose bound is ``unbounded`` gets ``growth_bits``, or what its initial tokens
    need if that is more.
    """
    out = np.empty(bounds.shape[0], dtype=np.int64)
    for p in range(bounds.shape[0]):
        unknown = bounds[p] == unbounded
        value = initial[p] if unknown else bounds[p]
        width = 0
        while value > 0:
            value >>= 1
            width += 1
        out[p] = max(growth_bits if unknown else 1, width)
    return out


@njit(cache=True)
def layout_fields(bits: np.ndarray) -> tuple[np.ndarray, np.ndarray, int]:  # pragma: no cover
    """Word and bit offset of each field, in place order, a new word when one does not fit.

    Returns:
        ``(word, shift, n_words)``.
    """
    word = np.zeros(bits.shape[0], dtype=np.int64)
    shift = np.zeros(bits.shape[0], dtype=np.int64)
    w = 0
    used = 0
    for p in range(bits.shape[0]):
        if used + bits[p] > 64:
            w += 1
            used = 0
        word[p] = w
        shift[p] = used
        used += bits[p]
    return word, shift, w + 1


@njit(cache=True)
def firing_tables(
    need: np.ndarray,
    inhibit: np.ndarray,
    capacity: np.ndarray,
    change: np.ndarray,
    initial: np.ndarray,
    word: np.ndarray,
    shift: np.ndarray,
    bits: np.ndarray,
    n_words: int,
    unbounded: int,
) -> tuple[np.ndarray, ...]:  # pragma: no cover - compiled
    """Every per-transition table :func:`bfs_chunk` reads, built in one pass over the arcs.

    ``need``, ``inhibit`` and ``change`` are the ``(T, P)`` arrays of the compiled net,
    ``capacity`` and ``initial`` its ``(P,)`` arrays (``unbounded`` marks no capacity),
    ``word``, ``shift`` and ``bits`` the packed layout.

    Returns:
        ``(ushift, fmask, req_mask, zero_mask, always, trig_mask, trig_ptr, trig_tr,
        need_ptr, need_place, need_val, inh_ptr, inh_place, inh_val, lim_ptr, lim_place,
        lim_val, ovf_ptr, ovf_place, ovf_val, delta, initial_row)`` in the order and meaning
        of :func:`bfs_chunk`'s parameters; ``initial_row`` is the packed initial marking.
    """
    n_tr, n_pl = need.shape
    one = np.uint64(1)
    ushift = np.empty(n_pl, dtype=np.uint64)
    fmask = np.empty(n_pl, dtype=np.uint64)
    field_max = np.empty(n_pl, dtype=np.int64)
    for p in range(n_pl):
        ushift[p] = np.uint64(shift[p])
        fmask[p] = (one << np.uint64(bits[p])) - one
        field_max[p] = np.int64(fmask[p])
    req_mask = np.zeros((n_tr, n_words), dtype=np.uint64)
    zero_mask = np.zeros((n_tr, n_words), dtype=np.uint64)
    delta = np.zeros((n_tr, n_words), dtype=np.uint64)
    trig_place = np.full(n_tr, -1, dtype=np.int64)
    need_ptr = np.zeros(n_tr + 1, dtype=np.int64)
    inh_ptr = np.zeros(n_tr + 1, dtype=np.int64)
    lim_ptr = np.zeros(n_tr + 1, dtype=np.int64)
    ovf_ptr = np.zeros(n_tr + 1, dtype=np.int64)
    # Pass 1: the word masks, the deltas, the trigger place and the length of each arc list.
    for t in range(n_tr):
        for p in range(n_pl):
            w = word[p]
            n = need[t, p]
            if n == 1 and bits[p] == 1:
                req_mask[t, w] |= one << ushift[p]
                if trig_place[t] < 0:
                    trig_place[t] = p
            elif n > 0:
                need_ptr[t + 1] += 1
            if inhibit[t, p] == 1:
                zero_mask[t, w] |= fmask[p] << ushift[p]
            elif inhibit[t, p] > 0:
                inh_ptr[t + 1] += 1
            c = change[t, p]
            if c != 0:
                # Two's-complement wrap-around makes a negative change a subtraction.
                delta[t, w] += np.uint64(c) << ushift[p]
            if c > 0:
                ovf_ptr[t + 1] += 1
                if capacity[p] != unbounded:
                    lim_ptr[t + 1] += 1
    for t in range(n_tr):
        need_ptr[t + 1] += need_ptr[t]
        inh_ptr[t + 1] += inh_ptr[t]
        lim_ptr[t + 1] += lim_ptr[t]
        ovf_ptr[t + 1] += ovf_ptr[t]
    need_place = np.empty(need_ptr[n_tr], dtype=np.int64)
    need_val = np.empty(need_ptr[n_tr], dtype=np.int64)
    inh_place = np.empty(inh_ptr[n_tr], dtype=np.int64)
    inh_val = np.empty(inh_ptr[n_tr], dtype=np.int64)
    lim_place = np.empty(lim_ptr[n_tr], dtype=np.int64)
    lim_val = np.empty(lim_ptr[n_tr], dtype=np.int64)
    ovf_place = np.empty(ovf_ptr[n_tr], dtype=np.int64)
    ovf_val = np.empty(ovf_ptr[n_tr], dtype=np.int64)
    # Pass 2: the arc lists, in place order within each transition.
    for t in range(n_tr):
        kn, ki, kl, ko = need_ptr[t], inh_ptr[t], lim_ptr[t], ovf_ptr[t]
        for p in range(n_pl):
            n = need[t, p]
            if n > 0 and not (n == 1 and bits[p] == 1):
                need_place[kn] = p
                need_val[kn] = n
                kn += 1
            h = inhibit[t, p]
            if h > 1:
                inh_place[ki] = p
                inh_val[ki] = h
                ki += 1
            c = change[t, p]
            if c > 0:
                ovf_place[ko] = p
                ovf_val[ko] = field_max[p] - c
                ko += 1
                if capacity[p] != unbounded:
                    lim_place[kl] = p
                    lim_val[kl] = capacity[p] - c
                    kl += 1
    # Candidate index: transitions by the bit of their trigger place, stable in their order.
    n_bits = n_words * 64
    trig_mask = np.zeros(n_words, dtype=np.uint64)
    trig_ptr = np.zeros(n_bits + 1, dtype=np.int64)
    n_always = 0
    for t in range(n_tr):
        p = trig_place[t]
        if p < 0:
            n_always += 1
        else:
            trig_ptr[64 * word[p] + shift[p] + 1] += 1
            trig_mask[word[p]] |= one << ushift[p]
    for g in range(n_bits):
        trig_ptr[g + 1] += trig_ptr[g]
    always = np.empty(n_always, dtype=np.int64)
    trig_tr = np.empty(n_tr - n_always, dtype=np.int64)
    fill = trig_ptr[:n_bits].copy()
    k = 0
    for t in range(n_tr):
        p = trig_place[t]
        if p < 0:
            always[k] = t
            k += 1
        else:
            g = 64 * word[p] + shift[p]
            trig_tr[fill[g]] = t
            fill[g] += 1
    initial_row = np.zeros(n_words, dtype=np.uint64)
    for p in range(n_pl):
        initial_row[word[p]] |= np.uint64(initial[p]) << ushift[p]
    return (
        ushift,
        fmask,
        req_mask,
        zero_mask,
        always,
        trig_mask,
        trig_ptr,
        trig_tr,
        need_ptr,
        need_place,
        need_val,
        inh_ptr,
        inh_place,
        inh_val,
        lim_ptr,
        lim_place,
        lim_val,
        ovf_ptr,
        ovf_place,
        ovf_val,
        delta,
        initial_row,
    )


@njit(cache=True)
def bfs_chunk(
    keys: np.ndarray,
    table: np.ndarray,
    parent_edge: np.ndarray,
    edge_src: np.ndarray,
    edge_dst: np.ndarray,
    edge_tr: np.ndarray,
    counters: np.ndarray,
    word: np.ndarray,
    shift: np.ndarray,
    fmask: np.ndarray,
    req_mask: np.ndarray,
    zero_mask: np.ndarray,
    always: np.ndarray,
    trig_mask: np.ndarray,
    trig_ptr: np.ndarray,
    trig_tr: np.ndarray,
    need_ptr: np.ndarray,
    need_place: np.ndarray,
    need_val: np.ndarray,
    inh_ptr: np.ndarray,
    inh_place: np.ndarray,
    inh_val: np.ndarray,
    lim_ptr: np.ndarray,
    lim_place: np.ndarray,
    lim_val: np.ndarray,
    ovf_ptr: np.ndarray,
    ovf_place: np.ndarray,
    ovf_val: np.ndarray,
    delta: np.ndarray,
    max_states: int,
    head_limit: int,
) -> int:  # pragma: no cover - compiled
    """Expand states from ``counters[1]`` on; see the module docstring.

    ``counters`` is ``[n_states, head, n_edges, overflow_place]`` and is updated in place.
    ``req_mask[t]`` holds the bits that must be set (one-bit fields of places ``t`` needs one
    token in) and ``zero_mask[t]`` the fields that must be zero (inhibitor arcs of weight 1):
    two word tests per word decide most transitions. ``need_*`` and ``inh_*`` list the other
    arcs, ``(place, tokens)``. Only *candidate* transitions are tested: those in ``always``
    and those whose trigger bit (a one-bit place they need a token in, bits of
    ``trig_mask``) is set; bit ``b`` of word ``w`` triggers
    ``trig_tr[trig_ptr[64 * w + b] : trig_ptr[64 * w + b + 1]]``.
    ``lim_*`` lists, per transition, ``(place, limit)``: enabled only while ``M[p] <= limit``
    (capacities). ``ovf_*`` lists ``(place, limit)`` for the field widths: an enabled
    transition with ``M[p] > limit`` would overflow the field of ``p``; the kernel then stops
    with ``STATUS_OVERFLOW`` and ``counters[3] = p`` (the caller widens the field).

    Returns:
        A ``STATUS_*`` code.
    """
    n_states = counters[0]
    head = counters[1]
    n_edges = counters[2]
    n_tr = need_ptr.shape[0] - 1
    W = keys.shape[1]
    tmask = np.uint64(table.shape[0] - 1)
    succ = np.zeros(W, dtype=np.uint64)
    cand = np.zeros(n_tr, dtype=np.int64)
    status = STATUS_DONE
    while head < n_states:
        if head >= head_limit:
            status = STATUS_CHUNK_DONE
            break
        if (
            n_states + n_tr > keys.shape[0]
            or n_edges + n_tr > edge_src.shape[0]
            or 2 * (n_states + n_tr) > table.shape[0]
        ):
            status = STATUS_BUFFER_FULL
            break
        row = keys[head]
        stop = False
        n_cand = 0
        for k in range(always.shape[0]):
            cand[n_cand] = always[k]
            n_cand += 1
        for w in range(W):
            x = row[w] & trig_mask[w]
            while x != 0:
                low = x & (~x + np.uint64(1))
                x ^= low
                g = 64 * w + _DEBRUIJN_INDEX[(low * _DEBRUIJN) >> _S58]
                for k in range(trig_ptr[g], trig_ptr[g + 1]):
                    cand[n_cand] = trig_tr[k]
                    n_cand += 1
        for ci in range(n_cand):
            t = cand[ci]
            ok = True
            for w in range(W):
                if (row[w] & req_mask[t, w]) != req_mask[t, w] or (row[w] & zero_mask[t, w]):
                    ok = False
                    break
            if not ok:
                continue
            for k in range(need_ptr[t], need_ptr[t + 1]):
                p = need_place[k]
                if np.int64((row[word[p]] >> shift[p]) & fmask[p]) < need_val[k]:
                    ok = False
                    break
            if not ok:
                continue
            for k in range(inh_ptr[t], inh_ptr[t + 1]):
                p = inh_place[k]
                if np.int64((row[word[p]] >> shift[p]) & fmask[p]) >= inh_val[k]:
                    ok = False
                    break
            if not ok:
                continue
            for k in range(lim_ptr[t], lim_ptr[t + 1]):
                p = lim_place[k]
                if np.int64((row[word[p]] >> shift[p]) & fmask[p]) > lim_val[k]:
                    ok = False
                    break
            if not ok:
                continue
            for k in range(ovf_ptr[t], ovf_ptr[t + 1]):
                p = ovf_place[k]
                if np.int64((row[word[p]] >> shift[p]) & fmask[p]) > ovf_val[k]:
                    counters[3] = p
                    stop = True
                    status = STATUS_OVERFLOW
                    break
            if stop:
                break
            for w in range(W):
                succ[w] = row[w] + delta[t, w]
            idx = _hash_row(succ) & tmask
            dst = np.int64(-1)
            while table[idx, 0] != 0:
                same = True
                for w in range(W):
                    if table[idx, w + 1] != succ[w]:
                        same = False
                        break
                if same:
                    dst = np.int64(table[idx, 0]) - 1
                    break
                idx = (idx + np.uint64(1)) & tmask
            if dst < 0:
                if n_states >= max_states:
                    stop = True
                    status = STATUS_MAX_STATES
                    break
                dst = n_states
                table[idx, 0] = np.uint64(dst + 1)
                for w in range(W):
                    keys[dst, w] = succ[w]
                    table[idx, w + 1] = succ[w]
                parent_edge[dst] = n_edges
                n_states += 1
            edge_src[n_edges] = head
            edge_dst[n_edges] = dst
            edge_tr[n_edges] = t
            n_edges += 1
        if stop:
            break
        head += 1
    counters[0] = n_states
    counters[1] = head
    counters[2] = n_edges
    return status


@njit(cache=True)
def unpack_rows(
    packed: np.ndarray, word: np.ndarray, shift: np.ndarray, fmask: np.ndarray, out: np.ndarray
) -> None:  # pragma: no cover - compiled
    """Write the token counts of every packed row into ``out`` (``(S, P)``)."""
    for s in range(packed.shape[0]):
        for p in range(word.shape[0]):
            out[s, p] = (packed[s, word[p]] >> shift[p]) & fmask[p]


@njit(cache=True)
def token_stats(
    packed: np.ndarray, word: np.ndarray, shift: np.ndarray, fmask: np.ndarray
) -> tuple[np.ndarray, np.int64]:  # pragma: no cover - compiled
    """Most tokens per place and most tokens in one marking, without unpacking all rows."""
    n_places = word.shape[0]
    per_place = np.zeros(n_places, dtype=np.int64)
    best_sum = np.int64(0)
    for s in range(packed.shape[0]):
        total = np.int64(0)
        for p in range(n_places):
            n = np.int64((packed[s, word[p]] >> shift[p]) & fmask[p])
            total += n
            if n > per_place[p]:
                per_place[p] = n
        if total > best_sum:
            best_sum = total
    return per_place, best_sum

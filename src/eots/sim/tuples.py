"""Elementwise maps over fixed-length tuples, as straight-line code (docs/numerics.md
"One engine").

The plant step (:mod:`eots.sim.etdrk4`) holds a plant's state as a tuple so that the
stage chain stays in registers. A loop over a tuple's elements with a run-time index
(``tuple_setitem`` in a ``for``) goes through the stack and is about 25 times slower for
12 states (measured against the hand-written expressions); :func:`tmap` instead emits one
call of a scalar function per element at compile time, which LLVM inlines, so that the
generic step runs as fast as a hand-written one with the same operations.
"""

from __future__ import annotations

from numba import types
from numba.core import errors
from numba.extending import intrinsic


@intrinsic
def tmap(typingctx, fn, args):
    """``tmap(fn, (a, b, …))``: the tuple of ``fn(a[i], b[i], …)`` for each i, where the
    tuples among a, b, … have one length n and the other arguments (scalars) are passed
    to every call unchanged."""
    if not isinstance(args, types.BaseTuple):
        raise errors.TypingError("tmap: the arguments must be given as a tuple")
    mixed = [a for a in args
             if isinstance(a, types.BaseTuple) and not isinstance(a, types.UniTuple)]
    if mixed:
        raise errors.TypingError(f"tmap: the tuples must hold one type each (a float where a "
                                 f"literal 0 was meant?); got {mixed}")
    lengths = {a.count for a in args if isinstance(a, types.UniTuple)}
    if len(lengths) != 1:
        raise errors.TypingError(f"tmap: expected tuples of one length among {args}")
    n = lengths.pop()
    per_element = [isinstance(a, types.UniTuple) for a in args]
    element_types = tuple(a.dtype if each else a for a, each in zip(args, per_element, strict=True))
    inner = fn.get_call_type(typingctx, element_types, {})
    if inner is None:
        raise errors.TypingError(f"tmap: {fn} does not take {element_types}")
    result = types.UniTuple(inner.return_type, n)

    def codegen(context, builder, signature, llargs):
        _, packed = llargs
        call = context.get_function(fn, inner)
        values = [builder.extract_value(packed, k) for k in range(len(per_element))]
        out = context.get_constant_undef(result)
        for i in range(n):
            elements = [builder.extract_value(v, i) if each else v
                        for v, each in zip(values, per_element, strict=True)]
            out = builder.insert_value(out, call(builder, elements), i)
        return out

    return result(fn, args), codegen

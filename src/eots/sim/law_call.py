"""The engine's call of a controller law by address (docs/numerics.md "One engine").

:func:`call_law` is the caller's side of :mod:`eots.control.law_abi`: it turns the
address held in :class:`~eots.control.params.ControllerInputs` into a function pointer of
the adapter's C signature and calls it with the arrays' data pointers. The kernels that
call it are compiled once, whatever law they will call: the address is data. An intrinsic
rather than numba's first-class functions because it is a plain indirect call that
numba caches like any other code, with no dispatcher object in the kernels' types.
"""

from __future__ import annotations

from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic


@intrinsic
def call_law(typingctx, address, params, x, dx, relax, theta, omega, yd, yd1, yd2):
    """(U before saturation, s, F̂) of the law at ``address`` (an int64); ``params``
    its parameter record as a float64 array, x, dx, relax float64 arrays of its states."""
    for arg in (params, x, dx, relax):
        if not (isinstance(arg, types.Array) and arg.dtype == types.float64):
            return None
    result = types.UniTuple(types.float64, 3)
    sig = result(address, params, x, dx, relax, theta, omega, yd, yd1, yd2)

    def codegen(context, builder, signature, args):
        data = [context.make_array(signature.args[i])(context, builder, args[i]).data
                for i in range(1, 5)]
        double = ir.DoubleType()
        dptr, vptr = double.as_pointer(), ir.IntType(8).as_pointer()
        fnty = ir.FunctionType(double, [vptr, dptr, dptr, dptr, double, double, double,
                                        double, double, dptr])
        function = builder.inttoptr(args[0], fnty.as_pointer())
        s_and_f = cgutils.alloca_once(builder, double, size=2)
        scalars = [context.cast(builder, v, t, types.float64)
                   for v, t in zip(args[5:], signature.args[5:], strict=True)]
        u = builder.call(function, [builder.bitcast(data[0], vptr), data[1], data[2], data[3],
                                    *scalars, s_and_f])
        s = builder.load(s_and_f)
        f_hat = builder.load(builder.gep(s_and_f, [ir.Constant(ir.IntType(32), 1)]))
        return context.make_tuple(builder, result, (u, s, f_hat))

    return sig, codegen

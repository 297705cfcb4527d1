"""Fixed-size scratch arrays on the stack of compiled code, for the per-evaluation kernels.

The contact kernel must not allocate per evaluation (docs/contracts.md), and an ``np.empty``
in compiled code is a heap allocation through numba's runtime. ``scratch(n)`` reserves n
float64 on the calling function's stack frame instead (LLVM ``alloca`` in the entry block) and
views them as a 1-D array without an owner: valid only until that function returns, so it
must never be returned or stored. ``n`` has to be a compile-time constant (a module-level int).
"""

from numba import types
from numba.core import cgutils
from numba.extending import intrinsic
from numba.np.arrayobj import make_array, populate_array


@intrinsic
def scratch(typingctx, size):
    """float64[size] on the caller's stack; ``size`` a compile-time integer constant."""
    if not isinstance(size, types.IntegerLiteral):
        return None
    n = size.literal_value
    array_type = types.Array(types.float64, 1, "C")

    def codegen(context, builder, signature, args):
        item = context.get_value_type(types.float64)
        data = cgutils.alloca_once(builder, item, size=n)
        array = make_array(array_type)(context, builder)
        itemsize = context.get_constant(types.intp, context.get_abi_sizeof(item))
        shape = [context.get_constant(types.intp, n)]
        populate_array(array, data=data, shape=shape, strides=[itemsize], itemsize=itemsize,
                       meminfo=None)
        return array._getvalue()

    return array_type(size), codegen

"""A table of compiled kernels that the loop takes at the cost of one pointer.

Handed to a compiled function as a plain tuple, every call types each kernel of the tuple afresh
and looks up its entry address (about 0.4 ms for two kernels), and the loop is entered at every
output step.  Held in a structref, the table is typed and unboxed once, when it is made; a call
then passes the holder's pointer.
"""

from numba import njit, types
from numba.experimental import structref


@structref.register
class FunctionTableType(types.StructRef):
    pass


class FunctionTable(structref.StructRefProxy):
    pass


structref.define_proxy(FunctionTable, FunctionTableType, ["table"])


@njit(cache=True)
def hold(table):
    """``table`` (a tuple of kernels of one signature) in a FunctionTable; the constructor is
    compiled here, once and cached, instead of at every start as the proxy's own would be."""
    return FunctionTable(table)

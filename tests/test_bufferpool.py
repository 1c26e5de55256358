"""lfw.bufferpool: large arrays come back only when nothing refers to them."""
import numpy as np

from lfw import bufferpool


def test_an_array_in_use_is_never_handed_out_again():
    shape = (600, 700, 3)
    a = bufferpool.empty(shape, np.uint8)
    a[...] = 7
    held = [memoryview(a).toreadonly(), a[::2, ::3], a.reshape(-1).view(np.uint16)]
    del a
    for keep in held:
        b = bufferpool.empty(shape, np.uint8)
        b[...] = 9
        assert not np.shares_memory(b, np.asarray(keep)) and (np.asarray(held[0]) == 7).all()
        del b


def test_a_released_array_is_reused_and_small_ones_are_plain():
    shape = (800, 800)
    a = bufferpool.empty(shape, np.uint16)
    address = a.__array_interface__["data"][0]
    assert a.shape == shape and a.dtype == np.uint16 and a.flags.c_contiguous and a.flags.writeable
    del a
    b = bufferpool.empty((800 * 800 * 2,), np.uint8)  # same bytes, another shape
    assert b.__array_interface__["data"][0] == address
    small = bufferpool.empty((10, 10), np.float32)
    assert small.shape == (10, 10) and small.base is None


def test_the_pool_keeps_a_bounded_number_of_arrays():
    held = [bufferpool.empty((1 << 20) + k, np.uint8) for k in range(bufferpool.KEEP + 4)]
    assert len(bufferpool._LOCAL.pool) <= bufferpool.KEEP
    assert len({h.__array_interface__["data"][0] for h in held}) == len(held)
